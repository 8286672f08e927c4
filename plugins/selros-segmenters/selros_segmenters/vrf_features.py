"""The Voronoi graph of the Voronoi Random Field and the geometric features of its nodes.

Nodes are placed along the free-space skeleton (:mod:`selros_segmenters.skeleton`):
one per junction, and along every chain one per ``spacing`` stretch, at the
narrowest pixel of that stretch, so a doorway always carries a node. Edges join
consecutive nodes of a chain and the end nodes of a chain to its junctions.

Every feature is in metres, square metres or a ratio, so a model trained at one
resolution applies at another. The features follow Friedman, Pasula & Fox (2007):
the clearance of the node and how it compares with the clearance along the graph
on both sides (a doorway is a pronounced minimum), the node's degree, and the
shape of a simulated 360° range scan from the node (area, perimeter, compactness,
the narrowest width through the node, the number of gaps).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from .skeleton import FreeSpaceSkeleton, SkeletonGraph, chain_profiles
from .voronoi import piece_perimeters

FEATURE_NAMES = (
    "clearance_m",
    "rise_near_min",      # min over both sides of the largest clearance within 0.75 m, / clearance
    "rise_near_max",      # max over both sides, within 0.75 m
    "rise_far_min",       # same within 2 m
    "rise_far_max",
    "dip_near",           # smallest clearance within 0.75 m on either side, / clearance
    "dip_far",            # within 2 m
    "degree",
    "is_junction",
    "scan_mean_m",
    "scan_std_m",
    "scan_min_m",
    "scan_max_m",
    "scan_width_m",       # smallest sum of two opposite rays
    "scan_width_ratio",   # scan width / (2 clearance)
    "scan_area_m2",
    "scan_perimeter_m",
    "scan_compactness",   # 4 pi area / perimeter^2
    "scan_gaps",          # jumps of more than 0.5 m between neighbouring rays
    "scan_elongation",    # longest / shortest axis of the scan's second moments
    "neighbour_clearance_ratio",  # mean clearance of graph neighbours / clearance
    "near_obstacle_log_area",     # log10 m² of the obstacle the nearest obstacle pixel belongs to
    "far_obstacle_log_area",      # same for the obstacle hit by the ray opposite the nearest obstacle
    "on_bridge",                  # 1 when an edge of the node is a bridge of the graph (cutting it splits the graph)
)

NEAR_WINDOW_M = 0.75
FAR_WINDOW_M = 2.0
SCAN_RAYS = 24
SCAN_RANGE_M = 5.0
GAP_JUMP_M = 0.5


@dataclass
class VoronoiGraph:
    """Nodes on the skeleton and the edges between them.

    Attributes
    ----------
    rows, cols : (N,) int arrays, node pixels
    edges : (E, 2) int array, node index pairs (i < j, no duplicates)
    is_junction : (N,) bool array
    """

    rows: np.ndarray
    cols: np.ndarray
    edges: np.ndarray
    is_junction: np.ndarray

    @property
    def size(self) -> int:
        return int(self.rows.size)

    def degree(self) -> np.ndarray:
        return np.bincount(self.edges.ravel(), minlength=self.size) if self.edges.size else np.zeros(self.size, int)


def voronoi_graph(skeleton: FreeSpaceSkeleton, graph: SkeletonGraph, spacing_px: float) -> VoronoiGraph:
    """Place nodes along the skeleton and connect them.

    Parameters
    ----------
    skeleton : FreeSpaceSkeleton
    graph : SkeletonGraph
    spacing_px : float
        Distance between consecutive nodes of a chain, in pixels.

    Returns
    -------
    VoronoiGraph
    """
    clearance = skeleton.clearance
    rows: list[int] = []
    cols: list[int] = []
    junction_flags: list[bool] = []
    edges: list[tuple[int, int]] = []
    junction_node = []
    for pixels in graph.junctions:
        best = int(np.argmax(clearance[pixels[:, 0], pixels[:, 1]]))
        junction_node.append(len(rows))
        rows.append(int(pixels[best, 0]))
        cols.append(int(pixels[best, 1]))
        junction_flags.append(True)
    step = max(1, int(round(spacing_px)))
    for chain, (start, end) in zip(graph.chains, graph.chain_junctions):
        if len(chain) == 0:
            continue
        values = clearance[chain[:, 0], chain[:, 1]]
        nodes = []
        for begin in range(0, len(chain), step):
            best = begin + int(np.argmin(values[begin:begin + step]))
            nodes.append(len(rows))
            rows.append(int(chain[best, 0]))
            cols.append(int(chain[best, 1]))
            junction_flags.append(False)
        edges.extend(zip(nodes[:-1], nodes[1:]))
        if start >= 0:
            edges.append((junction_node[start], nodes[0]))
        if end >= 0:
            edges.append((nodes[-1], junction_node[end]))
    pairs = np.array(sorted({(min(a, b), max(a, b)) for a, b in edges if a != b}), dtype=np.int64).reshape(-1, 2)
    return VoronoiGraph(rows=np.array(rows, dtype=np.int64), cols=np.array(cols, dtype=np.int64),
                        edges=pairs, is_junction=np.array(junction_flags, dtype=bool))


def _profile_features(skeleton: FreeSpaceSkeleton, graph: SkeletonGraph, nodes: VoronoiGraph,
                      resolution: float) -> np.ndarray:
    """Clearance-profile features (rise and dip ratios on both sides) of every node; 1 at junctions."""
    out = np.ones((nodes.size, 6), dtype=np.float64)
    chain_nodes = np.flatnonzero(~nodes.is_junction)
    if chain_nodes.size == 0:
        return out
    columns = []
    for window_m in (NEAR_WINDOW_M, FAR_WINDOW_M):
        profiles = chain_profiles(graph, skeleton, int(round(window_m / resolution)))
        index_of = np.full(skeleton.free.shape, -1, dtype=np.int64)
        index_of[profiles.pixels[:, 0], profiles.pixels[:, 1]] = np.arange(len(profiles.pixels))
        at = index_of[nodes.rows[chain_nodes], nodes.cols[chain_nodes]]
        value = np.maximum(profiles.value[at], 0.5)

        def finite(values: np.ndarray) -> np.ndarray:
            return np.where(np.isfinite(values), values, value)

        before_max, after_max = finite(profiles.before_max[at]), finite(profiles.after_max[at])
        before_min, after_min = finite(profiles.before_min[at]), finite(profiles.after_min[at])
        columns.append((np.minimum(before_max, after_max) / value, np.maximum(before_max, after_max) / value,
                        np.minimum(before_min, after_min) / value))
    (near_lo, near_hi, near_dip), (far_lo, far_hi, far_dip) = columns
    out[chain_nodes] = np.stack([near_lo, near_hi, far_lo, far_hi, near_dip, far_dip], axis=1)
    return out


def scan_features(free: np.ndarray, rows: np.ndarray, cols: np.ndarray,
                  resolution: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Features of a simulated range scan from every node.

    Rays are cast on the free-space grid in ``SCAN_RAYS`` directions up to
    ``SCAN_RANGE_M``; the image border stops a ray.

    Returns
    -------
    summary : (N, 10) array, the columns of ``FEATURE_NAMES`` from scan_mean_m to scan_elongation
    angles : (SCAN_RAYS,) ray directions (radians, counter-clockwise from +col)
    hit_rows, hit_cols : (N, SCAN_RAYS) int arrays, the obstacle pixel each ray stopped at
        (outside the image for the border or the end of the range)
    """
    steps = max(2, int(np.ceil(SCAN_RANGE_M / resolution)))
    # A frame of obstacle as wide as the range stops every ray without bounds checks.
    padded = np.pad(~free, steps + 1, constant_values=True)
    flat = padded.ravel()
    stride = padded.shape[1]
    angles = np.arange(SCAN_RAYS) * (2 * np.pi / SCAN_RAYS)
    distance = np.arange(1, steps + 1, dtype=np.float64)
    offsets = (np.rint(np.outer(-np.sin(angles), distance)).astype(np.int64) * stride
               + np.rint(np.outer(np.cos(angles), distance)).astype(np.int64))  # (rays, steps)
    origin = (rows + steps + 1) * stride + cols + steps + 1
    ranges = np.empty((rows.size, SCAN_RAYS), dtype=np.float64)
    hit_pixels = np.empty((rows.size, SCAN_RAYS), dtype=np.int64)
    chunk = max(1, 2_000_000 // (SCAN_RAYS * steps))
    for begin in range(0, rows.size, chunk):
        hit = flat[origin[begin:begin + chunk, None, None] + offsets[None]]
        first = hit.argmax(axis=2)
        ranges[begin:begin + chunk] = distance[first]
        hit_pixels[begin:begin + chunk] = origin[begin:begin + chunk, None] + offsets[np.arange(SCAN_RAYS)[None, :], first]
    ranges *= resolution
    x = ranges * np.cos(angles)
    y = ranges * np.sin(angles)
    x_next, y_next = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    area = 0.5 * np.abs((x * y_next - x_next * y).sum(axis=1))
    perimeter = np.hypot(x_next - x, y_next - y).sum(axis=1)
    half = SCAN_RAYS // 2
    scan_width = (ranges[:, :half] + ranges[:, half:]).min(axis=1)
    gaps = (np.abs(ranges - np.roll(ranges, -1, axis=1)) > GAP_JUMP_M).sum(axis=1)
    xx, yy, xy = (x * x).mean(axis=1), (y * y).mean(axis=1), (x * y).mean(axis=1)
    spread = np.sqrt(((xx - yy) / 2) ** 2 + xy ** 2)
    major, minor = (xx + yy) / 2 + spread, np.maximum((xx + yy) / 2 - spread, 1e-9)
    summary = np.stack([ranges.mean(axis=1), ranges.std(axis=1), ranges.min(axis=1), ranges.max(axis=1), scan_width,
                        area, perimeter, 4 * np.pi * area / np.maximum(perimeter, 1e-9) ** 2, gaps,
                        np.sqrt(major / minor)], axis=1)
    # Pixel (row, col) hit by each ray, in the unpadded image (-1 beyond the border).
    hit_rows = hit_pixels // stride - (steps + 1)
    hit_cols = hit_pixels % stride - (steps + 1)
    return summary, angles, hit_rows, hit_cols


def node_features(skeleton: FreeSpaceSkeleton, graph: SkeletonGraph, nodes: VoronoiGraph,
                  resolution: float) -> np.ndarray:
    """The (N, len(FEATURE_NAMES)) feature matrix of the graph's nodes.

    Parameters
    ----------
    skeleton, graph : the skeleton the nodes were placed on
    nodes : VoronoiGraph
    resolution : float
        Metres per pixel of the grid the skeleton was computed on.
    """
    clearance_px = np.maximum(skeleton.clearance[nodes.rows, nodes.cols].astype(np.float64), 0.5)
    clearance_m = clearance_px * resolution
    profile = _profile_features(skeleton, graph, nodes, resolution)
    degree = nodes.degree().astype(np.float64)
    scan, angles, hit_rows, hit_cols = scan_features(skeleton.free, nodes.rows, nodes.cols, resolution)
    near_area, far_area = _obstacle_areas(skeleton, nodes, angles, hit_rows, hit_cols, resolution)
    width_ratio = scan[:, 4] / (2 * clearance_m)
    neighbour_sum = np.zeros(nodes.size)
    if nodes.edges.size:
        np.add.at(neighbour_sum, nodes.edges[:, 0], clearance_m[nodes.edges[:, 1]])
        np.add.at(neighbour_sum, nodes.edges[:, 1], clearance_m[nodes.edges[:, 0]])
    neighbour_ratio = np.where(degree > 0, neighbour_sum / np.maximum(degree, 1) / clearance_m, 1.0)
    features = np.column_stack([
        clearance_m, profile[:, 0], profile[:, 1], profile[:, 2], profile[:, 3], profile[:, 4], profile[:, 5],
        degree, nodes.is_junction.astype(np.float64),
        scan[:, 0], scan[:, 1], scan[:, 2], scan[:, 3], scan[:, 4], width_ratio, scan[:, 5], scan[:, 6],
        scan[:, 7], scan[:, 8], scan[:, 9], neighbour_ratio, near_area, far_area, bridge_nodes(nodes),
    ])
    return features


def _obstacle_areas(skeleton: FreeSpaceSkeleton, nodes: VoronoiGraph, angles: np.ndarray, hit_rows: np.ndarray,
                    hit_cols: np.ndarray, resolution: float) -> tuple[np.ndarray, np.ndarray]:
    """log10 area (m²) of the obstacle nearest to each node and of the one straight across from it.

    Obstacles are 8-connected components of non-free pixels; the image border and
    rays that reach no obstacle count as one very large obstacle (10^4 m²).
    """
    count, parts, stats, _ = cv2.connectedComponentsWithStats((~skeleton.free).astype(np.uint8), connectivity=8)
    log_area = np.log10(np.maximum(stats[:, cv2.CC_STAT_AREA], 1) * resolution ** 2)
    height, width = skeleton.free.shape
    touches_border = np.zeros(count, dtype=bool)
    touches_border[np.unique(np.concatenate([parts[0], parts[-1], parts[:, 0], parts[:, -1]]))] = True
    log_area[touches_border] = 4.0

    def area_at(r: np.ndarray, c: np.ndarray) -> np.ndarray:
        inside = (r >= 0) & (r < height) & (c >= 0) & (c < width)
        out = np.full(r.shape, 4.0)
        out[inside] = log_area[parts[r[inside], c[inside]]]
        out[inside & (parts[np.clip(r, 0, height - 1), np.clip(c, 0, width - 1)] == 0)] = 4.0
        return out

    near_r = skeleton.nearest[nodes.rows, nodes.cols, 0].astype(np.int64)
    near_c = skeleton.nearest[nodes.rows, nodes.cols, 1].astype(np.int64)
    direction = np.arctan2(-(near_r - nodes.rows), near_c - nodes.cols)
    opposite = np.rint(((direction + np.pi) % (2 * np.pi)) / (2 * np.pi / len(angles))).astype(np.int64) % len(angles)
    index = np.arange(nodes.size)
    return area_at(near_r, near_c), area_at(hit_rows[index, opposite], hit_cols[index, opposite])


def bridge_nodes(nodes: VoronoiGraph) -> np.ndarray:
    """1.0 for nodes with an edge whose removal disconnects the graph (a bridge), else 0.0.

    Iterative Tarjan bridge search: a doorway between rooms is usually a bridge of
    the Voronoi graph, a passage between furniture and a wall lies on a cycle.
    """
    size = nodes.size
    adjacency: list[list[tuple[int, int]]] = [[] for _ in range(size)]
    for edge, (a, b) in enumerate(nodes.edges.tolist()):
        adjacency[a].append((b, edge))
        adjacency[b].append((a, edge))
    order = [-1] * size
    low = [0] * size
    on_bridge = np.zeros(size)
    counter = 0
    for root in range(size):
        if order[root] >= 0:
            continue
        order[root] = low[root] = counter
        counter += 1
        stack = [(root, -1, iter(adjacency[root]))]
        while stack:
            node, via, neighbours = stack[-1]
            advanced = False
            for other, edge in neighbours:
                if edge == via:
                    continue
                if order[other] < 0:
                    order[other] = low[other] = counter
                    counter += 1
                    stack.append((other, edge, iter(adjacency[other])))
                    advanced = True
                    break
                low[node] = min(low[node], order[other])
            if advanced:
                continue
            stack.pop()
            if stack:
                parent = stack[-1][0]
                low[parent] = min(low[parent], low[node])
                if low[node] > order[parent]:
                    on_bridge[node] = on_bridge[parent] = 1.0
    return on_bridge


# Features of two adjacent pieces of a cut map (the learned merge of :mod:`.vrf`); "small" is the
# piece of smaller area. All in metres, square metres or ratios.
PAIR_FEATURE_NAMES = (
    "log_area_small",               # log10 m²
    "log_area_large",
    "border_m",                     # length of the shared border
    "border_per_perimeter_small",   # border / perimeter of the small piece
    "border_per_hull_small",        # border / perimeter of its convex hull (furniture notches do not count)
    "border_per_perimeter_large",
    "border_clearance_max_m",       # clearance along the border: half the width of the passage
    "border_clearance_mean_m",
    "clearance_small_m",            # largest clearance inside the small piece
    "clearance_large_m",
    "clearance_small_per_border",   # does the small piece widen beyond the passage
    "doorway_on_border",            # largest doorway marginal of a node near the border
    "compactness_small",            # 4 pi area / perimeter²
    "compactness_union",
    "solidity_small",               # area / convex hull area
    "solidity_large",
    "solidity_union",
    "neighbours_small",
    "border_parts",                 # separate stretches of border: passages around an obstacle
    "near_area_min_m2",             # free space of each piece within NEAR_RADIUS_M of the passage
    "near_area_max_m2",
)
NEAR_RADIUS_M = 1.5


def _convex_hulls(labels: np.ndarray) -> list[np.ndarray | None]:
    """Convex hull (pixel corners, OpenCV points) of every label 1..N; None for absent labels."""
    count = int(labels.max(initial=0))
    hulls: list[np.ndarray | None] = [None] * (count + 1)
    padded = np.pad(labels, 1)
    centre = padded[1:-1, 1:-1]
    edge = np.zeros(labels.shape, dtype=bool)  # the hull of a piece is the hull of its edge pixels
    for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        edge |= padded[1 + dr:1 + dr + labels.shape[0], 1 + dc:1 + dc + labels.shape[1]] != centre
    rows, cols = np.nonzero(edge & (labels > 0))
    values = labels[rows, cols]
    order = np.argsort(values, kind="stable")
    bounds = np.searchsorted(values[order], np.arange(1, count + 2))
    corners = np.array([(0, 0), (1, 0), (0, 1), (1, 1)], dtype=np.int32)
    for label in range(1, count + 1):
        chosen = order[bounds[label - 1]:bounds[label]]
        if chosen.size:
            points = np.stack([cols[chosen], rows[chosen]], axis=1).astype(np.int32)
            hulls[label] = cv2.convexHull((points[:, None, :] + corners[None]).reshape(-1, 2))
    return hulls


def pair_features(labels: np.ndarray, clearance: np.ndarray, doorway_image: np.ndarray,
                  resolution: float) -> tuple[list[tuple[int, int]], np.ndarray]:
    """Every pair of 4-adjacent pieces and its ``PAIR_FEATURE_NAMES`` features.

    Parameters
    ----------
    labels : (H, W) int array, pieces 1..N on free pixels, 0 elsewhere
    clearance : (H, W) float array, distance to the nearest obstacle in pixels
    doorway_image : (H, W) float array, doorway marginal of the nearest graph node (0 far from nodes)
    resolution : float, metres per pixel

    Returns
    -------
    pairs : list of (a, b) with a < b
    features : (len(pairs), len(PAIR_FEATURE_NAMES)) array
    """
    count = int(labels.max(initial=0))
    area = np.bincount(labels.ravel(), minlength=count + 1).astype(float)
    perimeter = np.maximum(piece_perimeters(labels).astype(float), 1.0)
    inner_clearance = np.zeros(count + 1)
    inner_clearance[1:] = ndimage.maximum(clearance, labels, np.arange(1, count + 1))
    hulls = _convex_hulls(labels)
    hull_perimeter = np.array([cv2.arcLength(h, True) if h is not None else 1.0 for h in hulls])
    hull_area = np.array([cv2.contourArea(h) if h is not None else 1.0 for h in hulls])
    keys, border_clearance, border_doorway, border_rows, border_cols = [], [], [], [], []
    for first, second in (((slice(None), slice(None, -1)), (slice(None), slice(1, None))),
                          ((slice(None, -1), slice(None)), (slice(1, None), slice(None)))):
        a, b = labels[first], labels[second]
        differ = (a != b) & (a > 0) & (b > 0)
        keys.append(np.minimum(a[differ], b[differ]).astype(np.int64) * (count + 1)
                    + np.maximum(a[differ], b[differ]))
        border_clearance.append(np.maximum(clearance[first][differ], clearance[second][differ]))
        border_doorway.append(np.maximum(doorway_image[first][differ], doorway_image[second][differ]))
        row, col = np.nonzero(differ)  # both "first" windows start at (0, 0): their indices are the map's
        border_rows.append(row)
        border_cols.append(col)
    keys = np.concatenate(keys)
    if keys.size == 0:
        return [], np.zeros((0, len(PAIR_FEATURE_NAMES)))
    border_clearance, border_doorway = np.concatenate(border_clearance), np.concatenate(border_doorway)
    border_rows, border_cols = np.concatenate(border_rows), np.concatenate(border_cols)
    unique, index, length = np.unique(keys, return_inverse=True, return_counts=True)
    pairs = [(int(key // (count + 1)), int(key % (count + 1))) for key in unique]
    neighbours = np.bincount(np.array(pairs).ravel(), minlength=count + 1)
    order = np.argsort(index, kind="stable")
    bounds = np.searchsorted(index[order], np.arange(unique.size + 1))
    near = int(np.ceil(NEAR_RADIUS_M / resolution))
    features = np.zeros((len(pairs), len(PAIR_FEATURE_NAMES)))
    for i, (a, b) in enumerate(pairs):
        members = order[bounds[i]:bounds[i + 1]]
        r, c = border_rows[members], border_cols[members]
        stretch = np.zeros((r.max() - r.min() + 3, c.max() - c.min() + 3), np.uint8)
        stretch[r - r.min() + 1, c - c.min() + 1] = 1
        parts = cv2.connectedComponents(cv2.dilate(stretch, np.ones((3, 3), np.uint8)), connectivity=8)[0] - 1
        widest = members[int(np.argmax(border_clearance[members]))]
        row, col = border_rows[widest], border_cols[widest]
        window = labels[max(row - near, 0):row + near + 1, max(col - near, 0):col + near + 1]
        near_a, near_b = np.count_nonzero(window == a), np.count_nonzero(window == b)
        small, large = (a, b) if (area[a], a) <= (area[b], b) else (b, a)
        border = float(length[i])
        union_perimeter = max(perimeter[small] + perimeter[large] - 2 * border, 1.0)
        union_hull = cv2.contourArea(cv2.convexHull(np.concatenate([hulls[small], hulls[large]])))
        clearance_max = float(border_clearance[members].max())
        features[i] = (
            np.log10(area[small] * resolution ** 2), np.log10(area[large] * resolution ** 2), border * resolution,
            border / perimeter[small], border / max(hull_perimeter[small], 1.0), border / perimeter[large],
            clearance_max * resolution, float(border_clearance[members].mean()) * resolution,
            inner_clearance[small] * resolution, inner_clearance[large] * resolution,
            inner_clearance[small] / max(clearance_max, 1.0), float(border_doorway[members].max()),
            4 * np.pi * area[small] / perimeter[small] ** 2,
            4 * np.pi * (area[small] + area[large]) / union_perimeter ** 2,
            area[small] / max(hull_area[small], 1.0), area[large] / max(hull_area[large], 1.0),
            (area[small] + area[large]) / max(union_hull, 1.0), neighbours[small], parts,
            min(near_a, near_b) * resolution ** 2, max(near_a, near_b) * resolution ** 2)
    return pairs, features
