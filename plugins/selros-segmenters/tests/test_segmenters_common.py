"""Shared helpers of selros_segmenters.common, and the behaviour every erosion/distance segmenter shares."""

import cv2
import numpy as np
import pytest
from selros_core.cli import main as selros_main
from selros_core.errors import SelrosError
from selros_core.mapio import read_label_image
from selros_core.registry import default_registry
from selros_core.types import FREE, OCCUPIED, UNKNOWN, OccupancyMap

from selros_segmenters.common import (
    area_limits_px,
    coarse_free,
    complete_segmentation,
    fine_labels,
    free_space,
    grow_regions,
    components,
    relabel_sequential,
    segment_on_grid,
    threshold_levels,
    threshold_steps,
    without_clutter,
)
from selros_segmenters.distance import segment_distance
from selros_segmenters.morphological import segment_morphological
from selros_segmenters.voronoi import segment_voronoi

SEGMENT_FUNCTIONS = {"morphological": segment_morphological, "distance": segment_distance}


def floor_plan(resolution: float, furniture: bool = False) -> tuple[np.ndarray, list[np.ndarray]]:
    """Occupancy cells of two 4 m x 4 m rooms side by side, joined by a 0.9 m doorway.

    Walls are 0.1 m thick; with ``furniture`` a 1 m x 0.6 m table stands in each room.
    Returns the cells and the free mask of each room (the doorway belongs to neither).
    """
    def px(metres: float) -> int:
        return int(round(metres / resolution))

    wall, room = px(0.1), px(4.0)
    height, width = 2 * wall + room, 3 * wall + 2 * room
    cells = np.full((height, width), OCCUPIED, dtype=np.uint8)
    cells[wall:wall + room, wall:wall + room] = FREE
    cells[wall:wall + room, 2 * wall + room:2 * wall + 2 * room] = FREE
    door_top = wall + px(1.5)
    cells[door_top:door_top + px(0.9), wall + room:2 * wall + room] = FREE
    if furniture:
        for left in (wall + px(1.5), 2 * wall + room + px(1.5)):
            cells[wall + px(1.7):wall + px(2.3), left:left + px(1.0)] = OCCUPIED
    rooms = []
    for left in (wall, 2 * wall + room):
        mask = np.zeros(cells.shape, dtype=bool)
        mask[wall:wall + room, left:left + room] = True
        rooms.append(mask & (cells == FREE))
    return cells, rooms


def add_chair_ring(cells: np.ndarray, resolution: float) -> None:
    """Chairs of 0.2 m x 0.2 m, 0.2 m apart, around a 2.4 m x 2.2 m table area in the first room."""
    def px(metres: float) -> int:
        return int(round(metres / resolution))

    top, left, chair = px(1.2), px(1.0), px(0.2)
    for step in range(0, px(2.4), px(0.4)):
        cells[top:top + chair, left + step:left + step + chair] = OCCUPIED
        cells[top + px(2.0):top + px(2.0) + chair, left + step:left + step + chair] = OCCUPIED
    for step in range(0, px(2.2), px(0.4)):
        cells[top + step:top + step + chair, left:left + chair] = OCCUPIED
        cells[top + step:top + step + chair, left + px(2.2):left + px(2.2) + chair] = OCCUPIED


def assert_rooms_found(labels: np.ndarray, cells: np.ndarray, rooms: list[np.ndarray]) -> None:
    free = cells == FREE
    assert (labels[free] > 0).all(), "every free pixel must be in a segment"
    assert (labels[~free] == 0).all(), "non-free pixels must not be in a segment"
    assert len(np.unique(labels[free])) == len(rooms)
    for room in rooms:
        values, counts = np.unique(labels[room], return_counts=True)
        assert counts.max() / counts.sum() > 0.97, f"a room is split over segments {values} ({counts})"
    owners = {int(np.bincount(labels[room]).argmax()) for room in rooms}
    assert len(owners) == len(rooms), "two rooms share a segment"


def test_free_space_excludes_unknown_and_drops_specks():
    cells = np.full((100, 100), OCCUPIED, dtype=np.uint8)
    cells[10:60, 10:60] = FREE
    cells[20:30, 20:30] = UNKNOWN
    cells[80:83, 80:83] = FREE  # 9 px = 0.0225 m² at 0.05 m/px
    free = free_space(cells, 0.05, min_area_m2=0.1)
    assert free.sum() == 50 * 50 - 100
    assert not free[20:30, 20:30].any()
    assert not free[80:83, 80:83].any()
    assert free_space(cells, 0.05, min_area_m2=0.0)[80:83, 80:83].all()


def test_free_space_accepts_a_boolean_mask():
    mask = np.zeros((40, 40), dtype=bool)
    mask[5:35, 5:35] = True
    assert (free_space(mask, 0.05) == mask).all()


@pytest.mark.parametrize("resolution", [0, -0.05, float("nan"), float("inf"), "fine", "0.05", True])
def test_free_space_rejects_meaningless_resolutions(resolution):
    with pytest.raises(SelrosError, match="resolution"):
        free_space(np.ones((10, 10), dtype=bool), resolution)


def test_free_space_takes_a_numpy_resolution():
    mask = np.zeros((40, 40), dtype=bool)
    mask[5:35, 5:35] = True
    assert (free_space(mask, np.float32(0.05)) == free_space(mask, 0.05)).all()


def test_free_space_refuses_numbers_that_are_not_cell_values():
    image = np.zeros((40, 40), np.uint8)
    image[5:35, 5:35] = 255  # a 0/255 image, white = free
    for values in (image, image / 255.0 * 0.5):
        with pytest.raises(SelrosError, match=r"the map is a (uint8|float64) array holding the values 0(\.0)?, "
                                              r"(255|0\.5); give a bool free mask \(True = free, e.g. image > 250\) "
                                              r"or integer occupancy cells 0 free"):
            free_space(values, 0.05)
    assert free_space(image > 250, 0.05).sum() == 900
    assert free_space(np.where(image > 250, FREE, UNKNOWN).astype(np.int64), 0.05).sum() == 900
    with pytest.raises(SelrosError, match=r"float64 array holding the values 0\.0, 1\.0"):
        free_space((image > 250).astype(float), 0.05)  # a 0.0 / 1.0 free mask, which cells would read upside down


def test_free_space_errors():
    with pytest.raises(SelrosError, match="no free space"):
        free_space(np.full((20, 20), OCCUPIED, dtype=np.uint8), 0.05)
    with pytest.raises(SelrosError, match="no free space"):
        free_space(np.full((20, 20), UNKNOWN, dtype=np.uint8), 0.05)
    with pytest.raises(SelrosError, match="empty"):
        free_space(np.zeros((0, 5), dtype=bool), 0.05)
    with pytest.raises(SelrosError, match="2-D"):
        free_space(np.ones((3, 3, 3), dtype=bool), 0.05)
    with pytest.raises(SelrosError, match="no free area of at least"):
        free_space(np.ones((10, 10), dtype=bool), 0.0001)
    huge = np.broadcast_to(np.ones(1, dtype=bool), (10_001, 10_000))  # no memory behind it
    with pytest.raises(SelrosError, match="at most 10000x10000"):
        free_space(huge, 0.05)


def test_without_clutter_fills_small_obstacle_blobs_only():
    free = np.zeros((40, 60), dtype=bool)
    free[1:39, 1:59] = True
    free[10:13, 10:13] = False   # 9 px blob
    free[20:30, 20:30] = False   # 100 px blob
    cleared = without_clutter(free, 50)
    assert cleared[10:13, 10:13].all()
    assert not cleared[20:30, 20:30].any()
    assert not cleared[0].any()  # the outline stays
    assert (without_clutter(free, 0) == free).all()


def test_without_clutter_fills_compact_free_standing_blobs_not_thin_wall_pieces():
    free = np.zeros((60, 80), dtype=bool)
    free[1:59, 1:79] = True
    cv2.circle(free.view(np.uint8), (20, 20), 6, 0, -1)  # a round pillar, 113 px
    free[40:43, 10:50] = False  # a wall piece between two doors, 120 px, long and thin
    free[10:25, 50:53] = False  # a thin partition standing free, 45 px
    cleared = without_clutter(free, 10, free_standing_area_px=200)
    assert cleared[14:27, 14:27].all()
    assert not cleared[40:43, 10:50].any() and not cleared[10:25, 50:53].any()
    assert not cleared[0].any()
    kept = without_clutter(free, 10)
    assert not kept[20, 20] and (kept == free).all()
    assert not without_clutter(free, 10, free_standing_area_px=100)[20, 20]  # larger than the limit


def pillar_plan(resolution: float) -> tuple[np.ndarray, list[np.ndarray]]:
    """A 2.6 m x 6 m room with two round pillars (1 m across) beside a 4 m x 6 m room, joined by a 0.9 m door."""
    def px(metres: float) -> int:
        return int(round(metres / resolution))

    wall, height, narrow, wide = px(0.1), px(6.0), px(2.6), px(4.0)
    cells = np.full((2 * wall + height, 3 * wall + narrow + wide), OCCUPIED, dtype=np.uint8)
    cells[wall:wall + height, wall:wall + narrow] = FREE
    cells[wall:wall + height, 2 * wall + narrow:2 * wall + narrow + wide] = FREE
    cells[wall + px(2.5):wall + px(3.4), wall + narrow:2 * wall + narrow] = FREE
    for centre in (1.5, 4.5):
        cv2.circle(cells, (wall + narrow // 2, wall + px(centre)), px(0.5), int(OCCUPIED), -1)
    rooms = []
    for left, width in ((wall, narrow), (2 * wall + narrow, wide)):
        mask = np.zeros(cells.shape, dtype=bool)
        mask[wall:wall + height, left:left + width] = True
        rooms.append(mask & (cells == FREE))
    return cells, rooms


@pytest.mark.parametrize("name", ["morphological", "distance", "voronoi"])
def test_free_standing_pillars_do_not_split_a_narrow_room(name):
    cells, rooms = pillar_plan(0.05)
    segment = {"voronoi": lambda cells, resolution, **kw: segment_voronoi(cells == FREE, resolution, **kw),
               **SEGMENT_FUNCTIONS}[name]
    assert_rooms_found(segment(cells, 0.05), cells, rooms)
    if name != "distance":  # the pillars' narrowings cut the room when they count as walls
        # (for voronoi also as walls, not furniture, beside the straight room walls: straight_face_m=0)
        walls = {"straight_face_m": 0.0} if name == "voronoi" else {}
        assert segment(cells, 0.05, free_standing_area_m2=0, **walls).max() > len(rooms)


def test_area_limits_px():
    assert area_limits_px(1.0, 50.0, 0.05) == pytest.approx((400.0, 20000.0))
    with pytest.raises(SelrosError, match="min"):
        area_limits_px(5.0, 5.0, 0.05)
    with pytest.raises(SelrosError, match="less than one pixel"):
        area_limits_px(1.0, 50.0, 2.0)


def test_grow_regions_follows_free_paths_not_straight_lines():
    # A U-shaped corridor: the wall between the arms makes the pixel just right of
    # the wall far from seed 1 along free space although it is close as the crow flies.
    free = np.zeros((30, 23), dtype=bool)
    free[1:29, 1:6] = True     # left arm
    free[1:29, 17:22] = True   # right arm
    free[24:29, 1:22] = True   # bottom
    seeds = np.zeros(free.shape, dtype=np.int32)
    seeds[1, 1] = 1
    seeds[1, 21] = 2
    grown = grow_regions(seeds, free)
    assert (grown[free] > 0).all() and (grown[~free] == 0).all()
    assert (grown[1:20, 1:6] == 1).all()
    assert (grown[1:20, 17:22] == 2).all()
    left_share = (grown[24:29, 1:11] == 1).mean()
    assert left_share > 0.9


def test_grow_regions_leaves_unseeded_components_and_ignores_seeds_on_walls():
    free = np.zeros((10, 21), dtype=bool)
    free[1:9, 1:9] = True
    free[1:9, 10:20] = True  # separated by a one-pixel wall at column 9
    seeds = np.zeros(free.shape, dtype=np.int32)
    seeds[4, 4] = 3
    seeds[0, 15] = 7  # on a wall: ignored
    grown = grow_regions(seeds, free)
    assert (grown[1:9, 1:9] == 3).all()
    assert (grown[1:9, 10:20] == 0).all()


def test_complete_segmentation_labels_every_free_pixel_once():
    free = np.zeros((10, 21), dtype=bool)
    free[1:9, 1:9] = True
    free[1:9, 10:20] = True
    seeds = np.zeros(free.shape, dtype=np.int32)
    seeds[4, 4] = 5
    labels = complete_segmentation(seeds, free)
    assert set(np.unique(labels[free])) == {1, 2}
    assert (labels[1:9, 1:9] == 1).all() and (labels[1:9, 10:20] == 2).all()
    assert (labels[~free] == 0).all()


def test_relabel_sequential():
    labels = np.array([[0, 7, 7], [3, 0, 12]])
    assert relabel_sequential(labels).tolist() == [[0, 2, 2], [1, 0, 3]]
    assert relabel_sequential(np.zeros((2, 2), dtype=int)).tolist() == [[0, 0], [0, 0]]


def test_coarse_free_and_fine_labels():
    free = np.ones((5, 7), dtype=bool)
    free[0, 0] = False
    coarse = coarse_free(free, 2)
    assert coarse.shape == (3, 4)
    assert not coarse[0, 0]              # one blocked pixel blocks the cell
    assert coarse[1, 1] and coarse[0, 2]
    assert not coarse[2].any() and not coarse[:, 3].any()  # partial edge cells
    fine = fine_labels(np.arange(12).reshape(3, 4), 2, free.shape)
    assert fine.shape == free.shape
    assert fine[3, 5] == 6 and fine[4, 6] == 11


def test_segment_on_grid_crop_gives_the_same_cells_as_the_whole_image():
    free = np.zeros((60, 70), dtype=bool)
    free[7:30, 5:33] = True
    free[33:55, 5:33] = True
    free[30:33, 15:18] = True  # a narrow passage that vanishes on the 4-pixel grid
    free[7:55, 36:66] = True
    labels = segment_on_grid(free, 4, components)
    whole = complete_segmentation(fine_labels(components(coarse_free(free, 4)), 4, free.shape), free)
    assert (labels == whole).all()
    assert labels.max() == 3 and (labels[free] > 0).all()


def test_threshold_levels_link_components_to_their_parents():
    # A dumbbell: two 9x9 squares joined by a 1-pixel-high bridge.
    free = np.zeros((11, 25), dtype=bool)
    free[1:10, 1:10] = True
    free[1:10, 15:24] = True
    free[5, 10:15] = True
    distance = cv2.distanceTransform(np.pad(free, 1).astype(np.uint8), cv2.DIST_C, 3)[1:-1, 1:-1]
    levels = threshold_levels(distance, 2)
    assert levels[0].area.tolist()[1:] == [9 * 9 * 2 + 5]
    assert levels[1].area.size == 3  # the bridge is gone: two squares of 7x7
    assert levels[1].area[1:].tolist() == [49, 49]
    assert levels[1].parent[1:].tolist() == [1, 1]
    assert levels[-1].followed.sum() == 0
    assert [level.threshold for level in levels] == list(range(len(levels)))


def test_threshold_steps_grow_beyond_twenty_pixels():
    steps = threshold_steps(5000.0, 0.1)
    assert steps[:21] == list(range(21))
    assert steps[21:24] == [22, 24, 26]
    assert steps[-1] <= 5000 and len(steps) < 100
    assert threshold_steps(0.5, 0.1) == [0]


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_a_map_without_walls_is_one_segment(name):
    labels = SEGMENT_FUNCTIONS[name](np.ones((800, 800), dtype=bool), 0.05)
    assert labels.min() == 1 and labels.max() == 1


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
@pytest.mark.parametrize("resolution", [0.05, 0.02])
@pytest.mark.parametrize("furniture", [False, True])
def test_two_rooms_joined_by_a_doorway_give_two_segments(name, resolution, furniture):
    cells, rooms = floor_plan(resolution, furniture)
    labels = SEGMENT_FUNCTIONS[name](cells, resolution)
    assert labels.dtype == np.int32 and labels.shape == cells.shape
    assert_rooms_found(labels, cells, rooms)


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_a_ring_of_chairs_is_clutter_not_a_room(name):
    cells, rooms = floor_plan(0.05)
    add_chair_ring(cells, 0.05)
    rooms = [room & (cells == FREE) for room in rooms]
    assert_rooms_found(SEGMENT_FUNCTIONS[name](cells, 0.05), cells, rooms)
    # Kept as walls, the chairs enclose a space of their own; for morphological the band around them is a corridor
    # core too, as a corridor ring round an inner block is (without corridor cores it is not).
    kept = {"clutter_area_m2": 0, "free_standing_area_m2": 0}
    assert SEGMENT_FUNCTIONS[name](cells, 0.05, **kept).max() == (4 if name == "morphological" else 3)
    if name == "morphological":
        assert SEGMENT_FUNCTIONS[name](cells, 0.05, corridor_elongation=0, **kept).max() == 3


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_plugin_segments_an_occupancy_map(name):
    cells, rooms = floor_plan(0.05)
    segmenter = default_registry().create("segmenter", name, {"min_free_area_m2": 0.2})
    labels = segmenter.segment(OccupancyMap(cells=cells, resolution=0.05))
    assert_rooms_found(labels, cells, rooms)


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_selros_segment_command_writes_the_rooms(name, tmp_path):
    cells, rooms = floor_plan(0.05)
    grey = np.select([cells == FREE, cells == UNKNOWN], [254, 205], 0).astype(np.uint8)
    cv2.imwrite(str(tmp_path / "plan.png"), grey)
    out = tmp_path / "labels.png"
    assert selros_main(["segment", str(tmp_path / "plan.png"), "--resolution", "0.05",
                        "--algorithm", name, "--out", str(out)]) == 0
    assert_rooms_found(read_label_image(out), cells, rooms)


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_plugin_rejects_bad_params(name):
    with pytest.raises(SelrosError, match="valid keys"):
        default_registry().create("segmenter", name, {"min_room_area": 2})
    with pytest.raises(SelrosError, match="must be smaller than"):
        default_registry().create("segmenter", name, {"min_room_area_m2": 20, "max_room_area_m2": 10})


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_unknown_cells_and_specks_get_no_segment(name):
    cells, rooms = floor_plan(0.05)
    cells[30:50, 30:50] = UNKNOWN      # an unexplored patch inside the first room
    cells[0:2, 0:2] = FREE             # a speck outside the walls
    labels = SEGMENT_FUNCTIONS[name](cells, 0.05)
    assert (labels[30:50, 30:50] == 0).all()
    assert (labels[0:2, 0:2] == 0).all()
    without_speck = cells.copy()
    without_speck[0:2, 0:2] = OCCUPIED
    assert_rooms_found(labels, without_speck, [room & (without_speck == FREE) for room in rooms])


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_single_room_gives_one_segment(name):
    cells = np.full((110, 150), OCCUPIED, dtype=np.uint8)
    cells[5:105, 5:145] = FREE  # 5 m x 7 m
    labels = SEGMENT_FUNCTIONS[name](cells, 0.05)
    assert set(np.unique(labels)) == {0, 1}
    assert (labels[cells == FREE] == 1).all()


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_free_space_smaller_than_a_room_is_one_segment_per_component(name):
    free = np.zeros((40, 40), dtype=bool)
    free[2:12, 2:12] = True   # 0.25 m² each at 0.05 m/px, above the speck limit
    free[20:30, 20:30] = True
    labels = SEGMENT_FUNCTIONS[name](free, 0.05, min_room_area_m2=1.0)
    assert set(np.unique(labels)) == {0, 1, 2}
    assert (labels[free] > 0).all()


@pytest.mark.parametrize("name", SEGMENT_FUNCTIONS)
def test_bad_maps_give_clear_errors(name):
    segment = SEGMENT_FUNCTIONS[name]
    with pytest.raises(SelrosError, match="no free space"):
        segment(np.full((50, 50), OCCUPIED, dtype=np.uint8), 0.05)
    with pytest.raises(SelrosError, match="at most 10000x10000"):
        segment(np.broadcast_to(np.zeros(1, dtype=np.uint8), (20_000, 10_000)), 0.05)
    with pytest.raises(SelrosError, match="less than one pixel"):
        segment(np.zeros((50, 50), dtype=np.uint8), 5.0)
