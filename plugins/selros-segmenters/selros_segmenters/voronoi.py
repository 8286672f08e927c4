"""Voronoi segmentation (Bormann et al., ICRA 2016).

The generalized Voronoi diagram (skeleton) of free space is followed chain by
chain; where the clearance along it has a local minimum (nothing nearby along
the skeleton is narrower) and the space clearly widens on at least one side, the
point is a *critical point* (a doorway or a narrow passage). The *critical line* from its nearest obstacle point through the
point to the nearest obstacle point on the opposite side closes the passage.
Free space cut along all critical lines falls into pieces; pieces that are too
small, or that share much of their border with a neighbour (the line crossed open
space rather than a doorway), are merged. The pieces are then grown back over the
cut lines so every free pixel lies in one segment.
"""

from __future__ import annotations

import heapq

import cv2
import numpy as np
from pydantic import Field
from scipy.spatial import cKDTree

from selros_core.interfaces import Segmenter
from selros_core.types import OccupancyMap

from .common import (
    CLUTTER_AREA_M2,
    FREE_STANDING_AREA_M2,
    RoomAreaParams,
    area_limits_px,
    bounding_slices,
    coarse_free,
    complete_segmentation,
    components,
    fine_labels,
    free_space,
    grow_regions,
    relabel_sequential,
    without_clutter,
)
from .skeleton import (
    ChainProfiles,
    FreeSpaceSkeleton,
    SkeletonGraph,
    basis_points,
    chain_profiles,
    draw_critical_line,
    free_space_skeleton,
    skeleton_graph,
    working_factor,
)


def critical_points(skeleton: FreeSpaceSkeleton, graph: SkeletonGraph, max_passage_px: float,
                    window_px: float, rise_ratio: float, min_spacing_px: float,
                    tolerance_px: float = 0.0, stop_ratio: float = 0.0) -> list[tuple[int, int]]:
    """Skeleton pixels where the clearance has a pronounced local minimum along the skeleton.

    Parameters
    ----------
    skeleton : FreeSpaceSkeleton
    graph : SkeletonGraph
    max_passage_px : float
        Only passages narrower than this (twice the clearance) are critical.
    window_px : float
        Along the skeleton, nothing within this distance on either side may be
        narrower than the point, and the clearance must rise by ``rise_ratio``
        within it on at least one side.
    rise_ratio : float
        How much wider (factor) the space must become on one side at least.
    min_spacing_px : float
        Of two critical points closer than this, only the narrower one is kept.
    tolerance_px : float
        A point counts as a minimum when no clearance within the window is smaller
        by more than this (a doorway as wide as the corridor it opens onto).
    stop_ratio : float
        When above 1, on each side only the stretch before the clearance first reaches
        ``stop_ratio`` times the point's is checked for narrower places: beyond it lies the room
        the passage opens into, and a narrower place there (a gap between a cabinet and the far
        wall) belongs to that room. 0 (or any value up to 1, which nothing could stop before)
        checks the whole window.

    Returns
    -------
    list of (row, col), narrowest first.
    """
    reach = max(1, int(round(window_px)))
    profiles = chain_profiles(graph, skeleton, reach)
    value = profiles.value
    critical = ((2 * value <= max_passage_px) & np.isfinite(profiles.before_min) & np.isfinite(profiles.after_min)
                & (np.maximum(profiles.before_max, profiles.after_max) >= rise_ratio * value))
    if stop_ratio > 1:
        critical[critical] = _minimum_until_rise(profiles, np.flatnonzero(critical), reach, stop_ratio, tolerance_px)
    else:
        critical &= (value <= profiles.before_min + tolerance_px) & (value <= profiles.after_min + tolerance_px)
    candidates = [(float(value[i]), int(profiles.pixels[i, 0]), int(profiles.pixels[i, 1]))
                  for i in np.flatnonzero(critical)]
    candidates.sort()
    blocked = np.zeros(skeleton.free.shape, dtype=np.uint8)
    radius = max(0, int(np.ceil(min_spacing_px)) - 1)
    kept: list[tuple[int, int]] = []
    for _, row, col in candidates:
        if not blocked[row, col]:
            kept.append((row, col))
            cv2.circle(blocked, (col, row), radius, 1, -1)
    return kept


def _minimum_until_rise(profiles: ChainProfiles, index: np.ndarray, reach: int, stop_ratio: float,
                        tolerance_px: float) -> np.ndarray:
    """Whether each chain pixel ``index`` is a minimum (within ``tolerance_px``) on both sides up to where the
    clearance first reaches ``stop_ratio`` times its own, within ``reach`` (see :func:`critical_points`)."""
    windows = np.lib.stride_tricks.sliding_window_view(np.nan_to_num(profiles.profiles, nan=np.inf), reach)
    at = profiles.positions[index]
    value = profiles.value[index]
    is_minimum = np.ones(index.size, dtype=bool)
    for start in range(0, index.size, 4096):  # bounded memory: 4096 windows of each side at a time
        part = slice(start, start + 4096)
        for window in (windows[at[part] + 1], windows[at[part] - reach][:, ::-1]):  # nearest value first
            risen = window >= stop_ratio * value[part, None]
            stop = np.where(risen.any(axis=1), risen.argmax(axis=1), reach)
            before_rise = np.where(np.arange(reach) < stop[:, None], window, np.inf).min(axis=1)
            is_minimum[part] &= value[part] <= before_rise + tolerance_px
    return is_minimum


def runs_along_passage(free: np.ndarray, point: tuple[int, int], end: tuple[int, int], half_length_px: float,
                       min_share: float = 0.8) -> bool:
    """Whether the obstacle at ``end`` (a basis point of ``point``) has a straight face along the passage.

    The face runs through ``end`` perpendicular to the critical line: on both sides, at ``min_share``
    of the steps up to ``half_length_px`` at least (scanned walls are ragged), the pixel one step
    behind the face line is an obstacle and the pixel two steps in front of it is free. A wall along
    a room or corridor runs on; a door's jamb ends within the wall's thickness.

    Parameters
    ----------
    free : (H, W) bool array
        Free space; beyond the image's edge counts as obstacle.
    point : (row, col)
        The critical point.
    end : (row, col)
        One end of its critical line, an obstacle pixel.
    half_length_px : float
        How far the face is followed on each side of ``end``, in pixels.
    min_share : float
        The share of those steps that must show the face, on each side.

    Returns
    -------
    bool
    """
    normal = np.array(point, dtype=np.float64) - np.array(end, dtype=np.float64)
    length = float(np.hypot(*normal))
    steps = round(half_length_px)
    if length < 1e-9 or steps < 1:
        return False
    normal /= length
    tangent = np.array([-normal[1], normal[0]])
    offsets = np.concatenate([-np.arange(1, steps + 1), np.arange(1, steps + 1)])[:, None] * tangent
    behind = np.rint(np.array(end) + offsets - normal).astype(int)
    front = np.rint(np.array(end) + offsets + 2 * normal).astype(int)
    shape = np.array(free.shape)
    wall = ~((behind >= 0) & (behind < shape)).all(axis=1)  # beyond the image's edge is an obstacle
    wall[~wall] = ~free[behind[~wall, 0], behind[~wall, 1]]
    face = wall & ((front >= 0) & (front < shape)).all(axis=1)
    face[face] = free[front[face, 0], front[face, 1]]
    return bool(face[:steps].mean() >= min_share and face[steps:].mean() >= min_share)


def free_furniture(free: np.ndarray, resolution: float) -> np.ndarray:
    """Obstacle pixels of blobs that touch no wall, fit in a ``FURNITURE_EXTENT_M`` square and are at least
    ``FURNITURE_THICKNESS_M`` thick somewhere: tables with chairs, desks; not the thin wall piece between
    two doors, nor a block of rooms standing in a hall.

    Parameters
    ----------
    free : (H, W) bool array
        Free space; a blob touching the image's edge touches a wall.
    resolution : float
        Metres per pixel.

    Returns
    -------
    (H, W) bool array
    """
    obstacles = np.pad(~free, 1, constant_values=True).astype(np.uint8)
    count, blobs, stats, _ = cv2.connectedComponentsWithStats(obstacles, connectivity=8, ltype=cv2.CV_32S)
    depth = cv2.distanceTransform(obstacles, cv2.DIST_L2, 3)
    thickest = np.zeros(count, dtype=np.float32)
    np.maximum.at(thickest, blobs.ravel(), depth.ravel())
    extent = np.maximum(stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]) * resolution
    furniture = (extent <= FURNITURE_EXTENT_M) & (2 * thickest * resolution >= FURNITURE_THICKNESS_M)
    furniture[0] = furniture[blobs[0, 0]] = False
    return furniture[blobs[1:-1, 1:-1]]


def region_borders(labels: np.ndarray) -> dict[tuple[int, int], int]:
    """Length in pixel edges of the border between every pair of 4-adjacent labels (both > 0)."""
    base = int(labels.max(initial=0)) + 1
    keys = []
    for a, b in ((labels[:, :-1], labels[:, 1:]), (labels[:-1, :], labels[1:, :])):
        differ = (a != b) & (a > 0) & (b > 0)
        low = np.minimum(a[differ], b[differ]).astype(np.int64)
        high = np.maximum(a[differ], b[differ]).astype(np.int64)
        keys.append(low * base + high)
    unique, counts = np.unique(np.concatenate(keys), return_counts=True)
    return {(int(key // base), int(key % base)): int(count) for key, count in zip(unique, counts)}


def piece_perimeters(labels: np.ndarray) -> np.ndarray:
    """Perimeter in pixel edges of every label (edges to another label, to non-free space or to the image border)."""
    padded = np.pad(labels, 1)
    centre = padded[1:-1, 1:-1]
    perimeter = np.zeros(int(labels.max(initial=0)) + 1, dtype=np.int64)
    for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        shifted = padded[1 + dr:1 + dr + labels.shape[0], 1 + dc:1 + dc + labels.shape[1]]
        differ = (centre != shifted) & (centre > 0)
        perimeter += np.bincount(centre[differ], minlength=perimeter.size)
    return perimeter


class PieceGraph:
    """Region adjacency graph of pieces with areas, perimeters and shared border lengths, merged in place."""

    def __init__(self, labels: np.ndarray) -> None:
        self.labels = relabel_sequential(labels)
        count = int(self.labels.max(initial=0))
        self.area = np.bincount(self.labels.ravel(), minlength=count + 1).astype(np.int64)
        self.perimeter = piece_perimeters(self.labels)
        self.neighbours: dict[int, dict[int, int]] = {label: {} for label in range(1, count + 1)}
        for (a, b), length in region_borders(self.labels).items():
            self.neighbours[a][b] = length
            self.neighbours[b][a] = length
        self.owner = np.arange(count + 1)

    def longest_border(self, label: int) -> tuple[int, int] | None:
        """The neighbour sharing the longest border with ``label`` and that length, or None."""
        if not self.neighbours[label]:
            return None
        best = max(self.neighbours[label], key=lambda n: (self.neighbours[label][n], -n))
        return best, self.neighbours[label][best]

    def merge(self, source: int, destination: int) -> None:
        """Merge piece ``source`` into ``destination``."""
        shared = self.neighbours[source].pop(destination, 0)
        self.neighbours[destination].pop(source, None)
        for other, length in self.neighbours.pop(source).items():
            del self.neighbours[other][source]
            self.neighbours[destination][other] = self.neighbours[destination].get(other, 0) + length
            self.neighbours[other][destination] = self.neighbours[destination][other]
        self.area[destination] += self.area[source]
        self.perimeter[destination] += self.perimeter[source] - 2 * shared
        self.owner[source] = destination

    def result(self) -> np.ndarray:
        owner = self.owner.copy()
        while True:  # follow merge chains to their final piece
            jumped = owner[owner]
            if (jumped == owner).all():
                break
            owner = jumped
        return relabel_sequential(owner[self.labels])


def merge_pieces(labels: np.ndarray, min_area_px: float, max_merge_area_px: float,
                 border_fraction: float) -> np.ndarray:
    """Merge pieces that are too small or weakly separated from a neighbour.

    First, smallest first, every piece below ``min_area_px`` joins the neighbour it
    shares the longest border with. Then, smallest first, a piece not larger than
    ``max_merge_area_px`` that shares more than ``border_fraction`` of its perimeter
    with one neighbour joins it (and the pieces around the grown one are examined
    again). Merging only grows pieces, so the first rule never applies again.

    Parameters
    ----------
    labels : (H, W) int array, pieces tiling free space (0 elsewhere)
    min_area_px, max_merge_area_px : float
    border_fraction : float

    Returns
    -------
    (H, W) int32 array, sequential labels.
    """
    graph = PieceGraph(labels)

    def small(label: int) -> int | None:
        best = graph.longest_border(label)
        return best[0] if best is not None and graph.area[label] < min_area_px else None

    def weakly_separated(label: int) -> int | None:
        best = graph.longest_border(label)
        if best is None or graph.area[label] > max_merge_area_px:
            return None
        return best[0] if best[1] > border_fraction * graph.perimeter[label] else None

    for rule in (small, weakly_separated):
        heap = [(int(graph.area[label]), label) for label in graph.neighbours]
        heapq.heapify(heap)
        while heap:
            area, label = heapq.heappop(heap)
            if label not in graph.neighbours or area != graph.area[label]:
                continue  # merged away, or grown since it was queued
            destination = rule(label)
            if destination is None:
                continue
            graph.merge(label, destination)
            heapq.heappush(heap, (int(graph.area[destination]), destination))
            if rule is weakly_separated:
                for other in graph.neighbours[destination]:
                    heapq.heappush(heap, (int(graph.area[other]), other))
    return graph.result()


# Open cells (:func:`open_cells`); set on lab_a_scan and the offices of vrf_train, then left alone:
OPENING_TOLERANCE = 0.45  # cosine: a wall running more than this towards the other tip is not a cell's side
CELL_DEPTH_RATIO = 3.0  # a cell's area is at most this times the square of its width (not a corridor's dead end)
CELL_TIP_RADIUS_M = 0.5  # wall tips are found in discs of this radius: walls up to about 0.25 m thick
CELL_TIP_SHARE = 0.22  # of which obstacles cover at most this share
# Set on generated cell plans (cabinets and pillars beside every opening at the door rate), as jamb_tip_radius_m:
JAMB_TIP_SHARE = 0.25  # obstacle share of a wall tip in the smaller disc of jamb_tip_radius_m
CELL_OPENING_DESCRIPTION = ("a small room whose opening runs between two wall tips at most this far apart is split "
                            "off (cells open to an aisle); 0 turns this off, m")
JAMB_TIP_DESCRIPTION = ("wall ends are also looked for in discs of this radius (at most the 0.5 m of the first "
                        "discs), where a cabinet or pillar against the end fills the larger disc; 0 turns this off, m")
CELL_OPENING_SHARE = 0.35  # an open cell's opening makes at most this share of its perimeter
CELL_REST_BORDER_FRACTION = 0.2  # as voronoi's merge_border_fraction
# Free-standing furniture (:func:`free_furniture`); set on generated cell plans and vrf_train offices:
FURNITURE_EXTENT_M = 4.0  # longest side of its bounding box at most this (a block of rooms is larger)
FURNITURE_THICKNESS_M = 0.4  # and at least this thick somewhere (walls are thinner)


def wall_tips(free: np.ndarray, radius_px: float, max_obstacle_share: float = CELL_TIP_SHARE,
              min_offset: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """Free ends of thin walls (door jambs, the side walls of cells open to an aisle).

    An obstacle pixel on the edge of free space is a tip when the obstacle covers at most
    ``max_obstacle_share`` of the disc of ``radius_px`` around it (a thin wall, not a wall
    block or the middle of a wall) and the obstacle's centroid in that disc lies at least
    ``min_offset`` times the radius away (the wall runs off to one side). Adjacent tip
    pixels count once: the one whose centroid lies farthest away.

    Returns
    -------
    tips : (N, 2) int array of (row, col)
    directions : (N, 2) float array, the unit (row, col) direction from each tip into its wall
    """
    obstacle = (~free).astype(np.float32)
    radius = max(1, int(round(radius_px)))
    rows, cols = np.mgrid[-radius:radius + 1, -radius:radius + 1].astype(np.float32)
    disc = (rows**2 + cols**2 <= radius**2).astype(np.float32)
    count = cv2.filter2D(obstacle, -1, disc, borderType=cv2.BORDER_CONSTANT)
    edge = (obstacle > 0) & (cv2.dilate(free.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0)
    thin = edge & (count <= max_obstacle_share * disc.sum())
    thin[:radius], thin[-radius:], thin[:, :radius], thin[:, -radius:] = False, False, False, False
    pixels = np.argwhere(thin)
    if not len(pixels):  # also every map smaller than the disc
        return np.zeros((0, 2), dtype=np.int64), np.zeros((0, 2))
    all_windows = np.lib.stride_tricks.sliding_window_view(obstacle, disc.shape)
    centre = np.zeros((len(pixels), 2))
    for start in range(0, len(pixels), 4096):  # bounded memory: 4096 windows at a time
        chunk = pixels[start:start + 4096] - radius
        windows = all_windows[chunk[:, 0], chunk[:, 1]] * disc
        centre[start:start + 4096] = np.stack([(windows * rows).sum(axis=(1, 2)), (windows * cols).sum(axis=(1, 2))],
                                              axis=1) / np.maximum(windows.sum(axis=(1, 2)), 1)[:, None]
    offset = np.hypot(centre[:, 0], centre[:, 1])
    keep = offset >= min_offset * radius  # centre: the obstacle's centroid relative to the pixel
    pixels, centre, offset = pixels[keep], centre[keep], offset[keep]
    tip = np.zeros(free.shape, dtype=np.uint8)
    tip[pixels[:, 0], pixels[:, 1]] = 1
    label = cv2.connectedComponents(tip, connectivity=8, ltype=cv2.CV_32S)[1][pixels[:, 0], pixels[:, 1]]
    order = np.lexsort((-offset, label))
    first = np.ones(order.size, dtype=bool)
    first[1:] = label[order][1:] != label[order][:-1]
    chosen = order[first]
    return pixels[chosen], centre[chosen] / np.maximum(offset[chosen], 1e-9)[:, None]


def cell_wall_tips(free: np.ndarray, px_per_m: float, jamb_tip_radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Wall tips for :func:`open_cells`: :func:`wall_tips` in discs of ``CELL_TIP_RADIUS_M``, and
    in discs of ``jamb_tip_radius_m`` (obstacle share up to ``JAMB_TIP_SHARE``) farther than
    ``CELL_TIP_RADIUS_M`` from every first tip.

    A cabinet or pillar against a wall's end fills the larger disc, so the end has no tip
    there; the smaller disc sees the wall's end beside it.

    Parameters
    ----------
    free : (H, W) bool array
        Free space of the map.
    px_per_m : float
        Pixels per metre.
    jamb_tip_radius_m : float
        Radius of the second, smaller disc, m (at most ``CELL_TIP_RADIUS_M``); 0 or less finds
        only the first tips.

    Returns
    -------
    tips : (N, 2) int array of (row, col)
    directions : (N, 2) float array, the unit (row, col) direction from each tip into its wall
    """
    radius_px = CELL_TIP_RADIUS_M * px_per_m
    tips, directions = wall_tips(free, radius_px)
    if jamb_tip_radius_m <= 0:
        return tips, directions
    jamb_tips, jamb_directions = wall_tips(free, jamb_tip_radius_m * px_per_m, JAMB_TIP_SHARE)
    if len(tips) and len(jamb_tips):
        apart = cKDTree(tips).query(jamb_tips)[0] > radius_px
        jamb_tips, jamb_directions = jamb_tips[apart], jamb_directions[apart]
    return np.concatenate([tips, jamb_tips]), np.concatenate([directions, jamb_directions])


def open_cells(pieces: np.ndarray, free: np.ndarray, clearance: np.ndarray, tips: np.ndarray, directions: np.ndarray,
               max_opening_px: float, min_area_px: float, max_area_px: float, max_opening_share: float) -> np.ndarray:
    """Split off small rooms whose opening runs between two wall tips (cells open to an aisle or hall).

    Every straight line through free space between two wall tips at most ``max_opening_px``
    apart is drawn where neither wall runs along the line towards the other tip (the cosine of
    their angle at most ``OPENING_TOLERANCE``): the side walls of a cell, with or without jambs.
    Of an oblique line between door jambs on the two walls of a corridor, one wall runs towards
    the other tip. A part of a piece that these lines bound is made a segment of its own when
    its area is within ``min_area_px``-``max_area_px``, the lines make at most
    ``max_opening_share`` of its perimeter (walls close it on the other sides) and the rest of
    its piece keeps at least ``min_area_px``, and :func:`_open_cell` holds. Other parts stay
    with their piece, so a line across a corridor cuts nothing.

    Parameters
    ----------
    pieces : (H, W) int array, pieces tiling ``free`` (0 on pixels to be grown over)
    free : (H, W) bool array
    clearance : (H, W) float array, distance of every pixel to the nearest obstacle, px
    tips, directions : (N, 2) arrays, from :func:`wall_tips`
    max_opening_px, min_area_px, max_area_px, max_opening_share : float

    Returns
    -------
    (H, W) int array: ``pieces`` itself when no cell is found, else sequential labels tiling ``free``.
    """
    barrier = np.zeros(free.shape, dtype=np.uint8)
    steps = np.linspace(0.15, 0.85, 16)[None, :, None]
    for first in range(len(tips) - 1):
        gaps = tips[first + 1:] - tips[first]
        distance = np.hypot(gaps[:, 0], gaps[:, 1])
        unit = gaps / np.maximum(distance, 1e-9)[:, None]
        opening = ((distance <= max_opening_px) & (unit @ directions[first] <= OPENING_TOLERANCE)
                   & (np.einsum("ij,ij->i", unit, directions[first + 1:]) >= -OPENING_TOLERANCE))
        if not opening.any():
            continue
        along = np.round(tips[first] + steps * gaps[opening][:, None, :]).astype(int)  # (lines, steps, 2)
        for second in (first + 1 + np.flatnonzero(opening))[free[along[..., 0], along[..., 1]].all(axis=1)]:
            cv2.line(barrier, (int(tips[first, 1]), int(tips[first, 0])), (int(tips[second, 1]), int(tips[second, 0])),
                     1, 1, cv2.LINE_8)
    if not barrier.any():
        return pieces
    count, parts, stats, _ = cv2.connectedComponentsWithStats((free & (barrier == 0)).astype(np.uint8),
                                                              connectivity=4, ltype=cv2.CV_32S)
    beside_line = cv2.dilate(barrier, np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], np.uint8)) > 0
    area = stats[:, cv2.CC_STAT_AREA]
    candidates = np.flatnonzero(np.bincount(parts[beside_line], minlength=count) > 0)
    candidates = candidates[(candidates > 0) & (area[candidates] >= min_area_px) & (area[candidates] <= max_area_px)]
    piece_area = np.bincount(pieces.ravel())
    first_new = int(pieces.max()) + 1
    new_label = np.zeros(count, dtype=np.int64)
    for label in candidates:
        left, top, width, height = stats[label, :4]
        window = (slice(max(top - 1, 0), top + height + 1), slice(max(left - 1, 0), left + width + 1))
        part = parts[window] == label
        rest = piece_area[pieces[window][part].max()] - area[label]
        if rest >= min_area_px and _open_cell(part, barrier[window], clearance[window], max_opening_share):
            new_label[label] = first_new + label
    if not new_label.any():
        return pieces
    split = np.where(new_label[parts] > 0, new_label[parts], pieces)
    split[barrier > 0] = 0
    split = np.where(free, split, 0)
    # What is left of a piece that lost a cell joins the neighbour it shares much of its border with
    # (a strip of the room the cell's segment had grown into), as merge_pieces would have merged it.
    shortened = np.unique(pieces[new_label[parts] > 0])
    area_now = np.bincount(split.ravel())
    perimeter = piece_perimeters(split)
    borders: dict[int, tuple[int, int]] = {}
    for (a, b), length in region_borders(split).items():
        for source, destination in ((a, b), (b, a)):
            if length > borders.get(source, (0, 0))[1]:
                borders[source] = (destination, length)
    for source in shortened[(shortened > 0) & (shortened < area_now.size)]:
        if source in borders and area_now[source] <= max_area_px:
            destination, length = borders[source]
            if length > CELL_REST_BORDER_FRACTION * perimeter[source]:
                split[split == source] = destination
    return relabel_sequential(grow_regions(split, free))


def split_open_cells(labels: np.ndarray, resolution: float, max_opening_m: float, clutter_area_m2: float,
                     free_standing_area_m2: float, jamb_tip_radius_m: float, min_area_m2: float = 1.5,
                     max_area_m2: float = 12.0) -> np.ndarray:
    """:func:`open_cells` on a finished segmentation (``morphological``, ``distance``, ``vrf``).

    Parameters
    ----------
    labels : (H, W) int array, segments on every free pixel, 0 elsewhere
    resolution : float, metres per pixel
    max_opening_m : float, the widest opening between two wall tips, m (0 returns ``labels``)
    clutter_area_m2, free_standing_area_m2 : float
        Obstacle blobs counted as free while tips and openings are found (see
        :func:`selros_segmenters.common.without_clutter`), m².
    jamb_tip_radius_m : float, the smaller disc of :func:`cell_wall_tips`, m (0: one disc only)
    min_area_m2, max_area_m2 : float, area limits of a cell, m²

    Returns
    -------
    (H, W) int32 array, segments on the same free pixels.
    """
    segmented = labels > 0
    if max_opening_m <= 0 or not segmented.any():
        return labels
    # The free space's bounding box, with room for the tips' discs: the same tips, on fewer pixels.
    window = bounding_slices(segmented, margin=int(np.ceil(CELL_TIP_RADIUS_M / resolution)) + 2)
    free = segmented[window]
    filled = without_clutter(free, clutter_area_m2 / resolution**2, free_standing_area_m2 / resolution**2)
    clearance = cv2.distanceTransform(np.pad(filled, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    tips, directions = cell_wall_tips(filled, 1 / resolution, jamb_tip_radius_m)
    cells = open_cells(labels[window], filled, clearance, tips, directions, max_opening_m / resolution,
                       min_area_m2 / resolution**2, max_area_m2 / resolution**2, CELL_OPENING_SHARE)
    result = np.zeros(labels.shape, dtype=np.int32)
    result[window] = np.where(free, cells, 0)
    return result


def _open_cell(part: np.ndarray, barrier: np.ndarray, clearance: np.ndarray, max_opening_share: float) -> bool:
    """Whether a part bounded by opening lines is a cell.

    The lines make at most ``max_opening_share`` of its perimeter (walls close it on the other
    sides), the line pixels beside it form one run (one opening, not a stretch of corridor between
    two lines), and its area is at most ``CELL_DEPTH_RATIO`` times the square of its widest passage
    (twice its largest clearance): not the dead end of a narrow corridor.
    """
    padded = np.pad(part, 1)
    line = np.pad(barrier > 0, 1)
    perimeter = on_line = 0
    for d_row, d_col in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        shifted = (slice(1 + d_row, padded.shape[0] - 1 + d_row), slice(1 + d_col, padded.shape[1] - 1 + d_col))
        perimeter += int((part & ~padded[shifted]).sum())
        on_line += int((part & line[shifted]).sum())
    if on_line > max_opening_share * perimeter:
        return False
    beside = cv2.dilate(part.astype(np.uint8), np.ones((3, 3), np.uint8)) & barrier
    width = 2.0 * float(clearance[part].max())
    return cv2.connectedComponents(beside, connectivity=8)[0] == 2 and part.sum() <= CELL_DEPTH_RATIO * width**2


def segment_voronoi(free: np.ndarray, resolution: float, *, min_room_area_m2: float = 1.5,
                    max_merge_area_m2: float = 12.0, max_passage_width_m: float = 2.6,
                    rise_window_m: float = 3.5, rise_ratio: float = 1.5, min_critical_spacing_m: float = 0.3,
                    merge_border_fraction: float = 0.2, clearance_tolerance_m: float = 0.05, spur_length_m: float = 0.3,
                    working_resolution_m: float = 0.05, clutter_area_m2: float = CLUTTER_AREA_M2,
                    free_standing_area_m2: float = FREE_STANDING_AREA_M2, max_cell_opening_m: float = 2.6,
                    jamb_tip_radius_m: float = 0.35, straight_face_m: float = 0.3,
                    minimum_stop_ratio: float = 2.0) -> np.ndarray:
    """Voronoi room segmentation of a free-space mask.

    Parameters
    ----------
    free : (H, W) bool array
        Free space (see :func:`selros_segmenters.common.free_space`).
    resolution : float
        Metres per pixel.
    min_room_area_m2 : float
        Pieces smaller than this are merged into a neighbour.
    max_merge_area_m2 : float
        Only pieces up to this area are merged for sharing much of their border.
    max_passage_width_m : float
        Passages wider than this are never cut.
    rise_window_m : float
        Distance along the skeleton on both sides of a critical point within which
        nothing is narrower and the space widens on at least one side.
    rise_ratio : float
        Factor by which the clearance must grow on one side at least.
    min_critical_spacing_m : float
        Critical points closer than this keep only the narrowest.
    merge_border_fraction : float
        A piece that shares more than this fraction of its perimeter with one
        neighbour is merged into it.
    clearance_tolerance_m : float
        A point is a clearance minimum when nothing within the window is narrower by
        more than this.
    spur_length_m : float
        Skeleton side branches shorter than this plus the local clearance are pruned.
    working_resolution_m : float
        The skeleton is computed on a grid downsampled to about this resolution
        (never upsampled); labels are grown back at full resolution.
    clutter_area_m2 : float
        Obstacle blobs smaller than this (legs of tables and chairs, bins) count as
        free while the skeleton is computed; segments still cover only free pixels.
    free_standing_area_m2 : float
        Compact obstacle blobs touching nothing (at least half the square of their longer
        side: round pillars, plants, solid tables) smaller than this, in m², are free for
        the skeleton too; a wall piece between two doors is long and thin and stays.
    max_cell_opening_m : float
        A room of up to ``max_merge_area_m2`` whose opening runs between two wall tips at
        most this far apart, and makes at most ``CELL_OPENING_SHARE`` (0.35) of its perimeter, is split off (cells
        open to an aisle across most of their width, where the clearance never narrows);
        0 turns this off (see :func:`open_cells`).
    jamb_tip_radius_m : float
        Wall ends are also looked for in discs of this radius, where a cabinet or pillar against
        the end fills the larger disc (:func:`cell_wall_tips`); 0 turns this off.
    straight_face_m : float
        No cut where a critical line runs from a wall whose face runs straight along the passage
        this far on both sides of the line's end (:func:`runs_along_passage`) to free-standing
        furniture (:func:`free_furniture`: a table or desk beside a wall narrows a room, a doorway
        lies between jambs); 0 turns this off.
    minimum_stop_ratio : float
        The search for a place narrower than a critical point ends, on each side, where the
        clearance has grown by this factor (the room the passage opens into), so a gap between
        furniture and the far wall of a room at least this many times as wide as its door does
        not hide the door; 0 (or any value up to 1) searches the whole ``rise_window_m`` (see
        :func:`critical_points`). The rise test itself always uses the whole window.

    Returns
    -------
    (H, W) int32 array, segments 1..N on free pixels, 0 elsewhere.

    Raises
    ------
    SelrosError
        If the mask is empty, has no free pixel or more than 10000 x 10000 pixels, or
        the resolution is not positive or so coarse that the smallest room is less
        than one pixel.
    """
    free = free_space(free, resolution, min_area_m2=0.0)  # checks shape, resolution and that something is free
    window = bounding_slices(free, margin=1)
    labels = np.zeros(free.shape, dtype=np.int32)
    labels[window] = _segment_voronoi_crop(
        free[window], resolution, min_room_area_m2=min_room_area_m2, max_merge_area_m2=max_merge_area_m2,
        max_passage_width_m=max_passage_width_m, rise_window_m=rise_window_m, rise_ratio=rise_ratio,
        min_critical_spacing_m=min_critical_spacing_m, merge_border_fraction=merge_border_fraction,
        clearance_tolerance_m=clearance_tolerance_m, spur_length_m=spur_length_m,
        working_resolution_m=working_resolution_m, clutter_area_m2=clutter_area_m2,
        free_standing_area_m2=free_standing_area_m2, max_cell_opening_m=max_cell_opening_m,
        jamb_tip_radius_m=jamb_tip_radius_m, straight_face_m=straight_face_m, minimum_stop_ratio=minimum_stop_ratio)
    return labels


def _segment_voronoi_crop(free: np.ndarray, resolution: float, *, min_room_area_m2: float,
                          max_merge_area_m2: float, max_passage_width_m: float, rise_window_m: float,
                          rise_ratio: float, min_critical_spacing_m: float, merge_border_fraction: float,
                          clearance_tolerance_m: float, spur_length_m: float, working_resolution_m: float,
                          clutter_area_m2: float, free_standing_area_m2: float,
                          max_cell_opening_m: float, jamb_tip_radius_m: float, straight_face_m: float,
                          minimum_stop_ratio: float) -> np.ndarray:
    factor = working_factor(resolution, working_resolution_m, free.shape)
    coarse = coarse_free(without_clutter(free, clutter_area_m2 / resolution**2,
                                         free_standing_area_m2 / resolution**2), factor)
    step = resolution * factor
    min_area_px, max_merge_px = area_limits_px(min_room_area_m2, max(max_merge_area_m2, min_room_area_m2 * 1.001),
                                               step)
    skeleton = free_space_skeleton(coarse, spur_length_m / step)
    graph = skeleton_graph(skeleton.skeleton)
    points = critical_points(skeleton, graph, max_passage_width_m / step, rise_window_m / step, rise_ratio,
                             min_critical_spacing_m / step, clearance_tolerance_m / step, minimum_stop_ratio)
    if straight_face_m > 0:
        furniture = free_furniture(coarse, step)
        if furniture.any():
            # A basis point lies within twice the clearance plus 2 of its point (one more for rounding): far from
            # furniture, none is on it.
            to_furniture = cv2.distanceTransform((~furniture).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            points = [point for point in points
                      if to_furniture[point] > 2 * skeleton.clearance[point] + 3
                      or not _wall_to_furniture(skeleton, point, straight_face_m / step, furniture)]
    pieces = cut_at_critical_points(skeleton, points)
    pieces = merge_pieces(pieces, min_area_px, max_merge_px, merge_border_fraction)
    if max_cell_opening_m > 0:
        tips, directions = cell_wall_tips(coarse, 1 / step, jamb_tip_radius_m)
        pieces = open_cells(pieces, coarse, skeleton.clearance, tips, directions, max_cell_opening_m / step,
                            min_area_px, max_merge_px, CELL_OPENING_SHARE)
    seeds = fine_labels(pieces, factor, free.shape)
    return complete_segmentation(np.where(free, seeds, 0), free)


def _wall_to_furniture(skeleton: FreeSpaceSkeleton, point: tuple[int, int], half_length_px: float,
                       furniture: np.ndarray) -> bool:
    """Whether the critical line of ``point`` runs from a straight wall (:func:`runs_along_passage`) to
    free-standing furniture (``furniture``, see :func:`free_furniture`)."""
    ends = basis_points(point, skeleton.free, skeleton.clearance, skeleton.nearest)
    return ends is not None and any(furniture[other] and runs_along_passage(skeleton.free, point, wall, half_length_px)
                                    for wall, other in (ends, ends[::-1]))


def cut_at_critical_points(skeleton: FreeSpaceSkeleton, points: list[tuple[int, int]]) -> np.ndarray:
    """Pieces of free space after drawing the critical line of every critical point, grown back over the lines."""
    barrier = np.zeros(skeleton.free.shape, dtype=np.uint8)
    for point in points:
        ends = basis_points(point, skeleton.free, skeleton.clearance, skeleton.nearest)
        if ends is not None:
            draw_critical_line(barrier, point, ends)
    pieces = components(skeleton.free & (barrier == 0))
    return grow_regions(pieces, skeleton.free)


class VoronoiSegmenter(Segmenter):
    """Voronoi segmentation: split free space at narrow passages of its generalized Voronoi diagram."""

    class Params(RoomAreaParams):
        min_room_area_m2: float = Field(1.5, gt=0, description="pieces smaller than this are merged into a neighbour, m²")
        max_room_area_m2: float = Field(1000.0, gt=0, description="not used for splitting: the Voronoi split has no upper area limit, m²")
        min_free_area_m2: float = Field(0.1, ge=0, description="free-space specks smaller than this are dropped, m²")
        max_merge_area_m2: float = Field(12.0, gt=0, description="only pieces up to this area merge for sharing much border, m²")
        max_passage_width_m: float = Field(2.6, gt=0, description="passages wider than this are never cut, m")
        rise_window_m: float = Field(3.5, gt=0, description="along the skeleton, nothing within this distance of a critical point is narrower, and the space widens within it on one side at least, m")
        rise_ratio: float = Field(1.5, gt=1, description="factor by which the clearance must grow on one side of a critical point at least")
        min_critical_spacing_m: float = Field(0.3, gt=0, description="of critical points closer than this only the narrowest is kept, m")
        merge_border_fraction: float = Field(0.2, gt=0, le=1, description="a piece sharing more than this fraction of its perimeter with one neighbour merges into it")
        clearance_tolerance_m: float = Field(0.05, ge=0, description="a point is a clearance minimum when nothing within the window is narrower by more than this, m")
        spur_length_m: float = Field(0.3, ge=0, description="skeleton side branches shorter than this plus the local clearance are pruned, m")
        working_resolution_m: float = Field(0.05, gt=0, description="the skeleton is computed on a grid downsampled to about this resolution, m/px")
        clutter_area_m2: float = Field(CLUTTER_AREA_M2, ge=0, description="obstacle blobs smaller than this count as free while the skeleton is computed, m²")
        free_standing_area_m2: float = Field(FREE_STANDING_AREA_M2, ge=0, description="compact obstacle blobs touching nothing (pillars, plants, solid tables) smaller than this count as free for the skeleton too, m²")
        max_cell_opening_m: float = Field(2.6, ge=0, description=CELL_OPENING_DESCRIPTION)
        jamb_tip_radius_m: float = Field(0.35, ge=0, le=CELL_TIP_RADIUS_M, description=JAMB_TIP_DESCRIPTION)
        straight_face_m: float = Field(0.3, ge=0, description="no cut where a critical line runs from a wall face running straight this far on both sides of its end to free-standing furniture (a table beside a wall); 0 turns this off, m")
        minimum_stop_ratio: float = Field(2.0, ge=0, description="the search for a narrower place than a critical point along the skeleton ends where the clearance has grown by this factor on each side (the room beyond); 0 (or any value up to 1) searches the whole rise window")

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        p = self.params
        free = free_space(occupancy.cells, occupancy.resolution, p.min_free_area_m2)
        return segment_voronoi(
            free, occupancy.resolution, min_room_area_m2=p.min_room_area_m2, max_merge_area_m2=p.max_merge_area_m2,
            max_passage_width_m=p.max_passage_width_m, rise_window_m=p.rise_window_m, rise_ratio=p.rise_ratio,
            min_critical_spacing_m=p.min_critical_spacing_m, merge_border_fraction=p.merge_border_fraction,
            clearance_tolerance_m=p.clearance_tolerance_m, spur_length_m=p.spur_length_m,
            working_resolution_m=p.working_resolution_m, clutter_area_m2=p.clutter_area_m2,
            free_standing_area_m2=p.free_standing_area_m2, max_cell_opening_m=p.max_cell_opening_m,
            jamb_tip_radius_m=p.jamb_tip_radius_m, straight_face_m=p.straight_face_m,
            minimum_stop_ratio=p.minimum_stop_ratio)
