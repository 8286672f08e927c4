"""Observations without images: the scene's objects visible from a view, by ray casting on the map.

An object is seen from a view when it is large enough at its distance to be
recognised and enough of its sample points (footprint centre and corners pulled
towards the centre) lie inside the view's field of view and range with no occluder
on the straight line to them. Occluders are
walls, everything outside the home, and furniture at least ``occluding_height``
tall (lower furniture is seen over); the object's own footprint and the furniture
it stands on do not hide it. A noise model then drops objects, swaps labels for
look-alikes and adds false positives, reproducibly from a seed.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from selros_core import FREE, DetectedObject, ObjectDetector, OccupancyMap, Scene, View, WorldObject

from .floorplan import SUBPIXEL_BITS, PixelFrame
from .furniture import CATALOGUE, CHAIR

SEE_THROUGH = 0
WALL = -1
CORNER_PULL = 0.25

VOCABULARY: tuple[str, ...] = tuple(sorted(
    {item.type for items in CATALOGUE.values() for item in items}
    | {small for items in CATALOGUE.values() for item in items for small in item.small}
    | {CHAIR.type}))

LOOK_ALIKES: dict[str, str] = {
    "ArmChair": "Sofa", "Sofa": "ArmChair", "Chair": "Stool", "Stool": "Chair", "SideTable": "Desk",
    "Desk": "DiningTable", "DiningTable": "Desk", "CoffeeTable": "SideTable", "Dresser": "ShelvingUnit",
    "ShelvingUnit": "Dresser", "Bathtub": "Sink", "Television": "Laptop", "Laptop": "Television", "Cup": "Mug",
    "Mug": "Cup", "Bowl": "Plate", "Plate": "Bowl", "Pen": "Pencil", "Pencil": "Pen", "FloorLamp": "DeskLamp",
    "DeskLamp": "FloorLamp", "Pillow": "Cloth", "Cloth": "Pillow", "Pot": "Kettle", "Kettle": "Pot",
    "SoapBottle": "SprayBottle", "SprayBottle": "SoapBottle", "GarbageCan": "LaundryHamper",
    "LaundryHamper": "GarbageCan", "Painting": "Mirror", "Mirror": "Painting",
}


def occluder_owners(scene: Scene, occluding_height: float) -> np.ndarray:
    """Who blocks the line of sight at each cell.

    Returns
    -------
    (H, W) int32 array: 0 where the view passes, -1 for walls and cells outside the
    home (occupied or unknown cells no object covers — of ``meta["sight_cells"]`` when
    the scene has them, as a reachable-position map does, and the wall bands along the
    ``meta["room_polygons"]`` of the scene when it has them), ``i + 1`` where the
    footprint of ``scene.world_objects[i]``, an obstacle at least ``occluding_height``
    tall, lies. Low obstacles' footprints are see-through.
    """
    occupancy = scene.map
    cells = scene.meta.get("sight_cells")  # a reachable-position map's walls and furniture as drawn
    cells = occupancy.cells if cells is None else np.asarray(cells)
    owners = np.where(cells == FREE, SEE_THROUGH, WALL).astype(np.int32)
    footprint_owner = np.zeros(occupancy.shape, np.float32)  # object index + 1 (exact in float32)
    frame = PixelFrame.of_map(occupancy)
    tall = np.zeros(len(scene.world_objects) + 1, bool)
    for index, obj in enumerate(scene.world_objects):
        if not obj.obstacle or len(obj.footprint) < 3:
            continue
        tall[index + 1] = obj.height >= occluding_height
        frame.fill(footprint_owner, [np.asarray(obj.footprint, dtype=float)], index + 1)
    # one pixel more all round: the map's obstacle may be rounded differently from this footprint
    footprint_owner = cv2.dilate(footprint_owner, np.ones((3, 3), np.uint8)).astype(np.int32)
    near_wall = np.zeros(occupancy.shape, np.uint8)
    wall_pixels = int(np.ceil(float(scene.meta.get("wall_thickness_m", 0.0)) / occupancy.resolution)) + 2
    for polygon in (scene.meta.get("room_polygons") or {}).values():
        cv2.polylines(near_wall, [frame.points(np.asarray(polygon, dtype=float))], True, 1, wall_pixels,
                      shift=SUBPIXEL_BITS)
    # furniture standing against a wall must not make the wall see-through
    covered = (footprint_owner != 0) & (owners == WALL) & (near_wall == 0)
    owners[covered] = np.where(tall[footprint_owner[covered]], footprint_owner[covered], SEE_THROUGH)
    return owners


def sample_points(obj: WorldObject) -> np.ndarray:
    """Points ((K, 2) world metres) at which an object can be seen: its centre and pulled-in footprint corners."""
    centre = np.array([[obj.x, obj.y]])
    if len(obj.footprint) < 3:
        return centre
    corners = np.asarray(obj.footprint, dtype=float)
    return np.concatenate([centre, corners + (centre - corners) * CORNER_PULL])


def object_size(obj: WorldObject) -> float:
    """Largest dimension of an object in metres: its footprint's extents or its height."""
    if len(obj.footprint) < 3:
        return obj.height
    corners = np.asarray(obj.footprint, dtype=float)
    return float(max(np.ptp(corners[:, 0]), np.ptp(corners[:, 1]), obj.height))


def _free_target(owners: np.ndarray, row: int, col: int, radius: int) -> tuple[int, int]:
    """For a point inside a wall (a painting, a mirror), the nearest see-through cell within ``radius``."""
    r0, c0 = max(row - radius, 0), max(col - radius, 0)
    window = owners[r0:row + radius + 1, c0:col + radius + 1]
    free = np.argwhere(window == SEE_THROUGH)
    if free.size == 0:
        return row, col
    nearest = free[np.argmin(((free - [row - r0, col - c0]) ** 2).sum(axis=1))]
    return int(nearest[0] + r0), int(nearest[1] + c0)


def visible_objects(scene: Scene, view: View, fov_deg: float = 90.0, range_m: float = 8.0,
                    occluding_height: float = 1.2, min_angular_size_deg: float = 3.0,
                    min_visible_share: float = 0.6, owners: np.ndarray | None = None) -> list[int]:
    """Indices into ``scene.world_objects`` of the objects seen from one view.

    Parameters
    ----------
    scene : Scene
        Map and world objects.
    view : View
        Camera position (world metres) and heading (degrees, 0 = +x, counter-clockwise).
    fov_deg : float
        Horizontal field of view in degrees.
    range_m : float
        Objects farther than this (metres) are not seen.
    occluding_height : float
        Furniture at least this tall (metres) hides what is behind it.
    min_angular_size_deg : float
        Objects whose largest dimension (footprint extent or height) spans a smaller
        angle than this from the view are too small to be recognised.
    min_visible_share : float
        Share of an object's sample points that must be in view and unoccluded for
        it to be recognised (0: any one point).
    owners : ndarray, optional
        :func:`occluder_owners` of the scene, when already computed.

    Returns
    -------
    Sorted list of object indices.
    """
    if not scene.world_objects:
        return []
    occupancy = scene.map
    res = occupancy.resolution
    if owners is None:
        owners = occluder_owners(scene, occluding_height)
    height, width = owners.shape
    wall_radius = int(np.ceil(float(scene.meta.get("wall_thickness_m", 0.1)) / res)) + 1

    samples, object_index, sizes, point_counts = [], [], [], []
    for index, obj in enumerate(scene.world_objects):
        points = sample_points(obj)
        samples.append(points)
        point_counts.append(len(points))
        object_index.extend([index] * len(points))
        sizes.append(object_size(obj))
    points = np.concatenate(samples)
    object_index = np.array(object_index)

    offsets = points - [view.x, view.y]
    distance = np.hypot(offsets[:, 0], offsets[:, 1])
    bearing = np.degrees(np.arctan2(offsets[:, 1], offsets[:, 0]))
    off_axis = (bearing - view.heading + 180.0) % 360.0 - 180.0
    angular_size = np.degrees(2.0 * np.arctan2(np.array(sizes)[object_index] / 2.0, distance))
    candidate = ((distance <= range_m) & (np.abs(off_axis) <= fov_deg / 2.0)
                 & (angular_size >= min_angular_size_deg))
    if not candidate.any():
        return []
    points, object_index = points[candidate], object_index[candidate]

    ox, oy = occupancy.origin[0], occupancy.origin[1]
    target_rows = np.clip(np.floor(height - (points[:, 1] - oy) / res).astype(int), 0, height - 1)
    target_cols = np.clip(np.floor((points[:, 0] - ox) / res).astype(int), 0, width - 1)
    for k in np.nonzero(owners[target_rows, target_cols] == WALL)[0]:
        target_rows[k], target_cols[k] = _free_target(owners, target_rows[k], target_cols[k], wall_radius)
    support = owners[target_rows, target_cols]
    own = np.array([i + 1 if scene.world_objects[i].obstacle else 0 for i in object_index])

    view_row, view_col = occupancy.world_to_pixel(view.x, view.y)
    step = 0.5
    pixel_distance = np.hypot(target_rows - view_row, target_cols - view_col)
    steps = np.maximum(np.ceil(pixel_distance / step).astype(int), 1)
    fractions = np.arange(1, steps.max() + 1)[None, :] / steps[:, None]
    inside_ray = fractions <= 1.0
    rows = np.rint(view_row + (target_rows - view_row)[:, None] * np.minimum(fractions, 1.0)).astype(int)
    cols = np.rint(view_col + (target_cols - view_col)[:, None] * np.minimum(fractions, 1.0)).astype(int)
    np.clip(rows, 0, height - 1, out=rows)
    np.clip(cols, 0, width - 1, out=cols)
    along = owners[rows, cols]
    blocking = (along != SEE_THROUGH) & inside_ray
    first = np.argmax(blocking, axis=1)
    blocked = blocking[np.arange(len(first)), first]
    first_owner = along[np.arange(len(first)), first]
    accepted = (first_owner > 0) & ((first_owner == own) | (first_owner == support))
    seen = ~blocked | accepted
    seen_points = np.bincount(object_index[seen], minlength=len(scene.world_objects))
    enough = (seen_points > 0) & (seen_points >= min_visible_share * np.array(point_counts))
    return np.nonzero(enough)[0].tolist()


def _view_rng(seed: int, scene_id: str, view: View) -> np.random.Generator:
    key = f"{seed}|{scene_id}|{view.x:.3f}|{view.y:.3f}|{view.heading % 360.0:.1f}"
    return np.random.default_rng(zlib.crc32(key.encode()))


def apply_noise(detections: list[DetectedObject], rng: np.random.Generator, miss_rate: float,
                false_positive_rate: float, confusion_rate: float, vocabulary: tuple[str, ...],
                place_false: Callable[[np.random.Generator], tuple[float, float]] | None = None,
                position_noise_m: float = 0.0) -> list[DetectedObject]:
    """Noisy detections of the objects truly seen in one view.

    Each true detection is dropped with probability ``miss_rate``; a kept one gets,
    with probability ``confusion_rate``, its look-alike's label (or a random vocabulary
    word), and its position (when it has one) an error of ``position_noise_m`` standard
    deviation in x and in y; then ``Binomial(max(1, len(detections)), false_positive_rate)``
    false positives with labels drawn uniformly from ``vocabulary`` are added, placed by
    ``place_false`` (no position without it).
    """
    noisy = []
    for detection in detections:
        if rng.random() < miss_rate:
            continue
        update: dict[str, object] = {}
        if rng.random() < confusion_rate:
            update["label"] = LOOK_ALIKES.get(detection.label) or str(rng.choice(vocabulary))
        if detection.position is not None and position_noise_m > 0:
            dx, dy = rng.normal(0.0, position_noise_m, 2)
            update["position"] = (detection.position[0] + dx, detection.position[1] + dy)
        noisy.append(detection.model_copy(update=update))
    if vocabulary and false_positive_rate > 0:
        count = rng.binomial(max(1, len(detections)), false_positive_rate)
        noisy.extend(DetectedObject(label=str(word), position=place_false(rng) if place_false else None)
                     for word in rng.choice(vocabulary, size=count))
    return noisy


def random_surface_point(owners: np.ndarray, occupancy: OccupancyMap, view: View, fov_deg: float, range_m: float,
                         rng: np.random.Generator) -> tuple[float, float]:
    """Where a false detection appears to stand: a random point of the view's field, before the first occluder.

    A false box covers some part of the image; its depth lies on the floor or on the first
    surface along a random bearing, so the point is uniform along that bearing's free stretch.
    """
    bearing = np.radians(view.heading + rng.uniform(-fov_deg / 2.0, fov_deg / 2.0))
    steps = np.arange(0.0, range_m, occupancy.resolution / 2.0)
    xs, ys = view.x + steps * np.cos(bearing), view.y + steps * np.sin(bearing)
    height, width = owners.shape
    cols = np.floor((xs - occupancy.origin[0]) / occupancy.resolution).astype(int)
    rows = np.floor(height - (ys - occupancy.origin[1]) / occupancy.resolution).astype(int)
    inside = (rows >= 0) & (rows < height) & (cols >= 0) & (cols < width)
    blocked = ~inside
    blocked[inside] = owners[rows[inside], cols[inside]] != SEE_THROUGH
    free = int(np.argmax(blocked)) if blocked.any() else len(steps)
    distance = rng.uniform(0.0, steps[max(free - 1, 0)])
    return float(view.x + distance * np.cos(bearing)), float(view.y + distance * np.sin(bearing))


class VisibilityDetector(ObjectDetector):
    """Objects of the scene visible from each view (ray casting on the map), with a seeded noise model."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        fov_deg: float = Field(default=90.0, gt=0, le=360, description="horizontal field of view in degrees")
        range_m: float = Field(default=8.0, gt=0, description="objects farther than this (metres) are not seen")
        occluding_height: float = Field(
            default=1.2, ge=0, description="furniture at least this tall (metres) hides what is behind it")
        min_angular_size_deg: float = Field(
            default=3.0, ge=0,
            description="objects spanning a smaller angle (degrees) are too small to recognise (3 deg: 10 px of a "
                        "300-px frame with a 90-deg field of view)")
        min_visible_share: float = Field(
            default=0.6, ge=0, le=1,
            description="share of an object's sample points (centre, four corners) that must be visible")
        miss_rate: float = Field(default=0.0, ge=0, le=1, description="probability of missing a visible object")
        false_positive_rate: float = Field(
            default=0.0, ge=0, le=1, description="false positives per truly visible object (at least one trial a view)")
        confusion_rate: float = Field(
            default=0.0, ge=0, le=1, description="probability that a detected object gets a look-alike's label")
        vocabulary: list[str] = Field(
            default_factory=lambda: list(VOCABULARY),
            description="labels false positives and confusions are drawn from (default: the household object types)")
        position_noise_m: float = Field(
            default=0.0, ge=0, description="standard deviation (metres, in x and in y) of the error of a detected "
                                           "object's position, as a depth camera's")
        seed: int = Field(default=0, description="seed of the noise model")

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        self._last: tuple[Scene, np.ndarray] | None = None  # the pipeline asks for one scene segment by segment

    def _owners(self, scene: Scene) -> np.ndarray:
        if self._last is None or self._last[0] is not scene:
            self._last = (scene, occluder_owners(scene, self.params.occluding_height))
        return self._last[1]

    def detect(self, scene: Scene, views: list[View]) -> list[list[DetectedObject]]:
        p = self.params
        owners = self._owners(scene)
        vocabulary = tuple(p.vocabulary)
        results = []
        for view in views:
            seen = (visible_objects(scene, view, p.fov_deg, p.range_m, p.occluding_height, p.min_angular_size_deg,
                                    p.min_visible_share, owners) if scene.world_objects else [])
            true = [DetectedObject(label=scene.world_objects[i].type,
                                   position=(scene.world_objects[i].x, scene.world_objects[i].y)) for i in seen]
            results.append(apply_noise(
                true, _view_rng(p.seed, scene.id, view), p.miss_rate, p.false_positive_rate, p.confusion_rate,
                vocabulary, lambda rng, view=view: random_surface_point(owners, scene.map, view, p.fov_deg, p.range_m,
                                                                         rng),
                p.position_noise_m))
        return results
