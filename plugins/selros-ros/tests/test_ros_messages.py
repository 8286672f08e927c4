"""nav_msgs/OccupancyGrid in, result messages out: exact fields, frames, one clear error for bad grids."""

import json
import math

import numpy as np
import pytest

from selros_core import UNKNOWN, SelrosError
from selros_core.pipeline import Pipeline
from selros_core.recipe import parse_recipe
from selros_core.types import Scene
from selros_ros.messages import grid_from_message, map_message, result_messages, rooms_message, to_json


def test_grid_keeps_resolution_origin_yaw_and_unknown_cells(two_rooms, make_grid):
    message = make_grid(two_rooms, resolution=0.025, origin=(-12.5, 3.75, 0.6), stamp=(42, 7), frame_id="odom")
    occupancy, frame = grid_from_message(message)
    assert occupancy.resolution == 0.025
    assert occupancy.origin[:2] == (-12.5, 3.75) and occupancy.origin[2] == pytest.approx(0.6, abs=1e-12)
    assert (occupancy.cells[:4] == UNKNOWN).all()  # the top rows of the image are the last rows of the grid
    assert (occupancy.free[4:] == two_rooms[4:]).all()
    assert frame["frame_id"] == "odom" and frame["stamp"] == {"sec": 42, "nanosec": 7}
    assert frame["origin"] == message["info"]["origin"]
    again = map_message(occupancy, frame)
    assert again["info"]["origin"] == message["info"]["origin"] and again["info"]["resolution"] == 0.025
    assert again["data"].tolist() == message["data"]  # 0 / 100 / -1 round trip exactly


@pytest.mark.parametrize("change, error", [
    (lambda m: m["info"].update(resolution=0.0), "info.resolution is 0.0; it must be a positive number"),
    (lambda m: m["info"].update(resolution=float("nan")), "info.resolution is nan"),
    (lambda m: m.update(data=m["data"][:-3]), "data has 19997 cells but info.width x info.height is 200 x 100"),
    (lambda m: m["info"].update(width=0), "width and height must be positive"),
    (lambda m: m.update(data=[100] * 20000), "has no free cell"),
    (lambda m: m.pop("info"), "has no field 'info'; expected a nav_msgs/OccupancyGrid"),
])
def test_bad_grids_get_one_clear_error(two_rooms, make_grid, change, error):
    message = make_grid(two_rooms)
    change(message)
    with pytest.raises(SelrosError, match=error.replace("(", r"\(").replace(")", r"\)")):
        grid_from_message(message, "/map")


def run_on(message):
    occupancy, frame = grid_from_message(message)
    recipe = parse_recipe({"segmenter": {"name": "distance"}, "detector": None})
    return Pipeline.from_recipe(recipe).run(Scene(id="t", map=occupancy, meta={"ros": frame})), frame


def test_results_are_in_the_map_frame_and_land_on_their_rooms(two_rooms, make_grid):
    yaw = math.pi / 2
    result, frame = run_on(make_grid(two_rooms, origin=(10.0, -4.0, yaw), frame_id="building"))
    messages = to_json(result_messages(result))
    rooms = messages["rooms"]
    assert rooms["header"]["frame_id"] == "building" and rooms["info"]["origin"] == frame["origin"]
    grid = np.array(rooms["data"]).reshape(100, 200)[::-1]
    assert sorted(set(grid.ravel())) == [-1, 0, *sorted(result.improved.rooms)]
    assert (grid[result.improved.labels > 0] == result.improved.labels[result.improved.labels > 0]).all()
    names = messages["names"]["markers"]
    assert names[0]["action"] == 3  # DELETEALL first: rooms of an older map disappear
    for marker in names[1:]:
        room = marker["id"]
        viewpoint = result.room_viewpoints[room]
        # rotated by 90 degrees about the origin: the image's columns run along +y, its rows along -x
        local_x = (viewpoint.col + 0.5) * 0.05
        local_y = (100 - viewpoint.row - 0.5) * 0.05
        assert marker["pose"]["position"]["x"] == pytest.approx(10.0 - local_y)
        assert marker["pose"]["position"]["y"] == pytest.approx(-4.0 + local_x)
        assert marker["text"] == result.improved.room_labels[room] and marker["header"]["frame_id"] == "building"
    outlines = messages["outlines"]["markers"][1:]
    assert [m["id"] for m in outlines] == sorted(result.improved.rooms)
    assert all(m["type"] == 5 and len(m["points"]) % 2 == 0 and m["points"] for m in outlines)
    semantic = json.loads(messages["semantic"]["data"])
    assert [room["label"] for room in semantic["rooms"]] == [result.improved.room_labels[r]
                                                             for r in sorted(result.improved.rooms)]


def test_more_rooms_than_an_int8_grid_holds_is_refused(two_rooms, make_grid):
    occupancy, frame = grid_from_message(make_grid(two_rooms))
    labels = np.zeros(occupancy.shape, np.int32)
    labels[10:20, 10:20] = 128
    with pytest.raises(SelrosError, match="128 rooms do not fit an OccupancyGrid"):
        rooms_message(labels, occupancy, frame)
