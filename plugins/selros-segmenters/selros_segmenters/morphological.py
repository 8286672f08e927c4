"""Morphological room segmentation (Bormann et al., ICRA 2016, section III-A).

Free space is eroded step by step. After every step the connected components of
the eroded free space are examined: a component whose area lies within the
room-area limits has separated from the rest as a room core and is kept as a
seed (and removed from further erosion); a component smaller than the lower
limit can never become a room and is dropped; larger components are eroded
further. A corridor of even width erodes away along its whole length in one step
while the rooms beside it still stand; the line it leaves last (a ridge of the
distance map outside every room core) is kept as its core when it is long for its
width, one core for all the ridges of a corridor network. Finally every free pixel is given the label of the nearest seed by a
wavefront through free space.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from pydantic import Field
from selros_core.interfaces import Segmenter
from selros_core.types import OccupancyMap

from .common import (
    CLUTTER_AREA_M2,
    FREE_STANDING_AREA_M2,
    RoomAreaParams,
    grid_factor,
    paint_levels,
    segment_by_seeds,
    threshold_levels,
)
from .voronoi import CELL_OPENING_DESCRIPTION, CELL_TIP_RADIUS_M, JAMB_TIP_DESCRIPTION, split_open_cells

_SQUARE = np.ones((3, 3), dtype=np.uint8)


def segment_morphological(occupancy: np.ndarray, resolution: float, *, min_room_area_m2: float = 0.4,
                          max_room_area_m2: float = 6.0, min_free_area_m2: float = 0.1,
                          erosion_step_m: float = 0.1, clutter_area_m2: float = CLUTTER_AREA_M2,
                          keep_large_cores: bool = True, free_standing_area_m2: float = FREE_STANDING_AREA_M2,
                          max_cell_opening_m: float = 2.6, jamb_tip_radius_m: float = 0.35,
                          corridor_elongation: float = 3.0, corridor_min_width_m: float = 0.8) -> np.ndarray:
    """Segment a map into rooms by repeated erosion of its free space.

    Parameters
    ----------
    occupancy : (H, W) array
        Boolean free mask (True = free) or occupancy cells (``FREE`` = 0,
        ``OCCUPIED`` = 1, ``UNKNOWN`` = 2); unknown cells are not free.
    resolution : float
        Metres per pixel.
    min_room_area_m2, max_room_area_m2 : float
        Area limits, in m², of an eroded component that is taken as a room core.
        The area is measured after erosion, so it is smaller than the room.
    min_free_area_m2 : float
        Free-space specks smaller than this (m²) are dropped first.
    erosion_step_m : float
        Depth, in metres, eroded between two examinations of the components (at
        least one pixel; after 20 steps the steps grow to a tenth of the depth
        reached, so huge open spaces take few steps). The erosion runs on a grid of
        this cell size (a cell is free if all its pixels are); the seeds it finds
        are grown back over the full-resolution map.
    clutter_area_m2 : float
        Obstacle blobs (occupied or unknown) smaller than this, in m², are ignored
        while room cores are searched (chairs, bins, pillars); segments still cover
        only free pixels. 0 keeps every obstacle.
    free_standing_area_m2 : float
        Compact obstacle blobs touching nothing (at least half the square of their longer
        side: round pillars, plants, solid tables) smaller than this, in m², are ignored
        too; a wall piece between two doors is long and thin and stays.
    keep_large_cores : bool
        A component larger than ``max_room_area_m2`` that erodes away without
        splitting into parts of at least ``min_room_area_m2`` (a corridor network of
        even width) is taken as a room core as it was before the last step; without
        this its space goes to the rooms around it.
    corridor_elongation : float
        A ridge of the eroded free space (the line a stretch of even width leaves when
        it erodes away) that lies outside every room core, covers at least
        ``min_room_area_m2`` and whose bounding box is at least this many times as long
        as the stretch is wide becomes one more core: a corridor that vanishes while
        the rooms beside it survive the erosion. Ridges joined by free space at least as
        far from the walls as the shallower of them, outside the room cores, are one
        corridor network and one core. 0 turns this off.
    corridor_min_width_m : float
        Only stretches at least this wide, in metres, get such a core (not the gap
        between a long table and a wall).
    max_cell_opening_m : float
        Rooms of 1.5-12 m² whose opening runs between two wall tips at most this far apart
        are split off afterwards (cells open to an aisle across most of their width; see
        :func:`selros_segmenters.voronoi.split_open_cells`); 0 turns this off.
    jamb_tip_radius_m : float
        Wall ends are also looked for in discs of this radius, where a cabinet or pillar against
        the end fills the larger disc (:func:`selros_segmenters.voronoi.cell_wall_tips`); 0 turns this off.

    Returns
    -------
    (H, W) int32 array
        Segment labels 1..N on every free pixel, 0 elsewhere. A map whose whole
        free space is smaller than ``min_room_area_m2`` gets one segment per
        connected free component.

    Raises
    ------
    SelrosError
        For an empty, all-occupied or over-large map, a non-positive resolution,
        or area limits that are unordered or smaller than one pixel.
    """
    def find_seeds(free: np.ndarray, min_cells: float, max_cells: float) -> np.ndarray:
        cell_m = resolution * grid_factor(erosion_step_m, resolution)
        return erosion_seeds(free, min_cells, max_cells, keep_large_cores, corridor_elongation,
                             corridor_min_width_m / cell_m)

    labels = segment_by_seeds(occupancy, resolution, min_free_area_m2, min_room_area_m2, max_room_area_m2,
                              erosion_step_m, clutter_area_m2, find_seeds, free_standing_area_m2)
    return split_open_cells(labels, resolution, max_cell_opening_m, clutter_area_m2, free_standing_area_m2,
                            jamb_tip_radius_m)


def erosion_seeds(free: np.ndarray, min_px: float, max_px: float, keep_large_cores: bool = True,
                  corridor_elongation: float = 0.0, corridor_min_width: float = 0.0) -> np.ndarray:
    """Room cores: components that fall within the area limits while free space is eroded pixel by pixel,
    and optionally the ridges that corridors leave outside them (:func:`corridor_ridges`).

    Parameters
    ----------
    free : (H, W) bool array
    min_px, max_px : float
        Area limits of a room core, in pixels.
    keep_large_cores : bool
        Also keep a component above ``max_px`` whose next erosion leaves no part of
        at least ``min_px``.
    corridor_elongation : float
        Also keep the ridges outside those cores of at least ``min_px`` pixels whose
        bounding box is at least this many times as long as twice their depth
        (:func:`corridor_ridges`); 0 keeps none.
    corridor_min_width : float
        Only ridges of stretches at least this wide (twice their depth), in pixels.

    Returns
    -------
    (H, W) int32 array
        Room cores labelled 1..N (each the component as it was when it first fell
        within the limits; then one label per corridor network), 0 elsewhere.
    """
    # Eroding k times with a 3x3 square keeps exactly the pixels whose chessboard
    # distance to the nearest non-free pixel (outside the map counts as such) exceeds k.
    distance = cv2.distanceTransform(np.pad(free, 1).astype(np.uint8), cv2.DIST_C, 3)[1:-1, 1:-1]
    levels = threshold_levels(distance, math.floor(max_px) + 1)
    chosen = []
    still_eroded = np.ones(levels[0].area.size, dtype=bool)
    for index, level in enumerate(levels):
        if index:
            still_eroded = (still_eroded & levels[index - 1].followed)[level.parent]
        chosen.append(still_eroded & (level.area >= min_px) & (level.area <= max_px))
        if keep_large_cores and index + 1 < len(levels):
            following = levels[index + 1]
            splits = np.zeros(level.area.size, dtype=bool)
            splits[following.parent[1:][following.area[1:] >= min_px]] = True
            chosen[-1] |= still_eroded & (level.area > max_px) & ~splits
        chosen[-1][0] = False
    seeds = paint_levels(distance, levels, chosen)
    if corridor_elongation > 0:
        ridges = corridor_ridges(distance, seeds == 0, min_px, corridor_elongation, corridor_min_width)
        seeds[ridges > 0] = ridges[ridges > 0] + seeds.max()
    return seeds


def corridor_ridges(distance: np.ndarray, outside: np.ndarray, min_px: float, elongation: float,
                    min_width: float = 0.0) -> np.ndarray:
    """Long plateaus of local maxima of a distance map: the lines corridors of even width leave last under erosion.

    Parameters
    ----------
    distance : (H, W) float32 array
        Chessboard distance of every pixel to the nearest non-free pixel.
    outside : (H, W) bool array
        Where ridges may lie (outside the room cores).
    min_px : float
        Smallest ridge, in pixels.
    elongation : float
        Smallest ratio of the longer side of a ridge's bounding box to the width of its
        stretch (twice its distance value).
    min_width : float
        Smallest width of the stretch (twice the ridge's distance value), in pixels.

    Returns
    -------
    (H, W) int32 array
        The kept ridges (8-connected pixels of one distance value, none of whose
        neighbours is farther from the walls) labelled 1..N, 0 elsewhere. Ridges that a
        path inside ``outside`` joins without coming nearer to the walls than the
        shallower of them are one corridor network and share a label.
    """
    ridge = (distance >= cv2.dilate(distance, _SQUARE)) & (distance > 0) & outside
    count, pieces, stats, _ = cv2.connectedComponentsWithStats(ridge.astype(np.uint8), connectivity=8,
                                                                ltype=cv2.CV_32S)
    depth = np.zeros(count, dtype=np.float32)
    depth[pieces[ridge]] = distance[ridge]
    length = np.maximum(stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT])
    keep = (stats[:, cv2.CC_STAT_AREA] >= min_px) & (length >= elongation * 2 * depth) & (2 * depth >= min_width)
    keep[0] = False
    network = np.zeros(count, dtype=np.int32)
    network[keep] = corridor_networks(pieces, distance, outside, np.flatnonzero(keep))
    return network[pieces]


def corridor_networks(pieces: np.ndarray, distance: np.ndarray, outside: np.ndarray,
                      kept: np.ndarray) -> np.ndarray:
    """Network number 1..M of each kept ridge: ridges joined through ``outside`` at their own depth or deeper.

    Parameters
    ----------
    pieces : (H, W) int array
        Ridge labels 0..N (0 = no ridge), as :func:`corridor_ridges` finds them.
    distance : (H, W) float32 array
        The distance map the ridges come from.
    outside : (H, W) bool array
        Where the paths joining two ridges may run (outside the room cores).
    kept : (K,) int array
        The ridge labels to group.

    Returns
    -------
    (K,) int32 array
        The network of each kept ridge, 1..M: two ridges share one when a path inside
        ``outside`` joins them without coming nearer to the walls than the shallower of them.
    """
    where = np.zeros(int(pieces.max()) + 1, dtype=np.int64)
    where[pieces.ravel()] = np.arange(pieces.size)  # one pixel of every ridge
    first = where[kept]
    depth = distance.ravel()[first]
    parent = np.arange(kept.size)

    def root(index: int) -> int:
        while parent[index] != index:
            index = parent[index]
        return index

    for value in np.unique(depth):
        _, paths = cv2.connectedComponents(((distance >= value) & outside).astype(np.uint8), connectivity=8,
                                           ltype=cv2.CV_32S)
        leader: dict[int, int] = {}
        for index in np.flatnonzero(depth >= value):
            path = int(paths.ravel()[first[index]])
            if path in leader:
                parent[root(index)] = root(leader[path])
            else:
                leader[path] = index
    roots = np.array([root(index) for index in range(kept.size)])
    return (np.unique(roots, return_inverse=True)[1] + 1).astype(np.int32)


class MorphologicalSegmenter(Segmenter):
    """Rooms as the components that separate under repeated erosion of free space."""

    class Params(RoomAreaParams):
        min_room_area_m2: float = Field(0.4, gt=0, description="smallest area of an eroded room core, m²")
        max_room_area_m2: float = Field(6.0, gt=0, description="largest area of an eroded room core, m²")
        erosion_step_m: float = Field(0.1, gt=0, description="depth eroded between two examinations "
                                      "(cell size of the erosion grid), m")
        clutter_area_m2: float = Field(CLUTTER_AREA_M2, ge=0, description="obstacle blobs smaller than this are ignored "
                                       "while room cores are searched, m²")
        keep_large_cores: bool = Field(True, description="a component above max_room_area_m2 that erodes "
                                       "away without splitting into room-sized parts (a corridor network) is a "
                                       "room core")
        free_standing_area_m2: float = Field(FREE_STANDING_AREA_M2, ge=0, description="compact obstacle blobs touching nothing "
                                             "(pillars, plants, solid tables) smaller than this are ignored too, m²")
        max_cell_opening_m: float = Field(2.6, ge=0, description=CELL_OPENING_DESCRIPTION)
        jamb_tip_radius_m: float = Field(0.35, ge=0, le=CELL_TIP_RADIUS_M, description=JAMB_TIP_DESCRIPTION)
        corridor_elongation: float = Field(3.0, ge=0, description="a ridge left by a stretch of even width "
                                           "that erodes away outside every room core (a corridor) is a room core "
                                           "when its length is at least this many times its width; 0 turns this off")
        corridor_min_width_m: float = Field(0.8, ge=0, description="only stretches at least this wide get such a "
                                            "core (not the gap between a long table and a wall), m")

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        return segment_morphological(occupancy.cells, occupancy.resolution, **self.params.model_dump())
