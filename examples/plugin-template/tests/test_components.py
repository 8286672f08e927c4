"""The template's segmenter on a map drawn here, through an isolated registry."""

import numpy as np
import pytest

from selros_core import OccupancyMap, SelrosError
from selros_core.registry import Registry
from selros_plugin_template.components import DoorwayComponents


def two_rooms(door_m: float, resolution: float = 0.05) -> OccupancyMap:
    """Two 4 m x 3 m rooms side by side, joined by a doorway ``door_m`` wide."""
    free = np.zeros((80, 180), bool)
    free[10:70, 10:90] = True
    free[10:70, 92:172] = True
    door = round(door_m / resolution)
    free[40 - door // 2:40 - door // 2 + door, 90:92] = True
    return OccupancyMap.from_free(free, resolution)


@pytest.fixture
def registry() -> Registry:
    """Only this plugin, whatever else is installed."""
    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "doorway-components", DoorwayComponents)
    return registry


def test_a_doorway_separates_two_rooms(registry):
    occupancy = two_rooms(door_m=0.8)
    labels = registry.create("segmenter", "doorway-components").segment(occupancy)
    assert labels.shape == occupancy.shape and labels.dtype == np.int32
    assert set(np.unique(labels)) == {0, 1, 2}
    assert labels[40, 50] != labels[40, 130]  # one room each side of the wall
    assert (labels[occupancy.free] > 0).all() and (labels[~occupancy.free] == 0).all()


def test_an_opening_wider_than_the_doorway_width_joins_the_rooms(registry):
    segmenter = registry.create("segmenter", "doorway-components", {"door_width_m": 0.5})
    assert set(np.unique(segmenter.segment(two_rooms(door_m=1.5)))) == {0, 1}


def test_bad_parameters_are_one_clear_error(registry):
    with pytest.raises(SelrosError, match="door_width_m: Input should be greater than 0"):
        registry.create("segmenter", "doorway-components", {"door_width_m": -1})
