"""Generalized Voronoi diagram (skeleton) of free space, shared by ``voronoi`` and ``vrf``.

The skeleton is computed by topology-preserving thinning of the free-space mask
(Zhang & Suen, 1984), so every hole in free space (a pillar, a piece of furniture)
keeps a loop of skeleton around it. Short spurs are pruned. Along the skeleton,
the clearance (Euclidean distance to the nearest obstacle pixel) is what both
segmenters read: a local minimum of clearance is a doorway candidate, and the two
nearest obstacle points of such a point span the *critical line* that closes the
doorway.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

# 8-neighbourhood in clockwise order starting north: P2 .. P9 of Zhang & Suen.
_RING = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


def _thinning_tables() -> tuple[np.ndarray, np.ndarray]:
    """Deletion tables of the two Zhang-Suen sub-iterations, indexed by the 8-bit ring code."""
    first = np.zeros(256, dtype=bool)
    second = np.zeros(256, dtype=bool)
    for code in range(256):
        p = [(code >> i) & 1 for i in range(8)]  # p[0] = P2 (north) ... p[7] = P9 (north-west)
        neighbours = sum(p)
        transitions = sum(1 for i in range(8) if p[i] == 0 and p[(i + 1) % 8] == 1)
        if not (2 <= neighbours <= 6 and transitions == 1):
            continue
        north, east, south, west = p[0], p[2], p[4], p[6]
        first[code] = north * east * south == 0 and east * south * west == 0
        second[code] = north * east * west == 0 and north * south * west == 0
    return first, second


_DELETE_FIRST, _DELETE_SECOND = _thinning_tables()


def thin(mask: np.ndarray) -> np.ndarray:
    """Thin a binary mask to a one-pixel-wide, 8-connected skeleton with the same topology.

    Parameters
    ----------
    mask : (H, W) bool array

    Returns
    -------
    (H, W) bool array, a subset of ``mask``.

    Notes
    -----
    Zhang-Suen thinning, evaluated only on the current border pixels so the cost
    grows with the area of the mask, not with area times thickness.
    """
    height, width = mask.shape
    image = np.zeros((height + 2, width + 2), dtype=np.uint8)
    image[1:-1, 1:-1] = mask
    flat = image.ravel()
    stride = width + 2
    offsets = np.array([dr * stride + dc for dr, dc in _RING], dtype=np.int64)
    weights = (1 << np.arange(8)).astype(np.int64)
    background = (cv2.erode(image, np.ones((3, 3), np.uint8)) == 0) & (image == 1)
    candidates = np.flatnonzero(background)
    while candidates.size:
        removed_any = []
        for table in (_DELETE_FIRST, _DELETE_SECOND):
            candidates = candidates[flat[candidates] == 1]
            codes = (flat[candidates[:, None] + offsets[None, :]].astype(np.int64) * weights).sum(axis=1)
            doomed = candidates[table[codes]]
            flat[doomed] = 0
            removed_any.append(doomed)
        removed = np.concatenate(removed_any)
        if removed.size == 0:
            break
        touched = np.zeros(flat.size, dtype=bool)
        touched[(removed[:, None] + offsets[None, :]).ravel()] = True
        candidates = np.flatnonzero(touched & (flat == 1))
    return image[1:-1, 1:-1].astype(bool)


def _ring_codes(mask: np.ndarray) -> np.ndarray:
    """8-bit code of the 8-neighbourhood of every pixel (bit i = neighbour ``_RING[i]``)."""
    padded = np.pad(mask.astype(np.uint8), 1)
    height, width = mask.shape
    codes = np.zeros(mask.shape, dtype=np.uint8)
    for bit, (dr, dc) in enumerate(_RING):
        codes |= padded[1 + dr:1 + dr + height, 1 + dc:1 + dc + width] << bit
    return codes


def _branch_table() -> np.ndarray:
    """Number of skeleton branches leaving a pixel, by ring code (0-to-1 transitions around it)."""
    table = np.zeros(256, dtype=np.int8)
    for code in range(256):
        p = [(code >> i) & 1 for i in range(8)]
        table[code] = sum(1 for i in range(8) if p[i] == 0 and p[(i + 1) % 8] == 1)
        if code == 255:
            table[code] = 0
    return table


_BRANCHES = _branch_table()


def skeleton_branches(skeleton: np.ndarray) -> np.ndarray:
    """Branches leaving every skeleton pixel: 1 at end points, 2 along a curve, 3 or more at junctions."""
    return np.where(skeleton, _BRANCHES[_ring_codes(skeleton)], 0).astype(np.int8)


def _trace_spur(skeleton: np.ndarray, branches: np.ndarray, start: tuple[int, int],
                max_length: float) -> tuple[list[tuple[int, int]], tuple[int, int] | None]:
    """Pixels from end point ``start`` up to (not including) the first junction, and that junction.

    The junction is None when the walk ends elsewhere (an isolated curve) or grows
    longer than ``max_length``.
    """
    height, width = skeleton.shape
    path = [start]
    visited = {start}
    current = start
    while len(path) <= max_length:
        row, col = current
        steps = [(row + dr, col + dc) for dr, dc in sorted(_RING, key=lambda d: abs(d[0]) + abs(d[1]))
                 if 0 <= row + dr < height and 0 <= col + dc < width and skeleton[row + dr, col + dc]
                 and (row + dr, col + dc) not in visited]
        if not steps:
            return path, None
        junctions = [step for step in steps if branches[step] >= 3]
        if junctions:
            return path, junctions[0]
        current = steps[0]
        visited.add(current)
        path.append(current)
    return path, None


def prune_spurs(skeleton: np.ndarray, clearance: np.ndarray, min_length_px: float, rounds: int = 3) -> np.ndarray:
    """Remove side branches that end in free space and are short relative to the clearance.

    A branch from an end point to the first junction is removed when it is shorter
    than ``min_length_px`` plus the clearance at the junction (the branches that
    thinning leaves towards the corners of a room reach about that far). Loops and
    branches between junctions are never removed, so the skeleton stays connected.

    Parameters
    ----------
    skeleton : (H, W) bool array
    clearance : (H, W) float array, distance to the nearest obstacle in pixels
    min_length_px : float
    rounds : int
        Pruning is repeated this many times (removing a branch can turn a junction
        into part of a new spur).

    Returns
    -------
    (H, W) bool array
    """
    skeleton = skeleton.copy()
    max_length = min_length_px + float(clearance.max(initial=0.0)) + 2
    for _ in range(rounds):
        branches = skeleton_branches(skeleton)
        changed = False
        for start in map(tuple, np.argwhere(branches == 1)):
            if not skeleton[start]:
                continue
            path, junction = _trace_spur(skeleton, branches, start, max_length)
            if junction is not None and len(path) < min_length_px + clearance[junction]:
                rows, cols = zip(*path)
                skeleton[list(rows), list(cols)] = False
                changed = True
        if not changed:
            break
        skeleton = thin(skeleton)
    return skeleton


@dataclass
class FreeSpaceSkeleton:
    """The skeleton of a free-space mask and what is read along it.

    Attributes
    ----------
    free : (H, W) bool array, the free space it was computed on
    skeleton : (H, W) bool array
    clearance : (H, W) float32 array, Euclidean distance (pixels) to the nearest non-free pixel
    nearest : (H, W, 2) int32 array, (row, col) of that nearest non-free pixel
    """

    free: np.ndarray
    skeleton: np.ndarray
    clearance: np.ndarray
    nearest: np.ndarray


def nearest_obstacle(free: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clearance and nearest non-free pixel of every pixel.

    The image border counts as an obstacle, so a map whose free space touches its
    edge is closed there.

    Returns
    -------
    clearance : (H, W) float32, distance in pixels (0 on non-free pixels)
    nearest : (H, W, 2) int32, (row, col) of the nearest non-free pixel (or border pixel)
    """
    height, width = free.shape
    padded = np.zeros((height + 2, width + 2), dtype=np.uint8)
    padded[1:-1, 1:-1] = free
    clearance, labels = cv2.distanceTransformWithLabels(padded, cv2.DIST_L2, cv2.DIST_MASK_5,
                                                        labelType=cv2.DIST_LABEL_PIXEL)
    zero_rows, zero_cols = np.nonzero(padded == 0)
    table = np.zeros((labels.max() + 1, 2), dtype=np.int32)
    table[labels[zero_rows, zero_cols], 0] = zero_rows - 1
    table[labels[zero_rows, zero_cols], 1] = zero_cols - 1
    nearest = table[labels[1:-1, 1:-1]]
    np.clip(nearest[..., 0], 0, height - 1, out=nearest[..., 0])
    np.clip(nearest[..., 1], 0, width - 1, out=nearest[..., 1])
    return clearance[1:-1, 1:-1].astype(np.float32), nearest


def free_space_skeleton(free: np.ndarray, spur_length_px: float) -> FreeSpaceSkeleton:
    """Skeleton (generalized Voronoi diagram) of free space with its clearance.

    Parameters
    ----------
    free : (H, W) bool array
    spur_length_px : float
        Side branches shorter than this plus the clearance where they join are pruned.

    Returns
    -------
    FreeSpaceSkeleton
    """
    clearance, nearest = nearest_obstacle(free)
    skeleton = thin(free)
    skeleton = prune_spurs(skeleton, clearance, spur_length_px)
    return FreeSpaceSkeleton(free=free, skeleton=skeleton, clearance=clearance, nearest=nearest)


def basis_points(point: tuple[int, int], free: np.ndarray, clearance: np.ndarray,
                 nearest: np.ndarray, min_angle: float = np.deg2rad(110)) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """The two nearest obstacle points on opposite sides of a skeleton point.

    The first is the nearest non-free pixel; the second is the nearest non-free
    pixel whose direction from ``point`` differs from the first by at least
    ``min_angle``. None when there is no such second point within twice the
    clearance (the point is not between two walls).
    """
    row, col = point
    first = (int(nearest[row, col, 0]), int(nearest[row, col, 1]))
    radius = int(np.ceil(2.0 * clearance[row, col])) + 2
    height, width = free.shape
    r0, r1 = max(row - radius, 0), min(row + radius + 1, height)
    c0, c1 = max(col - radius, 0), min(col + radius + 1, width)
    window = ~free[r0:r1, c0:c1]
    rows, cols = np.nonzero(window)
    rows = rows + r0
    cols = cols + c0
    # The image border is an obstacle too.
    border_rows, border_cols = [], []
    if r0 == 0:
        border_cols.extend(range(c0, c1)); border_rows.extend([-1] * (c1 - c0))
    if r1 == height:
        border_cols.extend(range(c0, c1)); border_rows.extend([height] * (c1 - c0))
    if c0 == 0:
        border_rows.extend(range(r0, r1)); border_cols.extend([-1] * (r1 - r0))
    if c1 == width:
        border_rows.extend(range(r0, r1)); border_cols.extend([width] * (r1 - r0))
    if border_rows:
        rows = np.concatenate([rows, np.array(border_rows)])
        cols = np.concatenate([cols, np.array(border_cols)])
    if rows.size == 0:
        return None
    d_row, d_col = rows - row, cols - col
    first_angle = np.arctan2(first[0] - row, first[1] - col)
    angles = np.arctan2(d_row, d_col)
    difference = np.abs((angles - first_angle + np.pi) % (2 * np.pi) - np.pi)
    opposite = difference >= min_angle
    if not opposite.any():
        return None
    distances = np.hypot(d_row, d_col)
    distances[~opposite] = np.inf
    best = int(np.argmin(distances))
    if distances[best] > 2.0 * clearance[row, col] + 2:
        return None
    second = (int(np.clip(rows[best], 0, height - 1)), int(np.clip(cols[best], 0, width - 1)))
    return first, second


def draw_critical_line(barrier: np.ndarray, point: tuple[int, int], ends: tuple[tuple[int, int], tuple[int, int]]) -> None:
    """Draw the critical line ``end0 - point - end1`` into a uint8 barrier image (value 1)."""
    (r0, c0), (r1, c1) = ends
    row, col = point
    cv2.line(barrier, (int(c0), int(r0)), (int(col), int(row)), 1, 1, cv2.LINE_8)
    cv2.line(barrier, (int(col), int(row)), (int(c1), int(r1)), 1, 1, cv2.LINE_8)


MAX_WORKING_PIXELS = 4_000_000


def working_factor(resolution: float, working_resolution: float, shape: tuple[int, int] | None = None,
                   max_pixels: int = MAX_WORKING_PIXELS) -> int:
    """Integer downsampling factor from ``resolution`` to the working grid.

    The factor brings ``resolution`` closest to, but not coarser than,
    ``working_resolution``; for a map of ``shape`` it is raised further until the
    working grid has at most ``max_pixels`` pixels, which bounds time and memory
    on huge maps (a 10000 x 10000 map at 0.05 m/px is worked on at 0.25 m/px).
    """
    factor = max(1, int(np.floor(working_resolution / resolution + 1e-6))) if working_resolution > 0 else 1
    if shape is not None:
        factor = max(factor, int(np.ceil(np.sqrt(shape[0] * shape[1] / max_pixels))))
    return factor


@dataclass
class SkeletonGraph:
    """The skeleton cut into chains of pixels between junctions.

    Attributes
    ----------
    chains : list of (L, 2) int arrays
        Ordered (row, col) pixels of each chain (a curve between two junctions or
        end points, or a closed loop without junction).
    chain_junctions : list of (int, int)
        Junction index at the start and at the end of each chain, -1 for a free end.
    junctions : list of (K, 2) int arrays
        The pixels of each junction (adjacent junction pixels form one junction).
    """

    chains: list[np.ndarray]
    chain_junctions: list[tuple[int, int]]
    junctions: list[np.ndarray]


def skeleton_graph(skeleton: np.ndarray) -> SkeletonGraph:
    """Decompose a one-pixel-wide skeleton into chains and junctions.

    Parameters
    ----------
    skeleton : (H, W) bool array

    Returns
    -------
    SkeletonGraph
    """
    branches = skeleton_branches(skeleton)
    # A junction pixel's neighbours often touch each other diagonally, so the
    # junction takes its 8-neighbourhood on the skeleton to really separate the chains.
    is_junction = cv2.dilate((branches >= 3).astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool) & skeleton
    _, junction_labels = cv2.connectedComponents(is_junction.astype(np.uint8), connectivity=8, ltype=cv2.CV_32S)
    junction_pixels = _pixels_by_label(junction_labels)
    curve = skeleton & ~is_junction
    _, curve_labels = cv2.connectedComponents(curve.astype(np.uint8), connectivity=8, ltype=cv2.CV_32S)
    neighbour_table, index_of = _curve_neighbours(curve)
    padded_junctions = np.pad(junction_labels, 1)
    chains: list[np.ndarray] = []
    ends: list[tuple[int, int]] = []
    for pixels in _pixels_by_label(curve_labels):
        ordered = _order_chain(pixels, neighbour_table, index_of)
        chains.append(ordered)
        first = _touching_junctions(padded_junctions, ordered[0])
        last = _touching_junctions(padded_junctions, ordered[-1])
        start = first[0] if first else -1
        others = [j for j in last if j != start]
        if others:
            end = others[0]
        elif len(ordered) > 1 and start in last:
            end = start
        else:
            end = -1
        ends.append((start, end))
    return SkeletonGraph(chains=chains, chain_junctions=ends, junctions=junction_pixels)


def _pixels_by_label(labels: np.ndarray) -> list[np.ndarray]:
    """(row, col) pixels of each positive label 1..N, in label order."""
    flat = labels.ravel()
    order = np.argsort(flat, kind="stable")
    counts = np.bincount(flat, minlength=int(labels.max(initial=0)) + 1)
    bounds = np.cumsum(counts)
    width = labels.shape[1]
    groups = []
    for label in range(1, counts.size):
        index = order[bounds[label - 1]:bounds[label]]
        groups.append(np.stack([index // width, index % width], axis=1))
    return groups


# Ring order with the four 4-neighbours first: on a staircase the 4-neighbour is the next pixel.
_WALK = tuple(sorted(_RING, key=lambda d: abs(d[0]) + abs(d[1])))


def _curve_neighbours(curve: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every curve pixel, the indices of its 8-neighbours on the curve (-1 where none).

    Returns the (N, 8) neighbour table (columns in ``_WALK`` order) and the (H, W)
    image of pixel indices (-1 off the curve); pixels are indexed in row-major order.
    """
    height, width = curve.shape
    index_of = np.full((height + 2, width + 2), -1, dtype=np.int64)
    rows, cols = np.nonzero(curve)
    index_of[rows + 1, cols + 1] = np.arange(rows.size)
    table = np.stack([index_of[rows + 1 + dr, cols + 1 + dc] for dr, dc in _WALK], axis=1)
    return table, index_of[1:-1, 1:-1]


def _order_chain(pixels: np.ndarray, neighbour_table: np.ndarray, index_of: np.ndarray) -> np.ndarray:
    """Order the pixels of a simple 8-connected curve from one end to the other."""
    if len(pixels) <= 2:
        return pixels
    ids = index_of[pixels[:, 0], pixels[:, 1]]
    local = {int(g): i for i, g in enumerate(ids)}
    neighbours = [[local[int(n)] for n in neighbour_table[g] if n >= 0] for g in ids]
    degrees = [len(n) for n in neighbours]
    start = int(np.argmin(degrees))  # an end, or any pixel of a closed loop
    order = [start]
    visited = [False] * len(pixels)
    visited[start] = True
    current = start
    while True:
        step = next((n for n in neighbours[current] if not visited[n]), None)
        if step is None:
            break
        visited[step] = True
        order.append(step)
        current = step
    if len(order) < len(pixels):  # a stray pixel beside the curve: keep it at the end
        order.extend(i for i in range(len(pixels)) if not visited[i])
    return pixels[order]


def _touching_junctions(padded_junctions: np.ndarray, pixel: np.ndarray) -> list[int]:
    """Indices of the junctions that touch ``pixel`` (8-neighbourhood)."""
    row, col = int(pixel[0]), int(pixel[1])
    window = padded_junctions[row:row + 3, col:col + 3].ravel().tolist()
    return sorted({j - 1 for j in window if j > 0})


def chain_clearance(graph: "SkeletonGraph", skeleton: FreeSpaceSkeleton, index: int,
                    junction_clearance: np.ndarray) -> np.ndarray:
    """Clearance along chain ``index``, with the largest clearance of each end junction added at its end.

    The junction values (``junction_clearance[j]``, the largest clearance of
    junction j) let a local minimum near the end of a short chain see the wider
    space beyond the junction.
    """
    chain = graph.chains[index]
    start, end = graph.chain_junctions[index]
    head = junction_clearance[[start]] if start >= 0 else np.empty(0, np.float32)
    tail = junction_clearance[[end]] if end >= 0 else np.empty(0, np.float32)
    return np.concatenate([head, skeleton.clearance[chain[:, 0], chain[:, 1]], tail]).astype(np.float32)


@dataclass
class ChainProfiles:
    """Clearance along every chain with the extremes of the windows before and after each chain pixel.

    Attributes
    ----------
    pixels : (M, 2) int array, every chain pixel (chains concatenated in order)
    chain : (M,) int array, the chain of each pixel
    value : (M,) float array, clearance at the pixel
    before_min, after_min, before_max, after_max : (M,) float arrays
        Extremes of the ``reach`` profile values just before / after the pixel
        (end junctions included, see :func:`chain_clearance`); +inf / -inf where
        the window is empty.
    profiles : (P,) float array
        The profiles laid end to end, ``reach`` NaNs before, between and after them.
    positions : (M,) int array, the index of every chain pixel in ``profiles``
    """

    pixels: np.ndarray
    chain: np.ndarray
    value: np.ndarray
    before_min: np.ndarray
    after_min: np.ndarray
    before_max: np.ndarray
    after_max: np.ndarray
    profiles: np.ndarray
    positions: np.ndarray


def chain_profiles(graph: "SkeletonGraph", skeleton: FreeSpaceSkeleton, reach: int) -> ChainProfiles:
    """Window extremes of the clearance profile of every chain pixel, in one vectorised pass.

    Profiles are laid end to end with ``reach`` empty values between them, so no
    window crosses from one chain into another.
    """
    reach = max(1, int(reach))
    junction_clearance = np.array([skeleton.clearance[p[:, 0], p[:, 1]].max() for p in graph.junctions],
                                  dtype=np.float32)
    pieces, positions, chain_ids, pixel_list = [], [], [], []
    cursor = reach
    for index, chain in enumerate(graph.chains):
        if len(chain) == 0:
            continue
        profile = chain_clearance(graph, skeleton, index, junction_clearance)
        first = 1 if graph.chain_junctions[index][0] >= 0 else 0
        pieces.append(profile)
        pieces.append(np.full(reach, np.nan, dtype=np.float32))
        positions.append(cursor + first + np.arange(len(chain)))
        chain_ids.append(np.full(len(chain), index))
        pixel_list.append(chain)
        cursor += len(profile) + reach
    if not pieces:
        empty = np.empty(0)
        return ChainProfiles(np.empty((0, 2), np.int64), np.empty(0, np.int64), empty, empty, empty, empty, empty,
                             np.full(2 * reach, np.nan), np.empty(0, np.int64))
    values = np.concatenate([np.full(reach, np.nan, dtype=np.float32)] + pieces + [np.full(reach, np.nan, np.float32)])
    low = np.where(np.isnan(values), np.inf, values)
    high = np.where(np.isnan(values), -np.inf, values)
    forward_min = np.lib.stride_tricks.sliding_window_view(low, reach).min(axis=1)  # min of values[j:j + reach]
    forward_max = np.lib.stride_tricks.sliding_window_view(high, reach).max(axis=1)
    at = np.concatenate(positions)
    return ChainProfiles(
        pixels=np.concatenate(pixel_list), chain=np.concatenate(chain_ids), value=values[at].astype(np.float64),
        before_min=forward_min[at - reach], after_min=forward_min[at + 1],
        before_max=forward_max[at - reach], after_max=forward_max[at + 1], profiles=values, positions=at)


def fill_small_obstacles(free: np.ndarray, max_extent_px: float) -> np.ndarray:
    """Free space with small isolated obstacles (chairs, table legs, plants) counted as free.

    An obstacle is filled when it is an 8-connected component of non-free pixels
    that does not touch the image border and fits in a ``max_extent_px`` square;
    walls are connected to the outline or longer than that, so they stay.
    """
    if max_extent_px < 1:
        return free
    count, parts, stats, _ = cv2.connectedComponentsWithStats((~free).astype(np.uint8), connectivity=8)
    height, width = free.shape
    left, top = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
    box_w, box_h = stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]
    small = ((np.maximum(box_w, box_h) <= max_extent_px) & (left > 0) & (top > 0)
             & (left + box_w < width) & (top + box_h < height))
    small[0] = False
    return free | small[parts]
