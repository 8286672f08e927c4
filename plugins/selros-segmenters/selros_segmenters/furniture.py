"""Statistics of the furniture drawn into a floor plan (the difference of its plain and furnished free space).

One function measures real plans (the Bormann ``NAME.png`` / ``NAME_furnitures.png`` pairs)
and generated ones (:mod:`selros_segmenters.floorplans`) alike, so the generator's furniture
model can be compared with the real one (``benchmarks/segmentation.py`` prints both).
"""

from __future__ import annotations

import cv2
import numpy as np

from .common import CLUTTER_AREA_M2, FREE_STANDING_AREA_M2, grow_regions, without_clutter
from .skeleton import free_space_skeleton

# Blob size classes, m²: legs and chair crosses, small objects, pillars and plants, cabinets, large blocks.
AREA_BINS_M2 = (0.0, 0.01, 0.1, 0.25, 1.0, float("inf"))
STATISTICS = {
    "furniture_share": "furniture pixels / free pixels of the plain plan, %",
    "blobs_per_m2": "furniture blobs (8-connected) per m² of free space",
    "blob_share_by_area": "share of blobs per area class "
                          + ", ".join(f"{a:g}-{b:g}" for a, b in zip(AREA_BINS_M2[:-1], AREA_BINS_M2[1:])) + " m², %",
    "area_share_by_area": "share of furniture area per area class, %",
    "wall_touching_share": "furniture pixels in blobs touching a wall, %",
    "partitions_per_100m2": "wall-touching blobs of >= 0.25 m², >= 1 m long, standing out from the wall, per 100 m²",
    "free_blocks_per_100m2": "blobs of >= 0.25 m² touching no wall (pillars, plants, solid tables), per 100 m²",
    "leg_clusters_per_100m2": "clusters of >= 4 blobs under 0.05 m² within 0.5 m of each other "
                              "(tables with chairs), per 100 m²",
    "furnished_rooms": "rooms with furniture of >= 0.1 m², %",
    "narrowed_passages": "length of the plain plan's skeleton (side branches pruned) in passages under 2.6 m "
                         "wide where furniture takes at least a third of the clearance, %",
    "narrowed_doorways": "doorways with furniture within 0.5 m of the opening, %",
    "doorway_narrowing": "mean loss of a doorway's clearance to furniture, %",
    "furnished_openings": "doorways with solid furniture (blobs of >= 0.1 m²) within 0.3 m of the opening, %",
    "slit_ends_per_100m2": "dead ends of the furnished plan's skeleton (as voronoi computes it) in gaps under 0.5 m "
                           "wide beside furniture, per 100 m²",
}
SOLID_BLOB_M2 = 0.1
SLIT_WIDTH_M = 0.5


def _rooms_on_free(rooms: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Room labels grown over the free pixels that have none (the ground truth's border lines)."""
    return grow_regions(np.where(free, rooms, 0).astype(np.int32), free)


def _doorways(rooms: np.ndarray) -> np.ndarray:
    """Components (8-connected) of the pixels of a room 4-adjacent to another room: one per opening."""
    border = np.zeros(rooms.shape, dtype=bool)
    for a, b, sa, sb in ((rooms[:, :-1], rooms[:, 1:], np.s_[:, :-1], np.s_[:, 1:]),
                         (rooms[:-1, :], rooms[1:, :], np.s_[:-1, :], np.s_[1:, :])):
        differ = (a != b) & (a > 0) & (b > 0)
        border[sa] |= differ
        border[sb] |= differ
    return cv2.connectedComponents(border.astype(np.uint8), connectivity=8, ltype=cv2.CV_32S)[1]


def furniture_statistics(free: np.ndarray, furnished: np.ndarray, rooms: np.ndarray,
                         resolution: float) -> dict[str, float | list[float]]:
    """Statistics of the furniture of a plan (see ``STATISTICS`` for what each means).

    Parameters
    ----------
    free : (H, W) bool array, free space of the plain plan
    furnished : (H, W) bool array, free space of the same plan with furniture
    rooms : (H, W) int array, ground-truth rooms (0 on walls; free pixels without a room, such as
        the border lines of the Bormann ground truth, take the nearest room's label)
    resolution : float, metres per pixel

    Returns
    -------
    dict of statistic name -> value (lists for the per-class shares).
    """
    furniture = (free & ~furnished).astype(np.uint8)
    pixel_m2 = resolution**2
    free_m2 = max(float(free.sum()) * pixel_m2, 1e-9)
    count, blobs, stats, centroids = cv2.connectedComponentsWithStats(furniture, connectivity=8, ltype=cv2.CV_32S)
    areas = stats[1:, cv2.CC_STAT_AREA] * pixel_m2
    wall = (~free).astype(np.uint8)
    near_wall = cv2.dilate(wall, np.ones((3, 3), np.uint8)).astype(bool)
    touching = np.zeros(count, dtype=bool)
    touching[np.unique(blobs[near_wall & (furniture > 0)])] = True
    touching = touching[1:]
    bins = np.digitize(areas, AREA_BINS_M2[1:-1])
    blob_share = [100 * float(np.mean(bins == b)) if count > 1 else 0.0 for b in range(len(AREA_BINS_M2) - 1)]
    area_share = [100 * float(areas[bins == b].sum() / max(areas.sum(), 1e-12)) for b in range(len(AREA_BINS_M2) - 1)]
    partitions = free_blocks = 0
    for index in np.flatnonzero(areas >= 0.25):
        label = index + 1
        if not touching[index]:
            free_blocks += 1
            continue
        x, y, w, h = stats[label, :4]
        mine = blobs[y:y + h, x:x + w] == label
        (_, _), (side_a, side_b), _ = cv2.minAreaRect(np.argwhere(mine)[:, ::-1].astype(np.float32))
        length, depth = max(side_a, side_b) * resolution, min(side_a, side_b) * resolution
        contact = float((near_wall[y:y + h, x:x + w] & mine).sum()) * resolution
        if length >= 1.0 and contact < 0.6 * length and depth < 0.6 * length:
            partitions += 1  # attached by its end, not lying along the wall
    small = np.flatnonzero(areas < 0.05)
    small_mask = np.isin(blobs, small + 1).astype(np.uint8)
    reach = max(1, int(round(0.25 / resolution)))
    grouped = cv2.dilate(small_mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1)))
    group_count, groups = cv2.connectedComponents(grouped, connectivity=8, ltype=cv2.CV_32S)
    at = np.rint(centroids[small + 1]).astype(int)
    members = np.bincount(groups[at[:, 1], at[:, 0]], minlength=group_count)
    clusters = int((members[1:] >= 4).sum())
    filled = _rooms_on_free(rooms, free)
    room_ids = np.unique(filled[filled > 0])
    furnished_rooms = [float((furniture[filled == room] > 0).sum()) * pixel_m2 >= 0.1 for room in room_ids]
    doorways = _doorways(filled)
    clearance_plain = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, 5)
    clearance_furnished = cv2.distanceTransform(furnished.astype(np.uint8), cv2.DIST_L2, 5)
    close = cv2.dilate(furniture, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * int(0.5 / resolution) + 1,) * 2))
    reach_px = 0.3 / resolution
    near_solid_furniture = cv2.dilate(
        (free & ~without_clutter(furnished, SOLID_BLOB_M2 / pixel_m2)).astype(np.uint8),
        cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * int(reach_px) + 1,) * 2))
    narrowed, narrowing, furnished_openings = [], [], []
    for door in range(1, int(doorways.max(initial=0)) + 1):
        pixels = doorways == door
        plain_width = float(clearance_plain[pixels].max())
        if plain_width * resolution < 0.2:
            continue  # a touching pair of rooms, not an opening
        narrowed.append(bool(close[pixels].any()))
        furnished_openings.append(bool(near_solid_furniture[pixels].any()))
        narrowing.append(1 - float(clearance_furnished[pixels].max()) / plain_width)
    # Legs and chair crosses count as free: only furniture a robot cannot pass between narrows a passage.
    solid = without_clutter(furnished, 0.05 / pixel_m2)
    clearance_solid = cv2.distanceTransform(solid.astype(np.uint8), cv2.DIST_L2, 5)
    axis = free_space_skeleton(free, 0.3 / resolution).skeleton & (2 * clearance_plain * resolution <= 2.6)
    narrowed_axis = axis & (clearance_solid < clearance_plain * 2 / 3)
    return {
        "furniture_share": 100 * float(furniture.sum()) / max(float(free.sum()), 1.0),
        "blobs_per_m2": (count - 1) / free_m2,
        "blob_share_by_area": blob_share,
        "area_share_by_area": area_share,
        "wall_touching_share": 100 * float(areas[touching].sum() / max(areas.sum(), 1e-12)),
        "partitions_per_100m2": 100 * partitions / free_m2,
        "free_blocks_per_100m2": 100 * free_blocks / free_m2,
        "leg_clusters_per_100m2": 100 * clusters / free_m2,
        "furnished_rooms": 100 * float(np.mean(furnished_rooms)) if furnished_rooms else 0.0,
        "narrowed_passages": 100 * float(narrowed_axis.sum()) / max(float(axis.sum()), 1.0),
        "narrowed_doorways": 100 * float(np.mean(narrowed)) if narrowed else 0.0,
        "doorway_narrowing": 100 * float(np.mean(narrowing)) if narrowing else 0.0,
        "furnished_openings": 100 * float(np.mean(furnished_openings)) if furnished_openings else 0.0,
        "slit_ends_per_100m2": 100 * _slit_ends(free, furnished, resolution) / free_m2,
    }


def _slit_ends(free: np.ndarray, furnished: np.ndarray, resolution: float) -> int:
    """Dead ends of the skeleton of ``furnished`` (voronoi's clutter and free-standing blobs counted as free, side
    branches pruned) in gaps narrower than ``SLIT_WIDTH_M`` with furniture within their clearance (plus 1.5 px):
    a slit between a cabinet and a wall, which voronoi's skeleton enters."""
    solid = without_clutter(furnished, CLUTTER_AREA_M2 / resolution**2, FREE_STANDING_AREA_M2 / resolution**2)
    skeleton = free_space_skeleton(solid, 0.3 / resolution)
    lines = skeleton.skeleton.astype(np.uint8)
    around = cv2.filter2D(lines, -1, np.ones((3, 3), np.float32), borderType=cv2.BORDER_CONSTANT)
    to_furniture = cv2.distanceTransform((~(free & ~solid)).astype(np.uint8), cv2.DIST_L2, 5)
    ends = ((lines > 0) & (around == 2) & (2 * skeleton.clearance * resolution < SLIT_WIDTH_M)
            & (to_furniture <= skeleton.clearance + 1.5))
    return int(ends.sum())
