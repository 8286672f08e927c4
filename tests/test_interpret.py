import numpy as np
import pytest

from selros_core import SelrosError
from selros_core.interpret import interpret_rooms, min_area_rectangle
from selros_core.viewpoints import choose_viewpoint


def _layout():
    """Three rooms at 0.1 m/px: A (40x20 px) and B (40x30 px) share a 40 px wall line; C touches B in a 6 px gap."""
    labels = np.zeros((60, 100), np.int32)
    labels[0:20, 0:40] = 1
    labels[20:50, 0:40] = 2
    labels[20:26, 40:70] = 3  # joined to B along 6 px
    return labels


def test_area_percent_and_rectangle():
    rooms = interpret_rooms(_layout(), resolution=0.1)
    assert rooms[1].area_m2 == pytest.approx(8.0)
    assert rooms[2].area_m2 == pytest.approx(12.0)
    assert rooms[3].area_m2 == pytest.approx(1.8)
    assert rooms[1].area_pct == pytest.approx(100 * 8 / 21.8, abs=1e-2)
    assert (rooms[1].length_m, rooms[1].width_m) == pytest.approx((4.0, 2.0))
    assert (rooms[3].length_m, rooms[3].width_m) == pytest.approx((3.0, 0.6))


def test_adjacency_and_boundary_kinds():
    rooms = interpret_rooms(_layout(), resolution=0.1, adjacency_m=0.1, corner_m=0.3, passage_m=1.3)
    assert rooms[1].adjacent == [2]
    assert sorted(rooms[2].adjacent) == [1, 3]
    assert rooms[3].adjacent == [2]
    by_neighbour = {b.neighbour: b for b in rooms[2].boundaries}
    assert by_neighbour[1].kind == "opening" and by_neighbour[1].length_m == pytest.approx(4.0, abs=0.2)
    assert by_neighbour[3].kind == "passage" and by_neighbour[3].length_m == pytest.approx(0.6, abs=0.15)


def test_diagonal_touch_is_a_corner_and_far_rooms_are_not_adjacent():
    labels = np.zeros((40, 40), np.int32)
    labels[0:10, 0:10] = 1
    labels[10:20, 10:20] = 2
    labels[30:40, 30:40] = 3
    rooms = interpret_rooms(labels, resolution=0.05, adjacency_m=0.1)
    assert rooms[1].adjacent == [2] and rooms[1].boundaries[0].kind == "corner"
    assert rooms[3].adjacent == []


def test_rotated_rectangle():
    import cv2

    mask = np.zeros((200, 200), np.uint8)
    box = cv2.boxPoints(((100, 100), (120, 40), 30)).astype(np.int32)
    cv2.fillPoly(mask, [box], 1)
    length, width = min_area_rectangle(mask.astype(bool), 0.05)
    assert length == pytest.approx(6.0, abs=0.15) and width == pytest.approx(2.0, abs=0.15)


def test_viewpoints_inside_and_mean():
    mask = np.zeros((50, 50), bool)
    mask[0:50, 0:10] = True
    mask[40:50, 0:50] = True  # an L: its mean lies outside
    mean_row, mean_col = choose_viewpoint(mask, "mean")
    assert not mask[mean_row, mean_col]
    row, col = choose_viewpoint(mask, "inside")
    assert mask[row, col]
    with pytest.raises(ValueError, match="valid: inside, mean"):
        choose_viewpoint(mask, "centre")


@pytest.mark.parametrize("labels, resolution, message", [
    (_layout().astype(float), 0.1, r"the caller of interpret_rooms gave labels of type float64; segment ids must be integers"),
    (_layout()[None], 0.1, r"the caller of interpret_rooms gave a 3-D array; a label image is 2-D"),
    (np.zeros((4, 4)), 0.1, r"labels of type float64"),  # even with no segment in it
    (_layout().tolist(), 0.1, r"the caller of interpret_rooms gave list, not a label image"),
    (_layout() - 1, 0.1, r"negative segment ids \(smallest -1\); ids are 0 \(no room\) and 1..N"),
    (_layout(), 0.0, r"interpret_rooms: resolution must be a positive number of metres per pixel"),
    (_layout(), "5cm", r"interpret_rooms: resolution must be a positive number of metres per pixel, got '5cm'"),
])
def test_bad_labels_or_resolution_are_one_clear_error(labels, resolution, message):
    with pytest.raises(SelrosError, match=message):
        interpret_rooms(labels, resolution)


def test_a_numpy_resolution_is_a_number_like_any_other():
    assert interpret_rooms(_layout(), np.float32(0.1)).keys() == interpret_rooms(_layout(), 0.1).keys()
    with pytest.raises(SelrosError, match="resolution must be a positive number"):
        interpret_rooms(_layout(), np.bool_(True))
