"""Issue 12: a gap between a cabinet and an office's far wall must not hide the office's door from voronoi."""

import numpy as np
import pytest
from selros_core.metrics import segmentation_metrics

from selros_segmenters.furniture import furniture_statistics
from selros_segmenters.voronoi import segment_voronoi
from selros_segmenters.vrf_train import generate_office

RESOLUTION = 0.05


def offices_with_cabinets(gap_m: float = 0.4, offices: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Narrow offices (1.6 m x 2.4 m, 1.0 m doors) above a 1.4 m corridor, 0.2 m walls; furnished, a 0.4 m deep
    cabinet along each office's far wall leaves a gap of ``gap_m`` at one end (as in the Bormann map lab_b_scan).

    Returns the plain and furnished free space and the ground-truth rooms (1 = corridor).
    """
    def px(metres: float) -> int:
        return int(round(metres / RESOLUTION))

    width, depth, door, corridor = 1.6, 2.4, 1.0, 1.4
    rooms = np.zeros((px(0.6 + depth + corridor), px(0.2 + offices * (width + 0.2))), dtype=np.int32)
    rooms[px(0.4 + depth):px(0.4 + depth + corridor), px(0.2):px(offices * (width + 0.2))] = 1
    for index in range(offices):
        x0 = 0.2 + index * (width + 0.2)
        rooms[px(0.2):px(0.2 + depth), px(x0):px(x0 + width)] = 2 + index
        door_x = x0 + (width - door) / 2
        rooms[px(0.2 + depth):px(0.4 + depth), px(door_x):px(door_x + door)] = 2 + index
    free = rooms > 0
    furnished = free.copy()
    for index in range(offices):
        x0 = 0.2 + index * (width + 0.2)
        furnished[px(0.2):px(0.6), px(x0):px(x0 + width - gap_m)] = False
    return free, furnished, rooms


def segments_and_iou(free: np.ndarray, rooms: np.ndarray, **params) -> tuple[int, float]:
    scores = segmentation_metrics(rooms, segment_voronoi(free, RESOLUTION, **params), mask=free)
    return scores["segments"], scores["iou"]


def test_a_gap_behind_a_cabinet_does_not_hide_the_door_of_an_office_that_widens_past_the_stop_ratio():
    # These offices widen to about 1.6 times their door's clearance before the gap: a stop ratio of 1.5 is
    # reached there, the default 2.0 is not (the other test covers the default on a generated office).
    free, furnished, rooms = offices_with_cabinets()
    for ratio in (0.0, 1.5):
        segments, iou = segments_and_iou(free, rooms, minimum_stop_ratio=ratio)
        assert segments == 4 and iou > 0.9  # the plain plan: every door cut either way
    # Checking the whole rise window, the 0.2 m clearance in the gap is narrower than the door within it:
    # no door is cut and the offices join the corridor.
    segments, iou = segments_and_iou(furnished, rooms, minimum_stop_ratio=0.0)
    assert segments < 4 and iou < 0.8
    # Up to where the office has widened to 1.5 times the door's clearance, the door is the narrowest.
    segments, iou = segments_and_iou(furnished, rooms, minimum_stop_ratio=1.5)
    assert segments == 4 and iou > 0.9
    # A ratio up to 1 stops nowhere: the whole window is searched, as with 0.
    assert segments_and_iou(furnished, rooms, minimum_stop_ratio=1.0) == segments_and_iou(furnished, rooms,
                                                                                       minimum_stop_ratio=0.0)


def test_furniture_in_a_generated_office_no_longer_hides_a_door():
    # Office 1001 of the benchmark's vrf_train part: checking the whole rise window, furniture beyond a door
    # hides it (IoU 0.90); up to where the clearance has doubled (the default) the door is cut, as without furniture.
    plain, furnished = generate_office(1001, furnished=False), generate_office(1001)

    def iou(office, **params) -> float:
        labels = segment_voronoi(office.free, office.resolution, **params)
        return segmentation_metrics(office.rooms, labels, mask=office.free)["iou"]

    assert iou(plain) > 0.97 and iou(plain, minimum_stop_ratio=0.0) > 0.97
    assert iou(furnished, minimum_stop_ratio=0.0) < 0.93
    assert iou(furnished) > 0.97


def test_slit_statistic_counts_the_gaps_behind_cabinets():
    free, furnished, rooms = offices_with_cabinets()
    stats = furniture_statistics(free, furnished, rooms, RESOLUTION)
    assert stats["slit_ends_per_100m2"] == pytest.approx(100 * 3 / (free.sum() * RESOLUTION**2))
    wide_gaps = offices_with_cabinets(gap_m=0.7)[1]
    assert furniture_statistics(free, wide_gaps, rooms, RESOLUTION)["slit_ends_per_100m2"] == 0
    assert furniture_statistics(free, free, rooms, RESOLUTION)["slit_ends_per_100m2"] == 0
