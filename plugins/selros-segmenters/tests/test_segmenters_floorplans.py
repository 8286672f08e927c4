"""Generated Bormann-like floor plans, and the segmenters on them plain and furnished."""

import cv2
import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import OccupancyMap

from selros_segmenters.floorplans import CELLS, CORRIDOR, KINDS, floorplan_corpus, generate_floorplan
from selros_segmenters.furniture import furniture_statistics


@pytest.fixture(scope="module")
def office():
    return generate_floorplan(0, "office")


def test_same_seed_same_plan_and_seeds_differ():
    first, again, other = generate_floorplan(5, "lab"), generate_floorplan(5, "lab"), generate_floorplan(6, "lab")
    assert (first.free == again.free).all() and (first.furnished == again.furnished).all()
    assert (first.rooms == again.rooms).all()
    assert first.free.shape != other.free.shape or (first.free != other.free).any()


@pytest.mark.parametrize("kind", KINDS + (CELLS,))
def test_plan_has_one_corridor_network_rooms_and_furniture(kind):
    plan = generate_floorplan(3, kind)
    # Ground truth exactly on the free pixels; furniture only takes free pixels away.
    assert ((plan.rooms > 0) == plan.free).all()
    assert not (plan.furnished & ~plan.free).any()
    furniture = plan.free & ~plan.furnished
    assert 0.005 < furniture.sum() / plan.free.sum() < 0.15
    # Furniture in many pieces (legs, chairs, pillars, cabinets), not one block.
    assert cv2.connectedComponents(furniture.astype(np.uint8), connectivity=8)[0] - 1 > 50
    # The corridors form one connected room that touches most rooms' doors.
    corridor = (plan.rooms == CORRIDOR).astype(np.uint8)
    assert cv2.connectedComponents(corridor, connectivity=4)[0] - 1 == 1
    rooms = np.unique(plan.rooms[plan.rooms > CORRIDOR])
    assert rooms.size >= 8
    # Every room is one 4-connected piece, and the plan's free space is one piece.
    for room in rooms[:10]:
        assert cv2.connectedComponents((plan.rooms == room).astype(np.uint8), connectivity=4)[0] - 1 == 1
    assert cv2.connectedComponents(plan.free.astype(np.uint8), connectivity=4)[0] - 1 == 1
    assert plan.hallways == frozenset({CORRIDOR})


def test_cell_plans_have_rows_of_small_cells_open_across_their_width():
    plan = generate_floorplan(4, CELLS)
    areas = np.bincount(plan.rooms.ravel()) * plan.resolution**2
    rooms = np.flatnonzero(areas[CORRIDOR + 1:] > 0) + CORRIDOR + 1
    cells = rooms[(areas[rooms] >= 3.5) & (areas[rooms] <= 6.5)]
    assert cells.size >= 0.5 * rooms.size and cells.size >= 20
    # An open cell shares most of its width with the aisle (an office's door takes a third at most).
    pairs = [(plan.rooms[:, :-1], plan.rooms[:, 1:]), (plan.rooms[:-1, :], plan.rooms[1:, :])]
    shared = sum(np.bincount(np.where(a == CORRIDOR, b, a)[(a != b) & ((a == CORRIDOR) | (b == CORRIDOR))],
                             minlength=plan.rooms.max() + 1) for a, b in pairs) * plan.resolution
    assert np.median(shared[cells] / np.sqrt(areas[cells])) >= 0.6
    offices = generate_floorplan(4, "office")
    office_areas = np.bincount(offices.rooms.ravel()) * offices.resolution**2
    assert np.median(office_areas[CORRIDOR + 1:][office_areas[CORRIDOR + 1:] > 0]) > 6.5


def test_corpus_cycles_through_the_kinds_and_bad_input_is_refused():
    corpus = floorplan_corpus(3, seed=2)
    assert [plan.name.split("-")[0] for plan in corpus] == list(KINDS)
    with pytest.raises(SelrosError, match="kind"):
        generate_floorplan(0, "castle")
    with pytest.raises(SelrosError, match="resolution"):
        generate_floorplan(0, "office", resolution=0.0)


@pytest.mark.parametrize("name", ["voronoi", "morphological", "distance"])
def test_furnished_office_segments_nearly_like_its_plain_version(office, name):
    segmenter = default_registry().create("segmenter", name)
    plain = segmenter.segment(OccupancyMap.from_free(office.free, office.resolution))
    furnished = segmenter.segment(OccupancyMap.from_free(office.furnished, office.resolution))
    plain_iou = segmentation_metrics(office.rooms, plain, mask=office.free)["iou"]
    furnished_iou = segmentation_metrics(office.rooms, furnished, mask=office.furnished)["iou"]
    assert plain_iou >= 0.85
    assert furnished_iou >= plain_iou - 0.05
    # Where both have pixels, the two segmentations are nearly the same partition.
    assert segmentation_metrics(plain, furnished, mask=office.furnished)["iou"] >= 0.9


def two_rooms_with_furniture():
    """Two 7 x 10 m rooms at 0.05 m/px joined by a 1 m door, and the same with known furniture."""
    free = np.zeros((200, 300), dtype=bool)
    free[4:196, 4:296] = True
    free[:, 148:152] = False
    free[90:110, 148:152] = True  # the door
    rooms = np.where(free, 1, 0)
    rooms[:, 150:] *= 2
    furnished = free.copy()
    for row, col in ((50, 50), (50, 56), (56, 50), (56, 56)):
        furnished[row, col] = False  # table legs, one pixel each: one table
    furnished[4:14, 20:60] = False  # a cabinet along the top wall
    furnished[150:196, 200:208] = False  # a shelf standing out from the bottom wall
    cv2.circle(furnished.view(np.uint8), (250, 100), 8, 0, -1)  # a pillar in the open
    furnished[112:118, 142:148] = False  # a box beside the door
    return free, furnished, rooms


def test_furniture_statistics_count_what_was_drawn():
    free, furnished, rooms = two_rooms_with_furniture()
    stats = furniture_statistics(free, furnished, rooms, 0.05)
    free_m2 = free.sum() * 0.05**2
    assert stats["blobs_per_m2"] == pytest.approx(8 / free_m2)
    assert stats["leg_clusters_per_100m2"] == pytest.approx(100 / free_m2)
    assert stats["partitions_per_100m2"] == pytest.approx(100 / free_m2)  # the shelf, not the cabinet
    assert stats["free_blocks_per_100m2"] == pytest.approx(100 / free_m2)  # the pillar
    assert stats["blob_share_by_area"][0] == pytest.approx(50.0)  # the four legs of eight blobs
    touching = 40 * 10 + 46 * 8 + 6 * 6
    assert stats["wall_touching_share"] == pytest.approx(100 * touching / (~furnished & free).sum())
    assert stats["furnished_rooms"] == 100.0
    assert stats["narrowed_doorways"] == 100.0  # the box stands within 0.5 m of the one door
    assert stats["furnished_openings"] == 100.0  # the box stands against the wall beside the door
    furnished[112:118, 142:148] = free[112:118, 142:148]
    furnished[113, 144] = False  # a leg instead of the box: near the door, but not solid furniture
    legs_only = furniture_statistics(free, furnished, rooms, 0.05)
    assert legs_only["narrowed_doorways"] == 100.0 and legs_only["furnished_openings"] == 0.0
    empty = furniture_statistics(free, free, rooms, 0.05)
    assert empty["blobs_per_m2"] == 0 and empty["narrowed_doorways"] == 0 and empty["furniture_share"] == 0


def test_generated_furniture_narrows_passages_but_never_closes_a_door():
    plans = floorplan_corpus(3, seed=0)
    stats = [furniture_statistics(plan.free, plan.furnished, plan.rooms, plan.resolution) for plan in plans]
    # As in the Bormann maps: a few % of free space, mostly against walls, some doorways and passages narrowed.
    assert all(2 < s["furniture_share"] < 9 and s["wall_touching_share"] > 40 for s in stats)
    assert all(s["narrowed_doorways"] > 0 and s["narrowed_passages"] > 0 for s in stats)
    for plan in plans:
        assert (~plan.furnished & (plan.rooms == CORRIDOR)).any()  # furniture in the corridors too
        # Every room stays reachable: one component holds nearly all furnished free space.
        _, parts, sizes, _ = cv2.connectedComponentsWithStats(plan.furnished.astype(np.uint8), connectivity=4)
        assert sizes[1:, cv2.CC_STAT_AREA].max() >= 0.99 * plan.furnished.sum()


def test_open_cells_rarely_have_a_cabinet_or_pillar_at_their_opening():
    # As in the dev maps (3 of 151 doorways; none of lab_a_scan's 45): solid furniture thickens a jamb.
    plans = [generate_floorplan(seed, CELLS) for seed in range(4, 8)]
    stats = [furniture_statistics(plan.free, plan.furnished, plan.rooms, plan.resolution) for plan in plans]
    assert np.mean([s["furnished_openings"] for s in stats]) <= 3.0
    assert all(s["furniture_share"] > 1 for s in stats)


@pytest.mark.parametrize("name", ["voronoi", "morphological", "distance"])
def test_furniture_costs_at_most_three_points_on_generated_plans(name):
    segmenter = default_registry().create("segmenter", name)
    plain, furnished = [], []
    for seed, kind in enumerate(("office", "lab", "scan", "office", "lab")):
        plan = generate_floorplan(seed, kind)
        for free, scores in ((plan.free, plain), (plan.furnished, furnished)):
            labels = segmenter.segment(OccupancyMap.from_free(free, plan.resolution))
            scores.append(segmentation_metrics(plan.rooms, labels, mask=free)["iou"])
    assert np.mean(plain) >= 0.85
    assert np.mean(furnished) >= np.mean(plain) - 0.03


@pytest.fixture(scope="module")
def cell_plan():
    return generate_floorplan(4, CELLS)


@pytest.mark.parametrize("name", ["voronoi", "morphological", "distance", "vrf"])
def test_rows_of_open_cells_are_split_into_their_cells(cell_plan, name):
    occupancy = OccupancyMap.from_free(cell_plan.free, cell_plan.resolution)

    def iou(params: dict) -> float:
        labels = default_registry().create("segmenter", name, params).segment(occupancy)
        return segmentation_metrics(cell_plan.rooms, labels, mask=cell_plan.free)["iou"]

    with_cells, without = iou({}), iou({"max_cell_opening_m": 0.0})
    assert with_cells >= 0.75 and with_cells >= without + 0.15, (with_cells, without)
