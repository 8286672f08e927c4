"""A floor plan in world metres (rooms, walls, openings, objects) and its rasterisation into a Scene.

Both the ProcTHOR reader and the home simulator describe a home as a
:class:`FloorPlan`; :func:`plan_to_scene` turns it into the occupancy map, the
ground-truth room masks and the world objects that every later stage uses, so
both sources are treated alike downstream.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from selros_core import FREE, OCCUPIED, ROOM_TYPES, UNKNOWN, GroundTruth, OccupancyMap, Scene, SelrosError, WorldObject

from .reachable import ReachableGrid, lattice_cells, reachable_lattice

SUBPIXEL_BITS = 4
SUBPIXEL_SCALE = 1 << SUBPIXEL_BITS
MAX_MAP_PIXELS = 10_000 * 10_000
POINT_LIMIT = 2.0 ** 24  # sub-pixel units
CLEARANCE_RESOLUTION_M = 0.05  # grid on which the agent's clearance is measured for reachable-position maps


@dataclass
class PlanRoom:
    """One room: a key naming it in its source, its type and its floor polygon ((N, 2) world x, y)."""

    key: str
    type: str
    polygon: np.ndarray


@dataclass
class FloorPlan:
    """Everything a home is made of, in world metres.

    ``walls`` and ``openings`` are (2, 2) segments; an opening (a doorway, or the
    whole shared border of two rooms open to each other) removes the wall across
    its length. ``skipped`` collects what the source could not use, and why.
    """

    rooms: list[PlanRoom]
    walls: list[np.ndarray] = field(default_factory=list)
    openings: list[np.ndarray] = field(default_factory=list)
    objects: list[WorldObject] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)


def polygon_area(polygon: np.ndarray) -> float:
    """Unsigned area of a simple polygon ((N, 2) array) by the shoelace formula."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _segments_cross(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> bool:
    def orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    return d1 * d2 < 0 and d3 * d4 < 0


def is_self_intersecting(polygon: np.ndarray) -> bool:
    """Whether two non-adjacent edges of a closed polygon ((N, 2) array) cross each other."""
    count = len(polygon)
    edges = [(polygon[i], polygon[(i + 1) % count]) for i in range(count)]
    for i in range(count):
        for j in range(i + 2, count):
            if i == 0 and j == count - 1:
                continue
            if _segments_cross(*edges[i], *edges[j]):
                return True
    return False


def polygon_problem(polygon: np.ndarray) -> str | None:
    """Why a floor polygon cannot be used, or None when it can."""
    if polygon.ndim != 2 or polygon.shape[0] < 3 or polygon.shape[1] != 2:
        return "has fewer than 3 points"
    if not np.isfinite(polygon).all():
        return "has non-numeric coordinates"
    if is_self_intersecting(polygon):
        return "is self-intersecting"
    if polygon_area(polygon) < 1e-6:
        return "has no area"
    return None


def rectangle_footprint(x: float, y: float, size_x: float, size_y: float, rotation_deg: float = 0.0) -> np.ndarray:
    """Corners ((4, 2) world metres) of a rectangle centred at (x, y).

    ``size_x`` / ``size_y`` are its extents along its own axes before rotation;
    ``rotation_deg`` turns it clockwise seen from above (a Unity / ProcTHOR yaw
    about the vertical axis, with world y playing the role of Unity's z).
    """
    theta = np.radians(rotation_deg)
    cos, sin = np.cos(theta), np.sin(theta)
    half = np.array([[-size_x, -size_y], [size_x, -size_y], [size_x, size_y], [-size_x, size_y]]) / 2.0
    rotated = np.stack([half[:, 0] * cos + half[:, 1] * sin, -half[:, 0] * sin + half[:, 1] * cos], axis=1)
    return rotated + np.array([x, y])


def segment_rectangle(start: np.ndarray, end: np.ndarray, half_width: float, extend: float = 0.0) -> np.ndarray:
    """Corners ((4, 2)) of the band of half-width ``half_width`` around a segment, lengthened by ``extend`` each end."""
    direction = end - start
    length = float(np.hypot(*direction))
    if length == 0:
        direction = np.array([1.0, 0.0])
    else:
        direction = direction / length
    normal = np.array([-direction[1], direction[0]])
    a, b = start - direction * extend, end + direction * extend
    side = normal * half_width
    return np.array([a + side, b + side, b - side, a - side])


class PixelFrame:
    """Conversion from world metres to the sub-pixel integer coordinates cv2 draws with."""

    def __init__(self, origin_x: float, origin_y: float, height: int, resolution: float) -> None:
        self.origin_x, self.origin_y, self.height, self.resolution = origin_x, origin_y, height, resolution

    @classmethod
    def of_map(cls, occupancy: OccupancyMap) -> "PixelFrame":
        return cls(occupancy.origin[0], occupancy.origin[1], occupancy.shape[0], occupancy.resolution)

    def points(self, polygon: np.ndarray) -> np.ndarray:
        scale = SUBPIXEL_SCALE / self.resolution
        shift = np.array([(-self.origin_x / self.resolution - 0.5) * SUBPIXEL_SCALE,
                          (self.height + self.origin_y / self.resolution - 0.5) * SUBPIXEL_SCALE])
        points = polygon * np.array([scale, -scale]) + shift
        # far-off points (bad input) are clipped well outside the image instead of overflowing int32
        return np.rint(np.clip(points, -POINT_LIMIT, POINT_LIMIT)).astype(np.int32)

    def fill(self, image: np.ndarray, polygons: list[np.ndarray], value: int, convex: bool = False) -> None:
        # one call per polygon: cv2 fills several polygons of one call by the even-odd rule,
        # so two overlapping ones would cancel out
        for polygon in polygons:
            if convex:
                cv2.fillConvexPoly(image, self.points(polygon), value, lineType=cv2.LINE_8, shift=SUBPIXEL_BITS)
            else:
                cv2.fillPoly(image, [self.points(polygon)], value, lineType=cv2.LINE_8, shift=SUBPIXEL_BITS)


def room_of_point(x: float, y: float, rooms: list[PlanRoom]) -> PlanRoom | None:
    """The first room whose floor polygon contains the world point (x, y), or None."""
    for room in rooms:
        if cv2.pointPolygonTest(room.polygon.astype(np.float32), (float(x), float(y)), False) >= 0:
            return room
    return None


def _plan_masks(plan: FloorPlan, frame: PixelFrame, shape: tuple[int, int], wall_thickness: float,
                furniture: bool) -> tuple[np.ndarray, np.ndarray]:
    """Floor and impassable masks of a plan on a frame (walls with their doorways cut open, and furniture)."""
    floor = np.zeros(shape, np.uint8)
    frame.fill(floor, [room.polygon for room in plan.rooms], 1)
    wall = np.zeros(shape, np.uint8)
    half = wall_thickness / 2.0
    frame.fill(wall, [segment_rectangle(s[0], s[1], half, extend=half) for s in plan.walls], 1, convex=True)
    frame.fill(wall, [segment_rectangle(s[0], s[1], half + 1.5 * frame.resolution) for s in plan.openings], 0,
               convex=True)
    if furniture:
        obstacles = np.zeros(shape, np.uint8)
        frame.fill(obstacles, [np.asarray(o.footprint) for o in plan.objects if o.obstacle and len(o.footprint) >= 3],
                   1, convex=True)
        wall |= obstacles & floor
    return floor > 0, wall > 0


def plan_to_scene(plan: FloorPlan, scene_id: str, resolution: float = 0.02, wall_thickness: float = 0.1,
                  margin: float = 0.3, meta: dict | None = None, reachable: ReachableGrid | None = None,
                  furniture_in_map: bool = True) -> Scene:
    """Rasterise a floor plan into a Scene.

    Parameters
    ----------
    plan : FloorPlan
        Rooms, walls, openings and objects in world metres.
    scene_id : str
        The scene's id.
    resolution : float
        Metres per pixel of the map.
    wall_thickness : float
        Walls are drawn this thick (metres), centred on their segment.
    margin : float
        Unknown border (metres) kept around the home.
    meta : dict, optional
        Extra facts stored in ``Scene.meta``.
    reachable : ReachableGrid, optional
        Draw the map the way AI2-THOR's reachable positions give it instead: FREE on
        the cells of the lattice points an agent reaches (:mod:`.reachable`), OCCUPIED
        everywhere else, no walls drawn; ``meta["sight_cells"]`` keeps the fine map's cells
        (walls, furniture) for line-of-sight.
    furniture_in_map : bool
        Whether obstacle footprints block the map (false: the map of the empty home;
        the objects stay in ``world_objects``).

    Returns
    -------
    Scene
        ``map``: FREE on the floor, OCCUPIED on walls and on obstacle footprints,
        UNKNOWN outside the home (with ``reachable``: FREE on reachable cells only, a room
        without any left out of the ground truth). ``ground_truth``: one id per room of the four
        types (``GroundTruth.types``), restricted to free cells. ``world_objects``:
        the plan's objects, each with its room key (objects outside every room keep
        ``room=None`` and are reported in ``skipped``). ``meta["rooms"]`` maps each
        room key to its ground-truth id (0 for rooms left out of the ground truth),
        ``meta["room_polygons"]`` to its floor polygon.

    Raises
    ------
    SelrosError
        If the plan has no usable room, or the map would be unreasonably large.
    """
    if resolution <= 0:
        raise SelrosError(f"resolution must be positive metres per pixel, got {resolution}")
    if not plan.rooms:
        raise SelrosError(f"home {scene_id!r} has no usable room; skipped: {'; '.join(plan.skipped) or 'nothing'}")
    skipped = list(plan.skipped)
    corners = np.concatenate([room.polygon for room in plan.rooms])
    low = corners.min(axis=0) - margin
    high = corners.max(axis=0) + margin
    width = int(np.ceil((high[0] - low[0]) / resolution))
    height = int(np.ceil((high[1] - low[1]) / resolution))
    if width * height > MAX_MAP_PIXELS:
        raise SelrosError(f"home {scene_id!r} spans {high[0] - low[0]:.1f} x {high[1] - low[1]:.1f} m, "
                          f"{width}x{height} pixels at {resolution} m/px; use a coarser resolution")
    frame = PixelFrame(float(low[0]), float(low[1]), height, resolution)
    origin = (float(low[0]), float(low[1]))
    if reachable is None:
        floor, blocked = _plan_masks(plan, frame, (height, width), wall_thickness, furniture_in_map)
        cells = np.full((height, width), UNKNOWN, np.uint8)
        cells[floor] = FREE
        cells[blocked] = OCCUPIED
    else:
        step = CLEARANCE_RESOLUTION_M
        fine_shape = (int(np.ceil(height * resolution / step)), int(np.ceil(width * resolution / step)))
        fine_frame = PixelFrame(origin[0], origin[1], fine_shape[0], step)
        floor, blocked = _plan_masks(plan, fine_frame, fine_shape, wall_thickness, furniture_in_map)
        lattice = reachable_lattice(floor & ~blocked, step, origin, reachable.grid_size, reachable.agent_radius)
        free = lattice_cells(lattice, (height, width), resolution, origin)
        cells = np.where(free, FREE, OCCUPIED).astype(np.uint8)
        # what a camera sees past does not end where the agent cannot stand: walls and furniture as drawn
        floor, blocked = _plan_masks(plan, frame, (height, width), wall_thickness, True)
        sight = np.full((height, width), UNKNOWN, np.uint8)
        sight[floor] = FREE
        sight[blocked] = OCCUPIED

    labels = np.zeros((height, width), np.int32)
    types: dict[int, str] = {}
    room_ids: dict[str, int] = {}
    for room in plan.rooms:
        if room.type not in ROOM_TYPES:
            room_ids[room.key] = 0
            continue
        room_id = len(types) + 1
        types[room_id] = room.type
        room_ids[room.key] = room_id
        frame.fill(labels, [room.polygon], room_id)
    labels[cells != FREE] = 0
    if reachable is not None:
        present = np.bincount(labels.ravel(), minlength=len(types) + 1) > 0
        for key, room_id in room_ids.items():
            if room_id and not present[room_id]:
                skipped.append(f"room {key} ({types.pop(room_id)}) has no reachable cell; left out of the ground truth")
                room_ids[key] = 0

    objects = []
    for obj in plan.objects:
        if obj.room is None:
            room = room_of_point(obj.x, obj.y, plan.rooms)
            if room is None:
                skipped.append(f"object {obj.id} ({obj.type}) at ({obj.x:.2f}, {obj.y:.2f}) lies outside every "
                               "room; kept without a room")
            else:
                obj = obj.model_copy(update={"room": room.key})
        objects.append(obj)

    occupancy = OccupancyMap(cells=cells, resolution=resolution, origin=(*origin, 0.0))
    scene_meta = {"rooms": room_ids, "room_polygons": {r.key: r.polygon.round(4).tolist() for r in plan.rooms},
                  "wall_thickness_m": wall_thickness}
    if reachable is not None:
        scene_meta["raster"] = {"kind": "reachable", "grid_size_m": reachable.grid_size,
                                "agent_radius_m": reachable.agent_radius}
        scene_meta["sight_cells"] = sight
    scene_meta.update(meta or {})
    return Scene(id=scene_id, map=occupancy, ground_truth=GroundTruth(labels=labels, types=types),
                 world_objects=objects, skipped=skipped, meta=scene_meta)
