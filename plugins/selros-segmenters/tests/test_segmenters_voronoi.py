"""The Voronoi segmenter and the free-space skeleton it shares with VRF."""

import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import FREE, OCCUPIED, UNKNOWN, OccupancyMap

from segmenter_maps import corridor_with_rooms
from selros_segmenters.skeleton import (
    basis_points,
    free_space_skeleton,
    skeleton_branches,
    skeleton_graph,
    thin,
)
from selros_segmenters.voronoi import (
    JAMB_TIP_SHARE,
    VoronoiSegmenter,
    cell_wall_tips,
    critical_points,
    free_furniture,
    merge_pieces,
    segment_voronoi,
    wall_tips,
)
from selros_segmenters.vrf_train import generate_office


def assert_rooms_found(labels: np.ndarray, rooms: np.ndarray, min_iou: float) -> None:
    metrics = segmentation_metrics(rooms, labels, mask=rooms > 0)
    assert metrics["iou"] >= min_iou, metrics


def test_thinning_keeps_one_pixel_lines_and_holes():
    free = np.zeros((40, 60), dtype=bool)
    free[5:35, 5:55] = True
    free[15:25, 25:35] = False  # a pillar: the skeleton must go round it
    skeleton = thin(free)
    assert skeleton.sum() > 0 and not skeleton[~free].any()
    # One pixel wide: no 2 x 2 block is all skeleton.
    blocks = skeleton[:-1, :-1] & skeleton[1:, :-1] & skeleton[:-1, 1:] & skeleton[1:, 1:]
    assert not blocks.any()
    # A loop around the pillar: the pillar's row and column cross the skeleton on both sides.
    assert skeleton[20, :25].any() and skeleton[20, 35:].any()
    assert skeleton[:15, 30].any() and skeleton[25:, 30].any()


def test_skeleton_graph_splits_a_cross_into_four_chains_at_one_junction():
    free = np.zeros((61, 61), dtype=bool)
    free[27:34, 2:59] = True
    free[2:59, 27:34] = True
    skeleton = free_space_skeleton(free, spur_length_px=2)
    graph = skeleton_graph(skeleton.skeleton)
    assert len(graph.junctions) == 1
    long_chains = [chain for chain in graph.chains if len(chain) > 10]
    assert len(long_chains) == 4
    assert all(ends[0] == 0 or ends[1] == 0 for ends in graph.chain_junctions)
    assert (skeleton_branches(skeleton.skeleton) >= 3).sum() >= 1


def test_critical_point_is_the_door_and_its_line_spans_the_door():
    cells, _ = corridor_with_rooms(0.05)
    free = cells == FREE
    skeleton = free_space_skeleton(free, 0.3 / 0.05)
    graph = skeleton_graph(skeleton.skeleton)
    points = critical_points(skeleton, graph, 2.6 / 0.05, 1.5 / 0.05, 1.35, 0.8 / 0.05, 1.0)
    door_rows = range(int(2.0 / 0.05), int(2.6 / 0.05))
    in_doors = [p for p in points if p[0] in door_rows]
    assert len(in_doors) == 3
    for point in in_doors:
        ends = basis_points(point, free, skeleton.clearance, skeleton.nearest)
        assert ends is not None
        (r0, c0), (r1, c1) = ends
        assert abs(np.hypot(r1 - r0, c1 - c0) * 0.05 - 0.9) < 0.2  # the door's width


@pytest.mark.parametrize("resolution", [0.05, 0.02])
def test_corridor_and_three_rooms_are_four_segments(resolution):
    cells, rooms = corridor_with_rooms(resolution)
    labels = segment_voronoi(cells == FREE, resolution)
    assert labels.max() == 4
    assert_rooms_found(labels, rooms, 0.9)
    assert ((labels > 0) == (cells == FREE)).all()


def test_generated_office_rooms_are_found():
    # Offices with solid tables: a table standing in a narrow room can split it, so the
    # bar is on the mean over several plans rather than on one.
    segmenter = VoronoiSegmenter()
    scores = []
    for seed in range(11, 17):
        office = generate_office(seed, furnished=True)
        labels = segmenter.segment(OccupancyMap.from_free(office.free, office.resolution))
        scores.append(segmentation_metrics(office.rooms, labels, mask=office.rooms > 0)["iou"])
    assert np.mean(scores) >= 0.72 and min(scores) >= 0.6, scores


def test_merge_joins_small_and_weakly_separated_pieces():
    labels = np.zeros((20, 40), dtype=np.int32)
    labels[:, :18] = 1
    labels[:, 18:20] = 2     # a sliver: too small
    labels[:, 20:] = 3
    merged = merge_pieces(labels, min_area_px=50, max_merge_area_px=100, border_fraction=0.2)
    assert merged.max() == 2
    # Pieces 1 and 3 now share a 20-pixel border (of perimeters near 80): both are
    # above the merge area limit, so they stay apart.
    assert len(np.unique(merged[:, :18])) == 1 and merged[0, 0] != merged[0, 39]
    merged = merge_pieces(labels, min_area_px=50, max_merge_area_px=1000, border_fraction=0.2)
    assert merged.max() == 1


def test_unknown_is_not_free_and_every_free_pixel_is_in_one_segment():
    cells, _ = corridor_with_rooms(0.05)
    cells[int(4 / 0.05):, :int(5 / 0.05)] = np.where(cells[int(4 / 0.05):, :int(5 / 0.05)] == FREE, UNKNOWN, OCCUPIED)
    labels = VoronoiSegmenter().segment(OccupancyMap(cells=cells, resolution=0.05))
    assert not labels[cells == UNKNOWN].any()
    assert (labels[cells == FREE] > 0).all()
    assert not labels[cells == OCCUPIED].any()


def test_single_room_is_one_segment():
    free = np.zeros((120, 160), dtype=bool)
    free[10:110, 10:150] = True
    assert segment_voronoi(free, 0.05).max() == 1


def test_registry_builds_it_with_params_and_rejects_unknown_ones():
    segmenter = default_registry().create("segmenter", "voronoi", {"min_room_area_m2": 2.0, "rise_ratio": 1.5})
    cells, rooms = corridor_with_rooms(0.05)
    assert_rooms_found(segmenter.segment(OccupancyMap(cells=cells, resolution=0.05)), rooms, 0.9)
    with pytest.raises(SelrosError, match="rise_ration"):
        default_registry().create("segmenter", "voronoi", {"rise_ration": 1.5})


def test_bad_input_gets_a_clear_error():
    segmenter = VoronoiSegmenter()
    with pytest.raises(SelrosError, match="no free space"):
        segmenter.segment(OccupancyMap(cells=np.full((50, 50), OCCUPIED, np.uint8), resolution=0.05))
    with pytest.raises(SelrosError, match="less than one pixel"):
        cells, _ = corridor_with_rooms(0.05)
        segmenter.segment(OccupancyMap(cells=cells, resolution=2.0))
    huge = OccupancyMap.model_construct(cells=np.broadcast_to(np.uint8(FREE), (10_001, 10_001)), resolution=0.05)
    with pytest.raises(SelrosError, match="10000x10000"):
        segmenter.segment(huge)


def test_plain_function_rejects_masks_without_free_space_or_pixels():
    with pytest.raises(SelrosError, match="no free space"):
        segment_voronoi(np.zeros((30, 30), dtype=bool), 0.05)
    with pytest.raises(SelrosError, match="empty"):
        segment_voronoi(np.zeros((0, 30), dtype=bool), 0.05)
    with pytest.raises(SelrosError, match="resolution"):
        segment_voronoi(np.ones((30, 30), dtype=bool), -1.0)


def hall_with_open_cells(resolution: float = 0.05) -> np.ndarray:
    """Ground truth of a 13 m x 8 m hall with a row of five 2.2 m x 2.2 m cells in its top, each open to the hall
    across its whole width (0.2 m side walls without jambs), and a corridor below the hall with a door from
    the hall and two door openings in its far wall."""
    def px(metres: float) -> int:
        return int(round(metres / resolution))

    rooms = np.zeros((px(14.0), px(13.6)), dtype=np.int32)
    rooms[px(0.2):px(8.6), px(0.2):px(13.4)] = 1  # the hall, around the row of cells
    rooms[px(0.2):px(2.6), px(0.8):px(12.8)] = 0  # the row's walls
    for index in range(5):
        x0 = 1.0 + index * 2.36
        rooms[px(0.4):px(2.6), px(x0):px(x0 + 2.16)] = 2 + index
    rooms[px(9.8):px(11.8), px(0.2):px(13.4)] = 7  # a corridor, entered through a door from the hall
    rooms[px(8.6):px(9.8), px(6.0):px(6.9)] = 7
    rooms[px(12.0):px(13.8), px(0.2):px(6.6)] = 8  # two rooms beyond it, their doors' jambs 2 m from the
    rooms[px(12.0):px(13.8), px(6.8):px(13.4)] = 9  # hall door's across the corridor
    rooms[px(11.8):px(12.0), px(5.0):px(5.9)] = 8
    rooms[px(11.8):px(12.0), px(7.5):px(8.4)] = 9
    return rooms


def test_cells_open_across_their_width_are_split_off_and_corridors_are_not():
    rooms = hall_with_open_cells()
    cells = np.where(rooms > 0, FREE, OCCUPIED).astype(np.uint8)
    occupancy = OccupancyMap(cells=cells, resolution=0.05)
    labels = VoronoiSegmenter().segment(occupancy)
    without = VoronoiSegmenter(VoronoiSegmenter.Params(max_cell_opening_m=0.0)).segment(occupancy)
    for cell in range(2, 7):  # each cell its own segment, not part of the hall's
        segment = np.bincount(labels[rooms == cell]).argmax()
        assert (labels == segment).sum() <= 1.2 * (rooms == cell).sum()
    assert_rooms_found(labels, rooms, 0.9)
    # Without the rule the clearance never narrows at a cell's opening: cells stay with the hall.
    assert segmentation_metrics(rooms, without, mask=rooms > 0)["iou"] < 0.5
    # The corridor and the hall each stay whole, and the rooms beyond it are found.
    for room in (1, 7, 8, 9):
        assert np.bincount(labels[rooms == room]).max() >= 0.9 * (rooms == room).sum()


@pytest.mark.parametrize("name", ["voronoi", "distance", "morphological", "vrf"])
def test_a_pillar_against_a_cells_side_wall_does_not_hide_the_walls_end(name):
    import cv2

    rooms = hall_with_open_cells()
    free = rooms > 0
    # A 0.5 m pillar in cell 5 against its side wall shared with cell 4, its edge 0.05 m behind the opening.
    cv2.circle(free.view(np.uint8), (round(8.33 / 0.05), round(2.3 / 0.05)), 5, 0, -1)
    occupancy = OccupancyMap.from_free(free, 0.05)
    beside = (rooms == 4) & free

    def cell_share(params: dict) -> float:
        labels = default_registry().create("segmenter", name, params).segment(occupancy)
        return (labels == np.bincount(labels[beside]).argmax()).sum() / beside.sum()

    # The pillar fills the 0.5 m disc around the wall's end: no tip there, and cell 4 stays with the hall.
    assert cell_share({"jamb_tip_radius_m": 0.0}) > 5
    assert cell_share({}) < 1.1  # the 0.35 m disc finds the end: cell 4 is a segment of its own


def office_with_table_across(second_room: bool = False) -> np.ndarray:
    """Free space of a 3 m x 8.6 m office with a 1.9 m x 0.7 m table and three chairs standing across it,
    0.55 m from both long walls (0.05 m/px); optionally a second room beyond a 0.1 m wall with a 0.9 m
    door in its middle."""
    import cv2

    def px(metres: float) -> int:
        return round(metres / 0.05)

    free = np.zeros((px(3.4), px(13.0)), dtype=bool)
    free[px(0.2):px(3.2), px(0.2):px(8.8)] = True
    table = np.zeros(free.shape, dtype=np.uint8)
    table[px(0.75):px(2.65), px(4.0):px(4.7)] = 1
    for row in (1.0, 1.7, 2.4):
        cv2.circle(table, (px(3.85), px(row)), px(0.2), 1, -1)
    free &= table == 0
    if second_room:
        free[px(0.2):px(3.2), px(8.9):px(12.8)] = True
        free[px(1.25):px(2.15), px(8.8):px(8.9)] = True
    return free


def test_table_beside_walls_does_not_cut_a_room_and_doors_still_do():
    free = office_with_table_across()
    # The table's 0.55 m gaps to the walls are clearance minima; their lines run from a straight wall
    # to free-standing furniture, so they do not cut (they did with the rule off).
    assert segment_voronoi(free, 0.05).max() == 1
    assert segment_voronoi(free, 0.05, straight_face_m=0.0).max() == 2
    labels = segment_voronoi(office_with_table_across(second_room=True), 0.05)
    assert labels.max() == 2 and labels[20, 40] == labels[20, 150] != labels[20, 220]
    # A thin wall piece standing free (between two doors) is not furniture; the table is.
    free[20:50, 30:32] = False
    furniture = free_furniture(free, 0.05)
    assert furniture[30, 86] and not furniture[30, 30]


def test_a_wall_end_found_by_both_discs_is_one_tip():
    # A 0.1 m wall standing 2 m into a 6 m x 4 m room (0.05 m/px): its free end is a tip in both discs.
    free = np.zeros((100, 140), dtype=bool)
    free[10:90, 10:130] = True
    free[10:50, 68:70] = False
    first, _ = cell_wall_tips(free, 20, jamb_tip_radius_m=0.0)
    smaller, _ = wall_tips(free, 0.35 * 20, JAMB_TIP_SHARE)
    assert len(first) == 1 and len(smaller) == 1
    assert np.abs(first[0] - smaller[0]).max() <= 2
    both, _ = cell_wall_tips(free, 20, jamb_tip_radius_m=0.35)
    assert both.tolist() == first.tolist()  # the smaller disc's tip of the same end is not added again
