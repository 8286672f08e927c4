"""Pure geometry: heading <-> AI2-THOR yaw, reachable positions -> map, pose planning, top-view extent, resampling."""

import math

import numpy as np
import pytest
from scipy import ndimage
from selros_core import FREE, OCCUPIED, OccupancyMap, SelrosError
from selros_ai2thor.geometry import (
    heading_to_thor_yaw,
    occupancy_from_reachable,
    orthographic_extent,
    plan_pose,
    reachable_array,
    resample_labels,
    thor_yaw_to_heading,
)


def unity_forward(yaw_deg):
    """Unity's documented convention: yaw 0 faces +z, yaw 90 faces +x (clockwise seen from above)."""
    yaw = math.radians(yaw_deg)
    return math.sin(yaw), math.cos(yaw)


def test_cardinal_headings_map_to_the_yaws_that_face_the_same_way():
    assert [heading_to_thor_yaw(h) for h in (0, 90, 180, 270)] == [90.0, 0.0, 270.0, 180.0]


@pytest.mark.parametrize("heading", [0.0, 30.0, 90.0, 135.0, 180.0, 270.0, 315.0, -90.0, 450.0])
def test_yaw_faces_the_map_direction_of_the_heading(heading):
    fx, fz = unity_forward(heading_to_thor_yaw(heading))
    assert fx == pytest.approx(math.cos(math.radians(heading)), abs=1e-9)
    assert fz == pytest.approx(math.sin(math.radians(heading)), abs=1e-9)
    assert thor_yaw_to_heading(heading_to_thor_yaw(heading)) == pytest.approx(heading % 360.0)


def two_room_positions(grid=0.25):
    """Room A x in [0, 2], room B x in [2.5, 4.5] (z in [0, 1.5]), joined by one doorway cell row at z = 0.75."""
    xs_a = np.arange(0.0, 2.0 + 1e-9, grid)
    xs_b = np.arange(2.5, 4.5 + 1e-9, grid)
    zs = np.arange(0.0, 1.5 + 1e-9, grid)
    room_a = [(x, z) for x in xs_a for z in zs]
    room_b = [(x, z) for x in xs_b for z in zs]
    return np.array(room_a), np.array(room_b), np.array([(2.25, 0.75)])


def test_reachable_cells_tile_the_free_space_and_gaps_stay_occupied():
    room_a, room_b, door = two_room_positions()
    occupancy = occupancy_from_reachable(np.vstack([room_a, room_b]), grid_size=0.25, resolution=0.05)
    free = occupancy.free
    # each position owns a 0.25 m cell = 5 x 5 pixels, and cells do not overlap
    assert free.sum() == (len(room_a) + len(room_b)) * 25
    components, count = ndimage.label(free)
    assert count == 2
    for x, z in np.vstack([room_a, room_b]):
        assert occupancy.cells[occupancy.world_to_pixel(x, z)] == FREE
    # the column of cells at x = 2.25 is not reachable: a wall between the rooms
    assert occupancy.cells[occupancy.world_to_pixel(2.25, 0.75)] == OCCUPIED
    # the border is occupied all round
    assert not free[0].any() and not free[-1].any() and not free[:, 0].any() and not free[:, -1].any()


def test_cells_of_a_fractional_pixel_size_tile_without_slivers():
    # 0.25 m cells at 0.02 m/px are 12.5 pixels wide; positions carry float noise as AI2-THOR's do
    rng = np.random.default_rng(0)
    block = np.array([(1.0 + 0.25 * i, -2.0 + 0.25 * j) for i in range(9) for j in range(7)])
    block += rng.normal(0, 1e-6, block.shape)
    occupancy = occupancy_from_reachable(block, grid_size=0.25, resolution=0.02)
    rows, cols = np.nonzero(occupancy.free)
    assert occupancy.free[rows.min():rows.max() + 1, cols.min():cols.max() + 1].all()
    assert occupancy.free.sum() * 0.02 ** 2 == pytest.approx(9 * 7 * 0.0625, rel=0.03)
    for x, z in block:
        assert occupancy.cells[occupancy.world_to_pixel(x, z)] == FREE
    # the free block spans x 0.875 .. 3.125 and z -2.125 .. -0.375, to the pixel
    for x, z in [(0.85, -1.0), (3.15, -1.0), (2.0, -2.15), (2.0, -0.35)]:
        assert occupancy.cells[occupancy.world_to_pixel(x, z)] == OCCUPIED, (x, z)
    for x, z in [(0.9, -1.0), (3.1, -1.0), (2.0, -2.1), (2.0, -0.4)]:
        assert occupancy.cells[occupancy.world_to_pixel(x, z)] == FREE, (x, z)


def test_a_doorway_cell_joins_the_rooms_and_pixel_centres_round_trip():
    room_a, room_b, door = two_room_positions()
    occupancy = occupancy_from_reachable(np.vstack([room_a, room_b, door]), 0.25, 0.05)
    assert ndimage.label(occupancy.free)[1] == 1
    row, col = occupancy.world_to_pixel(1.0, 0.5)
    x, y = occupancy.pixel_to_world(row, col)
    assert abs(x - 1.0) <= 0.025 + 1e-9 and abs(y - 0.5) <= 0.025 + 1e-9


def test_free_margin_grows_the_free_area():
    room_a, _, _ = two_room_positions()
    plain = occupancy_from_reachable(room_a, 0.25, 0.05)
    grown = occupancy_from_reachable(room_a, 0.25, 0.05, free_margin=0.1)
    # a 2.25 x 1.75 m block of cells grows by 0.1 m on every side
    assert plain.free.sum() * 0.05 ** 2 == pytest.approx(2.25 * 1.75)
    assert grown.free.sum() * 0.05 ** 2 == pytest.approx(2.45 * 1.95)


def test_reachable_array_rejects_empty_and_malformed_lists():
    with pytest.raises(SelrosError, match="no reachable positions"):
        reachable_array([])
    with pytest.raises(SelrosError, match="numeric x, y and z"):
        reachable_array([{"x": 1.0, "z": 2.0}])
    assert reachable_array([{"x": 1, "y": 0.9, "z": 2}]).tolist() == [[1.0, 0.9, 2.0]]


def test_plan_pose_snaps_to_the_nearest_reachable_position_with_its_height():
    reachable = np.array([[0.0, 0.90, 0.0], [1.0, 0.91, 0.0], [1.0, 0.92, 1.0]])
    pose = plan_pose(0.9, 0.8, heading=90.0, reachable=reachable, horizon=30.0)
    assert (pose.x, pose.y, pose.z) == (1.0, 0.92, 1.0)
    assert pose.yaw == 0.0 and pose.horizon == 30.0
    assert pose.offset_m == pytest.approx(math.hypot(0.1, 0.2))
    arguments = pose.teleport_arguments()
    assert arguments["position"] == {"x": 1.0, "y": 0.92, "z": 1.0}
    assert arguments["rotation"] == {"x": 0.0, "y": 0.0, "z": 0.0}
    assert arguments["standing"] is True
    assert plan_pose(0.9, 0.8, 180.0, reachable).key() != pose.key()


def test_orthographic_extent_follows_centre_size_and_aspect():
    camera = {"position": {"x": 3.0, "y": 10.0, "z": -2.0}, "rotation": {"x": 90, "y": 0, "z": 0},
              "orthographic": True, "orthographicSize": 4.0}
    assert orthographic_extent(camera, width=200, height=100) == (-5.0, 11.0, -6.0, 2.0)
    with pytest.raises(SelrosError, match="orthographicSize"):
        orthographic_extent({"position": {"x": 0, "z": 0}}, 10, 10)


def test_resample_labels_keeps_each_world_point_s_label():
    source = OccupancyMap(cells=np.zeros((100, 150), np.uint8), resolution=0.02, origin=(1.0, 2.0, 0.0))
    labels = np.zeros(source.shape, np.int32)
    labels[:, :75] = 1          # x in [1.0, 2.5)
    labels[:, 75:] = 2          # x in [2.5, 4.0)
    labels[:50, :] += 10        # y in [3.0, 4.0)
    target = OccupancyMap(cells=np.zeros((50, 80), np.uint8), resolution=0.05, origin=(0.5, 1.8, 0.0))
    out = resample_labels(labels, source, target)
    for x, y, expected in [(1.5, 2.5, 1), (3.0, 2.5, 2), (1.5, 3.5, 11), (3.5, 3.9, 12), (0.7, 2.5, 0),
                           (2.0, 1.9, 0), (4.2, 2.5, 0)]:
        assert out[target.world_to_pixel(x, y)] == expected, (x, y)
