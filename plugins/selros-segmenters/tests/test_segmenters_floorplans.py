"""Generated Bormann-like floor plans, and the segmenters on them plain and furnished."""

import cv2
import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import OccupancyMap

from selros_segmenters.floorplans import CORRIDOR, KINDS, floorplan_corpus, generate_floorplan


@pytest.fixture(scope="module")
def office():
    return generate_floorplan(0, "office")


def test_same_seed_same_plan_and_seeds_differ():
    first, again, other = generate_floorplan(5, "lab"), generate_floorplan(5, "lab"), generate_floorplan(6, "lab")
    assert (first.free == again.free).all() and (first.furnished == again.furnished).all()
    assert (first.rooms == again.rooms).all()
    assert first.free.shape != other.free.shape or (first.free != other.free).any()


@pytest.mark.parametrize("kind", KINDS)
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
