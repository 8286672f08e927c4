"""The distance-transform segmenter: threshold choice per region or for the whole map."""

import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.registry import default_registry
from selros_core.types import FREE, OCCUPIED, OccupancyMap

from selros_segmenters.distance import distance_centres, segment_distance

RESOLUTION = 0.05


def px(metres: float) -> int:
    return int(round(metres / RESOLUTION))


def three_rooms() -> np.ndarray:
    """A 2.4 m room A behind a 0.8 m door of a 6 m room B, which opens 3 m wide onto a 6 m room C.

    Separating B from C needs a threshold above 1.5 m, where A has vanished; one
    threshold for the whole map therefore finds A + (B and C) or (B, C) but never all three.
    """
    cells = np.full((px(6.4), px(15.0)), OCCUPIED, dtype=np.uint8)
    cells[px(0.2):px(2.6), px(0.2):px(2.6)] = FREE
    cells[px(0.2):px(6.2), px(2.7):px(8.7)] = FREE
    cells[px(0.2):px(6.2), px(8.8):px(14.8)] = FREE
    cells[px(1.0):px(1.8), px(2.6):px(2.7)] = FREE
    cells[px(1.7):px(4.7), px(8.7):px(8.8)] = FREE
    return cells


def owner_of(labels: np.ndarray, row_m: float, col_m: float) -> int:
    return int(labels[px(row_m), px(col_m)])


def test_per_region_threshold_separates_rooms_behind_wide_and_narrow_openings():
    cells = three_rooms()
    labels = segment_distance(cells, RESOLUTION)
    assert labels.max() == 3
    a, b, c = owner_of(labels, 1.4, 1.4), owner_of(labels, 3.2, 5.7), owner_of(labels, 3.2, 11.8)
    assert len({a, b, c}) == 3
    assert (labels[cells == FREE] > 0).all()


def test_global_threshold_reproduces_the_published_single_threshold():
    labels = segment_distance(three_rooms(), RESOLUTION, threshold_choice="global")
    assert labels.max() == 2
    assert owner_of(labels, 3.2, 5.7) == owner_of(labels, 3.2, 11.8)
    assert owner_of(labels, 1.4, 1.4) != owner_of(labels, 3.2, 5.7)


def test_distance_centres_are_the_cores_at_least_the_minimum_area():
    free = three_rooms() == FREE
    centres = distance_centres(free, min_px=px(1.0) ** 2, max_px=px(100.0) ** 2)
    assert centres.max() == 3
    areas = np.bincount(centres.ravel())[1:]
    assert (areas >= px(1.0) ** 2).all()
    assert not centres[~free].any()


def test_threshold_choice_is_validated():
    with pytest.raises(SelrosError, match="threshold_choice must be one of"):
        segment_distance(three_rooms(), RESOLUTION, threshold_choice="best")
    with pytest.raises(SelrosError, match="threshold_choice"):
        default_registry().create("segmenter", "distance", {"threshold_choice": "best"})


def test_plugin_passes_its_params():
    occupancy = OccupancyMap(cells=three_rooms(), resolution=RESOLUTION)
    per_region = default_registry().create("segmenter", "distance").segment(occupancy)
    single = default_registry().create("segmenter", "distance", {"threshold_choice": "global"}).segment(occupancy)
    assert per_region.max() == 3 and single.max() == 2
