"""The morphological segmenter: room cores found by repeated erosion."""

import cv2
import numpy as np
from selros_core.registry import default_registry
from selros_core.types import FREE, OCCUPIED, OccupancyMap

from selros_segmenters.morphological import corridor_ridges, erosion_seeds, segment_morphological

RESOLUTION = 0.05


def px(metres: float) -> int:
    return int(round(metres / RESOLUTION))


def room_with_closet() -> np.ndarray:
    """A 5 m x 5 m room with a 1.5 m x 1.5 m closet behind a 0.6 m door.

    The door closes after eroding 0.3 m; the closet's core is then 0.9 m x 0.9 m (0.81 m²).
    """
    cells = np.full((px(5.4), px(7.1)), OCCUPIED, dtype=np.uint8)
    cells[px(0.2):px(5.2), px(0.2):px(5.2)] = FREE
    cells[px(0.2):px(1.7), px(5.3):px(6.8)] = FREE
    cells[px(0.6):px(1.2), px(5.2):px(5.3)] = FREE
    return cells


def test_erosion_seeds_are_disjoint_cores_within_the_area_limits():
    free = np.zeros((60, 130), dtype=bool)
    free[5:55, 5:60] = True
    free[5:55, 70:125] = True
    free[25:35, 60:70] = True  # a 10 px wide passage
    min_px, max_px = 50, 1000
    seeds = erosion_seeds(free, min_px, max_px)
    assert seeds.max() == 2
    areas = np.bincount(seeds.ravel())[1:]
    assert ((areas >= min_px) & (areas <= max_px)).all()
    assert not seeds[~free].any()
    assert set(np.unique(seeds[:, :60])) == {0, 1} or set(np.unique(seeds[:, :60])) == {0, 2}
    assert seeds[:, :60].max() != seeds[:, 70:].max()


def test_a_component_is_taken_as_soon_as_it_fits_the_limits():
    free = np.zeros((40, 40), dtype=bool)
    free[5:35, 5:35] = True  # 900 px; after one erosion 28 x 28 = 784
    seeds = erosion_seeds(free, min_px=10, max_px=800)
    assert np.bincount(seeds.ravel())[1] == 28 * 28


def test_closet_is_a_room_only_above_the_minimum_area():
    cells = room_with_closet()
    closet = (slice(px(0.2), px(1.7)), slice(px(5.3), px(6.8)))
    with_closet = segment_morphological(cells, RESOLUTION)
    assert with_closet.max() == 2
    assert (with_closet[closet] != with_closet[px(2.5), px(2.5)]).all()
    without = segment_morphological(cells, RESOLUTION, min_room_area_m2=1.0)
    assert without.max() == 1
    assert (without[cells == FREE] == 1).all()


def test_plugin_passes_its_params():
    occupancy = OccupancyMap(cells=room_with_closet(), resolution=RESOLUTION)
    registry = default_registry()
    assert registry.create("segmenter", "morphological").segment(occupancy).max() == 2
    assert registry.create("segmenter", "morphological", {"min_room_area_m2": 1.0}).segment(occupancy).max() == 1



def corridor_with_offices() -> tuple[np.ndarray, np.ndarray]:
    """Free pixels of a 12 x 1000 px corridor with ten 40 x 40 px offices behind 6 px doors, and its rooms."""
    rooms = np.zeros((60, 1010), dtype=np.int32)
    rooms[2:14, 5:1005] = 1
    for index in range(10):
        left = 10 + index * 100
        rooms[16:56, left:left + 40] = index + 2
        rooms[14:16, left + 17:left + 23] = index + 2  # the door
    return rooms > 0, rooms


def test_a_corridor_that_erodes_away_unsplit_is_one_core():
    free, rooms = corridor_with_offices()
    # The offices' cores fall within the limits; the corridor stays above 1000 px until it vanishes.
    kept = erosion_seeds(free, min_px=50, max_px=1000)
    assert np.unique(kept[rooms > 1]).size == 11  # ten office cores and the background
    corridor_cores = np.unique(kept[rooms == 1])
    assert corridor_cores.size == 2 and (kept == corridor_cores[1]).sum() > 1000
    assert not np.isin(corridor_cores[1], kept[rooms > 1])
    lost = erosion_seeds(free, min_px=50, max_px=1000, keep_large_cores=False)
    assert not lost[rooms == 1].any()  # without the rule the corridor has no core: the offices grow over it


def corridor_to_hall() -> tuple[np.ndarray, np.ndarray]:
    """A 1.6 m x 20 m corridor between ten 3.8 m x 4 m offices (0.9 m doors), open across its width to an 8 m x 7 m hall.

    Returns the occupancy cells and the rooms (1 = corridor, 2 = hall, 3-12 = offices).
    """
    rooms = np.zeros((px(10.4), px(28.4)), dtype=np.int32)
    rooms[px(4.4):px(6.0), px(0.2):px(20.2)] = 1
    rooms[px(1.7):px(8.7), px(20.2):px(28.2)] = 2
    for index in range(5):
        left = 0.2 + index * 4.0
        for side, (top, bottom, door_top, door_bottom) in enumerate(((0.2, 4.2, 4.2, 4.4), (6.2, 10.2, 6.0, 6.2))):
            label = 3 + 2 * index + side
            rooms[px(top):px(bottom), px(left):px(left + 3.8)] = label
            rooms[px(door_top):px(door_bottom), px(left + 1.4):px(left + 2.3)] = label
    return np.where(rooms > 0, FREE, OCCUPIED).astype(np.uint8), rooms


def best_iou(labels: np.ndarray, room: np.ndarray) -> float:
    """IoU of a true room with the segment that covers most of it."""
    segments, counts = np.unique(labels[room], return_counts=True)
    return counts.max() / (room | (labels == segments[counts.argmax()])).sum()


def test_a_corridor_that_vanishes_while_a_hall_survives_keeps_a_core():
    cells, rooms = corridor_to_hall()
    # The corridor erodes away at 0.8 m while the hall is still larger than max_room_area_m2, so the
    # component never erodes away whole: only its ridge can seed the corridor.
    labels = segment_morphological(cells, RESOLUTION)
    assert best_iou(labels, rooms == 1) > 0.6
    assert all(best_iou(labels, rooms == office) > 0.95 for office in range(3, 13))
    without = segment_morphological(cells, RESOLUTION, corridor_elongation=0)
    assert best_iou(without, rooms == 1) < 0.2  # the offices grow over the corridor
    assert all(best_iou(without, rooms == office) < 0.9 for office in range(3, 13))


def test_the_gap_between_a_long_table_and_a_wall_is_no_corridor():
    cells = np.full((px(6.4), px(8.4)), OCCUPIED, dtype=np.uint8)
    cells[px(0.2):px(6.2), px(0.2):px(8.2)] = FREE
    cells[px(0.7):px(1.5), px(1.2):px(7.2)] = OCCUPIED  # a 6 m x 0.8 m table 0.5 m from the wall
    assert segment_morphological(cells, RESOLUTION).max() == 1
    assert segment_morphological(cells, RESOLUTION, corridor_min_width_m=0).max() == 2


def test_corridor_ridges_keep_long_plateaus_outside_the_cores():
    free = np.zeros((20, 60), dtype=bool)
    free[2:8, 2:58] = True  # a stretch 6 px wide: its ridge is two rows at distance 3
    free[10:18, 2:12] = True  # a square: its ridge is one short plateau
    distance = cv2.distanceTransform(np.pad(free, 1).astype(np.uint8), cv2.DIST_C, 3)[1:-1, 1:-1]
    ridges = corridor_ridges(distance, free, min_px=10, elongation=3)
    assert ridges.max() == 1
    assert (ridges > 0).sum() == 2 * 52 and ridges[4:6, 4:56].all()  # rows and columns at distance 3
    assert corridor_ridges(distance, free, min_px=10, elongation=3, min_width=8).max() == 0
    assert corridor_ridges(distance, np.zeros_like(free), min_px=10, elongation=3).max() == 0


def test_ridges_of_one_corridor_network_share_a_label():
    free = np.zeros((40, 120), dtype=bool)
    free[2:8, 2:60] = True  # 6 px wide, ridge at distance 3
    free[2:12, 60:118] = True  # 10 px wide, ridge at distance 5, joined to the first without narrowing
    free[20:26, 2:60] = True  # 6 px wide, apart from both
    free[12:20, 100:104] = True  # a 4 px passage: to reach the third stretch a path comes within 2 px of a wall
    distance = cv2.distanceTransform(np.pad(free, 1).astype(np.uint8), cv2.DIST_C, 3)[1:-1, 1:-1]
    ridges = corridor_ridges(distance, free, min_px=10, elongation=3)
    first, second, third = ridges[4, 30], ridges[6, 90], ridges[22, 30]
    assert first > 0 and first == second
    assert third > 0 and third != first
    assert ridges.max() == 2
