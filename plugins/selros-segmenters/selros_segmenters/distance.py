"""Distance-transform room segmentation (Bormann et al., ICRA 2016, section III-B).

The distance of every free pixel to the nearest obstacle is thresholded at
increasing values. Doorways and narrow passages disappear at low thresholds and
rooms break apart; at high thresholds small rooms vanish. The published method
keeps the one threshold that leaves the most components within the room-area
limits (``threshold_choice="global"``). By default the choice is made per region
instead (``"per-region"``): the components at all thresholds form a tree (each
component splits into the components inside it at the next threshold), and every
branch keeps the threshold that yields the most room-sized components inside it,
so rooms behind wide and narrow doors separate in the same map. The chosen
components are the room centres; every free pixel is given the label of the
nearest centre by a wavefront through free space.
"""

from __future__ import annotations

from typing import Literal

import cv2
import numpy as np
from pydantic import Field
from selros_core.errors import SelrosError
from selros_core.interfaces import Segmenter
from selros_core.types import OccupancyMap

from .common import (
    CLUTTER_AREA_M2,
    FREE_STANDING_AREA_M2,
    ComponentLevel,
    RoomAreaParams,
    paint_levels,
    segment_by_seeds,
    threshold_levels,
)
from .voronoi import CELL_OPENING_DESCRIPTION, CELL_TIP_RADIUS_M, JAMB_TIP_DESCRIPTION, split_open_cells

THRESHOLD_CHOICES = ("per-region", "global")


def segment_distance(occupancy: np.ndarray, resolution: float, *, min_room_area_m2: float = 1.0,
                     max_room_area_m2: float = 163.0, min_free_area_m2: float = 0.1,
                     threshold_step_m: float = 0.1, threshold_choice: str = "per-region",
                     clutter_area_m2: float = CLUTTER_AREA_M2, free_standing_area_m2: float = FREE_STANDING_AREA_M2,
                     max_cell_opening_m: float = 2.6, jamb_tip_radius_m: float = 0.35) -> np.ndarray:
    """Segment a map into rooms at the distance thresholds that yield the most rooms.

    Parameters
    ----------
    occupancy : (H, W) array
        Boolean free mask (True = free) or occupancy cells (``FREE`` = 0,
        ``OCCUPIED`` = 1, ``UNKNOWN`` = 2); unknown cells are not free.
    resolution : float
        Metres per pixel.
    min_room_area_m2, max_room_area_m2 : float
        Area limits, in m², of a thresholded component that counts as a room
        centre. The area is measured after thresholding, so it is smaller than the room.
    min_free_area_m2 : float
        Free-space specks smaller than this (m²) are dropped first.
    threshold_step_m : float
        Step, in metres, between two distance thresholds (at least one pixel;
        after 20 steps the steps grow to a tenth of the threshold reached, so huge
        open spaces take few steps). The sweep runs on a grid of this cell size (a
        cell is free if all its pixels are); the centres it finds are grown back
        over the full-resolution map.
    threshold_choice : {"per-region", "global"}
        Choose the threshold per branch of the component tree, or one threshold
        for the whole map as published.
    clutter_area_m2 : float
        Obstacle blobs (occupied or unknown) smaller than this, in m², are ignored
        while room centres are searched (chairs, bins, pillars); segments still
        cover only free pixels. 0 keeps every obstacle.
    free_standing_area_m2 : float
        Compact obstacle blobs touching nothing (at least half the square of their longer
        side: round pillars, plants, solid tables) smaller than this, in m², are ignored
        too; a wall piece between two doors is long and thin and stays.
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
        area limits that are unordered or smaller than one pixel, or an unknown
        ``threshold_choice``.
    """
    if threshold_choice not in THRESHOLD_CHOICES:
        raise SelrosError(f"threshold_choice must be one of {', '.join(THRESHOLD_CHOICES)}, got {threshold_choice!r}")
    labels = segment_by_seeds(occupancy, resolution, min_free_area_m2, min_room_area_m2, max_room_area_m2,
                              threshold_step_m, clutter_area_m2,
                              lambda coarse, min_cells, max_cells: distance_centres(
                                  coarse, min_cells, max_cells, per_region=threshold_choice == "per-region"),
                              free_standing_area_m2)
    return split_open_cells(labels, resolution, max_cell_opening_m, clutter_area_m2, free_standing_area_m2,
                            jamb_tip_radius_m)


def distance_centres(free: np.ndarray, min_px: float, max_px: float, per_region: bool = True) -> np.ndarray:
    """Room centres: components of ``distance > t`` at the thresholds ``t`` with the most room-sized components.

    Parameters
    ----------
    free : (H, W) bool array
    min_px, max_px : float
        Area limits of a room centre, in pixels.
    per_region : bool
        If true, every branch of the component tree keeps the threshold that gives
        it the most room-sized components (a component is kept whole when that is at
        least as many as its descendants give); if false, one threshold for the whole
        map, whose components of at least ``min_px`` are all kept.

    Returns
    -------
    (H, W) int32 array
        The chosen components labelled 1..N, 0 elsewhere. Thresholds are the whole
        pixel distances of :func:`~selros_segmenters.common.threshold_steps`.
    """
    distance = cv2.distanceTransform(np.pad(free, 1).astype(np.uint8), cv2.DIST_L2,
                                     cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]
    levels = threshold_levels(distance, min_px)
    if per_region:
        chosen = _choose_per_region(levels, max_px)
    else:
        counts = [int((level.followed & (level.area <= max_px)).sum()) for level in levels]
        best = int(np.argmax(counts))
        chosen = [level.followed & (index == best) for index, level in enumerate(levels)]
    return paint_levels(distance, levels, chosen)


def _choose_per_region(levels: list[ComponentLevel], max_px: float) -> list[np.ndarray]:
    """Per level, the components kept as centres so that every branch has the most room-sized ones.

    A component of at least the minimum area (``followed``) and at most ``max_px``
    counts as one room; a component is kept whole when that is at least as many as
    the best choice among the components inside it gives.
    """
    keep_whole = [np.zeros(0, dtype=bool)] * len(levels)
    best_inside = np.zeros(0)
    for index in range(len(levels) - 1, -1, -1):
        level = levels[index]
        is_room = level.followed & (level.area <= max_px)
        below = np.zeros(level.area.size)
        if index + 1 < len(levels):
            child = levels[index + 1]
            below = np.bincount(child.parent[1:], weights=best_inside[1:], minlength=level.area.size)
        keep_whole[index] = is_room & (below <= 1)
        best_inside = np.where(keep_whole[index], 1.0, below)
    chosen = []
    undecided = levels[0].followed.copy()
    for index, level in enumerate(levels):
        if index:
            undecided = undecided[level.parent] & level.followed
        chosen.append(undecided & keep_whole[index])
        undecided &= ~keep_whole[index]
    return chosen


class DistanceSegmenter(Segmenter):
    """Rooms from the distance-transform threshold with the most room-sized components."""

    class Params(RoomAreaParams):
        min_room_area_m2: float = Field(1.0, gt=0, description="smallest area of a thresholded room centre, m²")
        max_room_area_m2: float = Field(163.0, gt=0, description="largest area of a thresholded room centre, m²")
        threshold_step_m: float = Field(0.1, gt=0, description="step between two distance thresholds "
                                        "(cell size of the threshold grid), m")
        threshold_choice: Literal["per-region", "global"] = Field(
            "per-region", description="choose the threshold per branch of the component tree, or one for the map")
        clutter_area_m2: float = Field(CLUTTER_AREA_M2, ge=0, description="obstacle blobs smaller than this are ignored "
                                       "while room centres are searched, m²")
        free_standing_area_m2: float = Field(FREE_STANDING_AREA_M2, ge=0, description="compact obstacle blobs touching nothing "
                                             "(pillars, plants, solid tables) smaller than this are ignored too, m²")
        max_cell_opening_m: float = Field(2.6, ge=0, description=CELL_OPENING_DESCRIPTION)
        jamb_tip_radius_m: float = Field(0.35, ge=0, le=CELL_TIP_RADIUS_M, description=JAMB_TIP_DESCRIPTION)

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        return segment_distance(occupancy.cells, occupancy.resolution, **self.params.model_dump())
