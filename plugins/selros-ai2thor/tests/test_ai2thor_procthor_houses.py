"""Real ProcTHOR houses (shared data, skipped when absent): reachable-position maps carry the reader's rooms.

The reachable positions are what AI2-THOR would report for the house: the 0.25 m
grid points of its free floor with 0.2 m clearance (the agent's radius), taken from
the ProcTHOR reader's map. The environment then builds its map from them and
resamples the reader's ground truth onto it.
"""

from pathlib import Path

import cv2
import numpy as np
import pytest
from selros_core import FREE
from selros_environments.procthor import house_to_scene
from selros_ai2thor.environment import AI2ThorEnvironment, read_house, scene_from_controller

HOUSES = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "procthor" / "tiny-val.jsonl.gz"
GRID, AGENT_RADIUS = 0.25, 0.2


class ReachableOnlyController:
    """Test double of ai2thor's Controller answering GetReachablePositions for a house (no rendering)."""

    def __init__(self, positions):
        self.positions = positions
        self.last_event = None

    def step(self, action, **arguments):
        assert action == "GetReachablePositions"
        self.last_event = type("Event", (), {"metadata": {"lastActionSuccess": True, "actionReturn": self.positions,
                                                          "objects": []}})()
        return self.last_event


def reachable_positions(reader_scene):
    occupancy = reader_scene.map
    clearance = cv2.distanceTransform((occupancy.cells == FREE).astype(np.uint8), cv2.DIST_L2, 5) * occupancy.resolution
    height, width = occupancy.shape
    x0, y0 = occupancy.origin[0], occupancy.origin[1]
    positions = []
    for x in np.arange(np.ceil(x0 / GRID) * GRID, x0 + width * occupancy.resolution, GRID):
        for z in np.arange(np.ceil(y0 / GRID) * GRID, y0 + height * occupancy.resolution, GRID):
            row, col = occupancy.world_to_pixel(x, z)
            if 0 <= row < height and 0 <= col < width and clearance[row, col] >= AGENT_RADIUS:
                positions.append({"x": float(x), "y": 0.9, "z": float(z)})
    return positions


@pytest.mark.skipif(not HOUSES.is_file(), reason="shared ProcTHOR data not present")
@pytest.mark.parametrize("index", [0, 1, 2])
def test_reachable_map_of_a_real_house_lies_in_its_rooms(index):
    house_id, house = read_house(HOUSES, index)
    reader = house_to_scene(house, resolution=0.05, house_id=house_id)
    controller = ReachableOnlyController(reachable_positions(reader))
    params = AI2ThorEnvironment.Params(house=str(HOUSES), house_index=index, top_view=False)
    scene = scene_from_controller(controller, params, house, house_id)
    truth = scene.ground_truth
    assert truth is not None and truth.labels.shape == scene.map.shape
    free = scene.map.free
    # almost every free pixel of the reachable map is in a ground-truth room (cells reach 0.125 m from the
    # positions, which keep 0.2 m from walls), and every room of the reader with reachable floor is kept
    assert (truth.labels[free] > 0).mean() > 0.98
    assert set(truth.types.values()) <= {"Kitchen", "LivingRoom", "Bedroom", "Bathroom"}
    assert 0 < len(truth.types) <= len(reader.ground_truth.types)
    for position in controller.positions:
        row, col = scene.map.world_to_pixel(position["x"], position["z"])
        reader_row, reader_col = reader.map.world_to_pixel(position["x"], position["z"])
        assert truth.labels[row, col] == reader.ground_truth.labels[reader_row, reader_col]
