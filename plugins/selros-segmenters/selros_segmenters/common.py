"""Helpers shared by every segmenter: free space, area limits, region growing, labels.

All functions work on numpy arrays. Free space is 4-connected (two free pixels that
touch only at a corner are not connected), so a diagonal gap between two wall pixels
never joins two rooms; obstacle blobs, their complement, are 8-connected. The
components of a thresholded distance map (room cores) are 8-connected.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Callable

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator
from selros_core.errors import SelrosError
from selros_core.types import FREE, OCCUPIED, UNKNOWN

MAX_PIXELS = 10_000 * 10_000
_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
_CHUNK = 1 << 22


# Obstacle blobs counted as floor while rooms are searched, by default: blobs under CLUTTER_AREA_M2 (chairs,
# bins) and compact ones touching nothing under FREE_STANDING_AREA_M2 (pillars, plants, solid tables)
# (`clutter_area_m2`, `free_standing_area_m2`; `vrf` uses them for its split of open cells).
CLUTTER_AREA_M2 = 0.25
FREE_STANDING_AREA_M2 = 4.0


class RoomAreaParams(BaseModel):
    """Parameters every segmenter shares; each segmenter's ``Params`` derives from it.

    Subclasses redeclare the fields to give algorithm-specific defaults.
    """

    model_config = ConfigDict(extra="forbid")

    min_room_area_m2: float = Field(1.0, gt=0, description="smallest area of a room, m²")
    max_room_area_m2: float = Field(50.0, gt=0, description="largest area of a room, m²")
    min_free_area_m2: float = Field(
        0.1, ge=0, description="connected free-space specks smaller than this are dropped (not free), m²")

    @model_validator(mode="after")
    def _check_limits(self) -> "RoomAreaParams":
        if self.min_room_area_m2 >= self.max_room_area_m2:
            raise ValueError(f"min_room_area_m2 ({self.min_room_area_m2}) must be smaller than "
                             f"max_room_area_m2 ({self.max_room_area_m2})")
        return self


def check_resolution(resolution: float) -> float:
    """Return ``resolution`` as a float, or raise if it is not a positive finite number.

    Parameters
    ----------
    resolution : float
        Metres per pixel.

    Raises
    ------
    SelrosError
        If the resolution is not a positive finite number.
    """
    if isinstance(resolution, bool) or not isinstance(resolution, numbers.Real):
        raise SelrosError(f"resolution must be a positive number of metres per pixel, got {resolution!r}")
    value = float(resolution)
    if not (math.isfinite(value) and value > 0):
        raise SelrosError(f"resolution must be a positive finite number of metres per pixel, got {resolution!r}")
    return value


def check_map_shape(array: np.ndarray) -> None:
    """Raise unless ``array`` is a non-empty 2-D map of at most 10000 x 10000 pixels.

    Raises
    ------
    SelrosError
        If the array is not 2-D, is empty, or has more than 10^8 pixels.
    """
    if array.ndim != 2:
        raise SelrosError(f"a map must be a 2-D array (rows x columns), got {array.ndim} dimensions")
    height, width = array.shape
    if height == 0 or width == 0:
        raise SelrosError(f"the map is empty ({width}x{height} pixels); it needs at least one pixel")
    if height * width > MAX_PIXELS:
        raise SelrosError(f"the map has {width}x{height} pixels; at most 10000x10000 are supported")


def free_space(occupancy: np.ndarray, resolution: float, min_area_m2: float = 0.1) -> np.ndarray:
    """Free-space mask of a map, without specks smaller than ``min_area_m2``.

    Parameters
    ----------
    occupancy : (H, W) array
        Either a boolean mask (True = free) or integer occupancy cells (``FREE`` = 0,
        ``OCCUPIED`` = 1, ``UNKNOWN`` = 2). Unknown cells are not free. An integer
        array is read as cells, so a 0/1 mask with 1 = free must be passed as bool; a
        float array is refused (a 0.0 / 1.0 mask would be read upside down).
    resolution : float
        Metres per pixel.
    min_area_m2 : float
        4-connected free components smaller than this many m² are dropped.

    Returns
    -------
    (H, W) bool array
        True where a pixel is free and belongs to a large enough free component.

    Raises
    ------
    SelrosError
        If the map is not 2-D, is empty, is larger than 10000 x 10000 pixels, is neither
        bool nor integers of the three cell values, the resolution is not a positive
        number, or no free space is left.
    """
    occupancy = np.asarray(occupancy)
    check_map_shape(occupancy)
    resolution = check_resolution(resolution)
    if occupancy.dtype != bool and not (occupancy.dtype.kind in "iu" and FREE <= occupancy.min()
                                        and occupancy.max() <= UNKNOWN):
        values = np.unique(occupancy)
        shown = ", ".join(str(v) for v in values[:6]) + (", ..." if values.size > 6 else "")
        raise SelrosError(f"the map is a {occupancy.dtype} array holding the values {shown}; give a bool free mask "
                          f"(True = free, e.g. image > 250) or integer occupancy cells {FREE} free, {OCCUPIED} "
                          f"occupied, {UNKNOWN} unknown")
    free = occupancy if occupancy.dtype == bool else occupancy == FREE
    if not free.any():
        raise SelrosError("the map has no free space (every pixel is occupied or unknown); "
                          "a segmenter needs free pixels (FREE cells or True in a free mask)")
    min_px = min_area_m2 / resolution**2
    if min_px > 1:
        window = bounding_slices(free)
        _, pieces, stats, _ = cv2.connectedComponentsWithStats(free[window].astype(np.uint8), connectivity=4)
        keep = stats[:, cv2.CC_STAT_AREA] >= min_px
        keep[0] = False
        free = np.zeros(free.shape, dtype=bool)
        free[window] = keep[pieces]
        if not free.any():
            raise SelrosError(f"the map has no free area of at least {min_area_m2} m² at {resolution} m/px "
                              f"(largest free component: {stats[1:, cv2.CC_STAT_AREA].max() * resolution**2:.3g} m²); "
                              "check the resolution or lower min_free_area_m2")
    else:
        free = free.copy()
    return free


def area_limits_px(min_m2: float, max_m2: float, resolution: float) -> tuple[float, float]:
    """Room-area limits in pixels.

    Parameters
    ----------
    min_m2, max_m2 : float
        Smallest and largest room area in m².
    resolution : float
        Metres per pixel.

    Returns
    -------
    (min_px, max_px) : tuple of float

    Raises
    ------
    SelrosError
        If the limits are not ordered, or the resolution is so coarse that the
        smallest room would be less than one pixel (the limits would be meaningless).
    """
    resolution = check_resolution(resolution)
    if not 0 < min_m2 < max_m2:
        raise SelrosError(f"room-area limits must satisfy 0 < min ({min_m2} m²) < max ({max_m2} m²)")
    min_px, max_px = min_m2 / resolution**2, max_m2 / resolution**2
    if min_px < 1:
        raise SelrosError(f"at {resolution} m/px the smallest room ({min_m2} m²) covers less than one pixel, "
                          f"so the room-area limits are meaningless; use a resolution of at most "
                          f"{math.sqrt(min_m2):.3g} m/px")
    return min_px, max_px


def without_clutter(free: np.ndarray, max_area_px: float, free_standing_area_px: float = 0.0) -> np.ndarray:
    """Free space with every obstacle blob smaller than ``max_area_px`` pixels counted as free.

    Obstacle blobs are the 8-connected components of the non-free pixels (occupied or
    unknown); chairs, table legs, bins and pillars inside a room are small ones, walls
    are connected to the building's outline and are large. Everything beyond the map's
    edge counts as one large obstacle.

    Parameters
    ----------
    free : (H, W) bool array
    max_area_px : float
    free_standing_area_px : float
        Also blobs smaller than this that are compact, at least half the square of
        their longer side (round pillars, plants, solid tables standing free), count as
        free. A wall piece between two doors is as isolated but long and thin.

    Returns
    -------
    (H, W) bool array
    """
    if max(max_area_px, free_standing_area_px) <= 1 or not free.any():
        return free
    # Outside the bounding box of free space everything is one obstacle region; a
    # frame of obstacle pixels around the box stands for it.
    window = bounding_slices(free)
    obstacles = np.pad(~free[window], 1, constant_values=True)
    _, blobs, stats, _ = cv2.connectedComponentsWithStats(obstacles.astype(np.uint8), connectivity=8)
    area = stats[:, cv2.CC_STAT_AREA]
    small = area < max_area_px
    if free_standing_area_px > 0:
        longer = np.maximum(stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]).astype(np.float64)
        small |= (area < free_standing_area_px) & (area >= 0.5 * longer**2)
    small[0] = False
    cleared = free.copy()
    cleared[window] |= small[blobs[1:-1, 1:-1]]
    return cleared


def bounding_slices(mask: np.ndarray, margin: int = 0) -> tuple[slice, slice]:
    """Row and column slices of the bounding box of the True pixels, widened by ``margin``.

    Parameters
    ----------
    mask : (H, W) bool array with at least one True pixel
    margin : int
        Pixels added on every side (clipped to the image).

    Returns
    -------
    (rows, cols) : tuple of slice
    """
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return (slice(max(rows[0] - margin, 0), min(rows[-1] + 1 + margin, mask.shape[0])),
            slice(max(cols[0] - margin, 0), min(cols[-1] + 1 + margin, mask.shape[1])))


def coarse_free(free: np.ndarray, factor: int) -> np.ndarray:
    """Free space at ``factor`` times coarser resolution: a block is free only if all its pixels are.

    Parameters
    ----------
    free : (H, W) bool array
    factor : int >= 1

    Returns
    -------
    (ceil(H / factor), ceil(W / factor)) bool array; partial blocks at the edges are not free.
    """
    if factor == 1:
        return free
    height, width = free.shape
    padded = np.zeros((-(-height // factor) * factor, -(-width // factor) * factor), dtype=bool)
    padded[:height, :width] = free
    return padded.reshape(padded.shape[0] // factor, factor, padded.shape[1] // factor, factor).all(axis=(1, 3))


def fine_labels(coarse: np.ndarray, factor: int, shape: tuple[int, int]) -> np.ndarray:
    """Labels of a :func:`coarse_free` grid spread back onto the pixels of a ``shape`` map."""
    if factor == 1:
        return coarse
    return coarse.repeat(factor, axis=0).repeat(factor, axis=1)[:shape[0], :shape[1]]


def segment_on_grid(free: np.ndarray, factor: int, find_seeds: Callable[[np.ndarray], np.ndarray],
                    seed_space: np.ndarray | None = None) -> np.ndarray:
    """Find seeds on a coarser grid, then grow them over the full-resolution free space.

    The free space is cropped to its bounding box (widened to whole grid cells of the
    image, so the crop gives the same cells as the whole image), reduced by
    :func:`coarse_free`, seeded by ``find_seeds``, spread back by :func:`fine_labels`
    and completed by :func:`complete_segmentation`.

    Parameters
    ----------
    free : (H, W) bool array with at least one True pixel
    factor : int >= 1
        Grid cell size in pixels.
    find_seeds : callable
        Coarse free mask -> seed labels of the same shape (int, 0 = none).
    seed_space : (H, W) bool array, optional
        The space seeds are searched in, if not ``free`` (e.g. :func:`without_clutter`);
        seeds outside ``free`` are dropped.

    Returns
    -------
    (H, W) int32 array, labels 1..N on every free pixel, 0 elsewhere.
    """
    rows, cols = bounding_slices(free)
    window = (slice(rows.start - rows.start % factor, rows.stop), slice(cols.start - cols.start % factor, cols.stop))
    crop = free[window]
    searched = crop if seed_space is None else seed_space[window]
    seeds = fine_labels(find_seeds(coarse_free(searched, factor)), factor, crop.shape)
    labels = np.zeros(free.shape, dtype=np.int32)
    labels[window] = complete_segmentation(seeds, crop)
    return labels


def grid_factor(step_m: float, resolution: float) -> int:
    """Pixels per side of the coarser grid cell of about ``step_m`` that :func:`segment_by_seeds` searches seeds on
    (at least one)."""
    return max(int(round(step_m / resolution)), 1)


def segment_by_seeds(occupancy: np.ndarray, resolution: float, min_free_area_m2: float, min_room_area_m2: float,
                     max_room_area_m2: float, step_m: float, clutter_area_m2: float,
                     find_seeds: Callable[[np.ndarray, float, float], np.ndarray],
                     free_standing_area_m2: float = 0.0) -> np.ndarray:
    """The frame of the segmenters that grow seeds found on a coarser grid (morphological, distance).

    Checks the map and the area limits, falls back to one segment per free component
    when the whole free space is below the minimum room area, and otherwise runs
    :func:`segment_on_grid` with a grid cell of ``step_m`` (at least one pixel), seeds
    searched without clutter blobs under ``clutter_area_m2`` and compact free-standing
    blobs under ``free_standing_area_m2`` (:func:`without_clutter`). ``find_seeds(coarse,
    min_cells, max_cells)`` gets the room-area limits in coarse cells.
    """
    free = free_space(occupancy, resolution, min_free_area_m2)
    min_px, max_px = area_limits_px(min_room_area_m2, max_room_area_m2, resolution)
    if free.sum() < min_px:
        return components(free)
    factor = grid_factor(step_m, resolution)
    return segment_on_grid(free, factor, lambda coarse: find_seeds(coarse, min_px / factor**2, max_px / factor**2),
                           seed_space=without_clutter(free, clutter_area_m2 / resolution**2,
                                                      free_standing_area_m2 / resolution**2))


@dataclass
class ComponentLevel:
    """The components of ``distance > threshold`` inside a window of the map (see :func:`threshold_levels`).

    Label images are not kept (a large map has many levels); :func:`level_labels`
    recomputes them identically.
    """

    threshold: int
    window: tuple[slice, slice]
    area: np.ndarray
    """Pixel count per label (index 0 = background)."""
    parent: np.ndarray
    """Per label, the label of the component containing it at the previous threshold (0 on the first level)."""
    followed: np.ndarray
    """Per label, whether the component is examined at the next threshold."""


def level_labels(distance: np.ndarray, level: ComponentLevel) -> tuple[np.ndarray, np.ndarray]:
    """Labels (inside ``level.window``) and statistics of the components of one level."""
    above = cv2.compare(distance[level.window], float(level.threshold), cv2.CMP_GT)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(above, connectivity=8, ltype=cv2.CV_32S)
    return labels, stats


def threshold_steps(max_distance: float, relative_step: float) -> list[int]:
    """Thresholds 0, 1, 2, ... whose steps grow to ``relative_step`` times the threshold.

    Pixel steps up to ``1 / relative_step`` pixels, then steps of ``relative_step * t``
    (rounded down), so a sweep over a huge open space takes logarithmically many steps.
    """
    thresholds, threshold = [], 0
    while threshold <= max_distance:
        thresholds.append(threshold)
        threshold += max(1, int(threshold * relative_step))
    return thresholds


def threshold_levels(distance: np.ndarray, min_followed_px: float,
                     relative_step: float = 0.1) -> list[ComponentLevel]:
    """The tree of 8-connected components of ``distance > t`` over the thresholds of :func:`threshold_steps`.

    Every level holds the components at one whole-pixel threshold, restricted to the
    bounding box of the components followed from the level before (those of at least
    ``min_followed_px`` pixels); the sweep ends at the first threshold that leaves no
    component to follow. A component's ``parent`` links it to the component that
    contains it one threshold lower.

    Parameters
    ----------
    distance : (H, W) float32 array
        Distance of every pixel to the nearest non-free pixel (0 on non-free pixels).
    min_followed_px : float
        Components of at least this many pixels are examined at the next threshold.
    relative_step : float
        Beyond ``1 / relative_step`` pixels the thresholds grow by this fraction.

    Returns
    -------
    list of ComponentLevel
        The levels, lowest threshold first; the last one may follow nothing.
    """
    levels: list[ComponentLevel] = []
    window = (slice(0, distance.shape[0]), slice(0, distance.shape[1]))
    previous_labels = np.zeros((0, 0), dtype=np.int32)
    for threshold in threshold_steps(float(distance.max()), relative_step):
        level = ComponentLevel(threshold, window, np.zeros(0), np.zeros(0), np.zeros(0))
        labels, stats = level_labels(distance, level)
        top, left = stats[:, cv2.CC_STAT_TOP], stats[:, cv2.CC_STAT_LEFT]
        level.area = stats[:, cv2.CC_STAT_AREA]
        level.parent = np.zeros(level.area.size, dtype=np.int64)
        if levels and level.area.size > 1:
            previous_window = levels[-1].window
            # Every component has a pixel in the top row of its bounding box; the parent
            # is the previous level's label under that pixel.
            first_col = _first_column(labels, top[1:], left[1:], stats[1:, cv2.CC_STAT_WIDTH])
            rows = top[1:] + window[0].start - previous_window[0].start
            cols = first_col + window[1].start - previous_window[1].start
            level.parent[1:] = previous_labels[rows, cols]
        level.followed = level.area >= min_followed_px
        level.followed[0] = False
        levels.append(level)
        if not level.followed.any():
            break
        previous_labels = labels
        kept = stats[level.followed]
        bottom = (kept[:, cv2.CC_STAT_TOP] + kept[:, cv2.CC_STAT_HEIGHT]).max()
        right = (kept[:, cv2.CC_STAT_LEFT] + kept[:, cv2.CC_STAT_WIDTH]).max()
        window = (slice(window[0].start + kept[:, cv2.CC_STAT_TOP].min(), window[0].start + bottom),
                  slice(window[1].start + kept[:, cv2.CC_STAT_LEFT].min(), window[1].start + right))
    return levels


def _first_column(labels: np.ndarray, top: np.ndarray, left: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Column of the leftmost pixel of each component 1..N in the top row of its bounding box.

    Scans the top row of every bounding box once: the work is the sum of the widths,
    which is at most the number of component pixels.
    """
    owner = np.repeat(np.arange(1, top.size + 1), width)
    starts = np.repeat(np.cumsum(width) - width, width)
    cols = np.repeat(left, width) + np.arange(owner.size) - starts
    hits = np.flatnonzero(labels[np.repeat(top, width), cols] == owner)
    _, first = np.unique(owner[hits], return_index=True)
    return cols[hits[first]]


def paint_levels(distance: np.ndarray, levels: list[ComponentLevel], chosen: list[np.ndarray]) -> np.ndarray:
    """Label image of the chosen components of every level, numbered 1..N level by level.

    Parameters
    ----------
    distance : (H, W) array
        The distance map the levels were computed from.
    levels : list of ComponentLevel
    chosen : list of bool arrays
        Per level, which labels to paint; chosen components must not overlap.

    Returns
    -------
    (H, W) int32 array, 0 outside the chosen components.
    """
    painted = np.zeros(distance.shape, dtype=np.int32)
    next_label = 1
    for level, keep in zip(levels, chosen):
        if keep.any():
            labels, _ = level_labels(distance, level)
            new_label = np.zeros(keep.size, dtype=np.int32)
            new_label[keep] = np.arange(next_label, next_label + int(keep.sum()), dtype=np.int32)
            next_label += int(keep.sum())
            pixels = keep[labels]
            painted[level.window][pixels] = new_label[labels[pixels]]
    return painted


def components(mask: np.ndarray) -> np.ndarray:
    """4-connected components of a boolean mask as int32 labels 1..N (0 outside)."""
    _, labels = cv2.connectedComponents(mask.astype(np.uint8), connectivity=4, ltype=cv2.CV_32S)
    return labels


def majority_rooms(labels: np.ndarray, rooms: np.ndarray) -> np.ndarray:
    """The true room each label overlaps most.

    Parameters
    ----------
    labels : (H, W) int array of segment labels (0 = none)
    rooms : (H, W) int array of true rooms (0 = none), the same shape

    Returns
    -------
    (labels.max() + 1,) int64 array: entry ``k`` is the room holding most pixels of label
    ``k`` (ties: the smaller room id), 0 where label ``k`` touches no room and for 0 itself.
    """
    count, ids = int(labels.max(initial=0)) + 1, int(rooms.max(initial=0)) + 1
    overlap = np.bincount((labels.astype(np.int64) * ids + rooms).ravel(), minlength=count * ids).reshape(count, ids)
    overlap[:, 0] = 0
    owner = np.where(overlap.max(axis=1) > 0, overlap.argmax(axis=1), 0)
    owner[0] = 0
    return owner


def relabel_sequential(labels: np.ndarray) -> np.ndarray:
    """Renumber the positive labels of an image as 1..N in increasing order of their old id.

    Parameters
    ----------
    labels : (H, W) non-negative int array

    Returns
    -------
    (H, W) int32 array with the same partition; 0 stays 0.
    """
    labels = np.asarray(labels)
    if labels.size == 0 or labels.max() <= 0:
        return np.zeros(labels.shape, dtype=np.int32)
    present = np.zeros(int(labels.max()) + 1, dtype=bool)
    flat = labels.reshape(-1)
    for start in range(0, flat.size, _CHUNK):  # bounded temporaries on huge maps
        present[np.bincount(flat[start:start + _CHUNK], minlength=present.size) > 0] = True
    present[0] = False
    lookup = np.zeros(present.size, dtype=np.int32)
    lookup[present] = np.arange(1, int(present.sum()) + 1, dtype=np.int32)
    return lookup[labels]


def grow_regions(labels: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Wavefront region growing: give every free pixel the label of its nearest seed.

    Seeds are the positive labels on free pixels. The wavefront advances one pixel
    per step (4-connected) through free space only, so a free pixel takes the label
    of the region that is nearest along a free path. Free pixels that no free path
    connects to a seed keep 0.

    Parameters
    ----------
    labels : (H, W) int array
        Seed regions (> 0); 0 = to be filled. Labels on non-free pixels are ignored.
    free : (H, W) bool array
        Free space.

    Returns
    -------
    (H, W) int32 array
        The grown labels on free pixels, 0 elsewhere.
    """
    free = np.asarray(free, dtype=bool)
    seeds = np.where(free, labels, 0).astype(np.int32, copy=False)
    if seeds.max() <= 0:
        return np.zeros(free.shape, dtype=np.int32)
    seeded = _seeded(free, seeds)
    # OpenCV's watershed floods from the markers in order of the grey step between
    # neighbours, first-in first-out within a step. With free = 0 and the non-free
    # pixels next to free space = 255 it is a breadth-first wavefront through free
    # space that reaches the walls only after all free space it can reach. Non-free
    # pixels away from free space are one more marker (grey 0), so the flood does not
    # wander through solid walls. The watershed draws -1 around the image (kept in a
    # one-pixel pad) and where two fronts meet (given a neighbour's label below).
    wall = int(seeds.max()) + 1
    padded_free = np.pad(free, 1)
    near_free = cv2.dilate(padded_free.astype(np.uint8), _CROSS).astype(bool)
    markers = np.pad(seeds, 1)
    del seeds
    markers[~near_free] = wall
    grey = np.where(padded_free | ~near_free, 0, 255).astype(np.uint8)
    cv2.watershed(cv2.merge([grey, grey, grey]), markers)
    grown = markers[1:-1, 1:-1]
    grown[~free] = 0
    grown[free & ~seeded] = 0
    rows, cols = np.nonzero(grown < 0)
    while rows.size:
        neighbour = np.zeros(rows.size, dtype=np.int32)
        for d_row, d_col in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            r, c = np.clip(rows + d_row, 0, free.shape[0] - 1), np.clip(cols + d_col, 0, free.shape[1] - 1)
            neighbour = np.maximum(neighbour, grown[r, c])
        filled = neighbour > 0
        if not filled.any():
            grown[rows, cols] = 0
            break
        grown[rows[filled], cols[filled]] = neighbour[filled]
        rows, cols = rows[~filled], cols[~filled]
    return grown


def _seeded(free: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """Mask of the free pixels whose 4-connected free component holds a seed."""
    free_components = components(free)
    has_seed = np.zeros(int(free_components.max()) + 1, dtype=bool)
    has_seed[free_components[seeds > 0]] = True
    has_seed[0] = False
    return has_seed[free_components]


def complete_segmentation(seeds: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Grow seed regions over free space and make every unreached free component a segment.

    Every free pixel ends in exactly one segment: pixels reachable from a seed take
    the nearest seed's label (:func:`grow_regions`); each 4-connected free component
    without a seed becomes one more segment.

    Parameters
    ----------
    seeds : (H, W) int array
        Seed regions (> 0).
    free : (H, W) bool array
        Free space.

    Returns
    -------
    (H, W) int32 array, labels 1..N on free pixels, 0 elsewhere.
    """
    grown = grow_regions(seeds, free)
    unreached = free & (grown == 0)
    if unreached.any():
        grown[unreached] = components(unreached)[unreached] + grown.max()
    return relabel_sequential(grown)
