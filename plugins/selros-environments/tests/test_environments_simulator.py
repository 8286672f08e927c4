
import cv2
import numpy as np
import pytest
from selros_core import FREE, OCCUPIED, ROOM_TYPES, UNKNOWN, SelrosError, default_registry
from selros_environments.simulator import generate_home


def test_same_seed_same_home_and_different_seeds_differ():
    first, again, other = generate_home(7), generate_home(7), generate_home(8)
    assert np.array_equal(first.map.cells, again.map.cells)
    assert np.array_equal(first.ground_truth.labels, again.ground_truth.labels)
    assert [o.model_dump() for o in first.world_objects] == [o.model_dump() for o in again.world_objects]
    assert first.map.shape != other.map.shape or not np.array_equal(first.map.cells, other.map.cells)


@pytest.mark.parametrize("seed", range(12))
def test_generated_home_properties(seed):
    scene = generate_home(seed)
    gt = scene.ground_truth
    assert 1 <= len(gt.types) <= 10
    assert set(gt.types.values()) <= set(ROOM_TYPES)
    assert set(np.unique(gt.labels)) - {0} == set(gt.types)
    # ground truth covers exactly the free cells
    assert np.array_equal(gt.labels > 0, scene.map.cells == FREE)
    # doors connect every room: the free space is one 4-connected region
    count, _ = cv2.connectedComponents((scene.map.cells == FREE).astype(np.uint8), connectivity=4)
    assert count - 1 == 1
    # furniture never cuts a room in two (specks in doorways aside)
    for room_id in gt.types:
        _, pieces, stats, _ = cv2.connectedComponentsWithStats((gt.labels == room_id).astype(np.uint8), connectivity=4)
        sizes = sorted(stats[1:, cv2.CC_STAT_AREA])
        assert sizes[-1] >= 0.99 * sum(sizes)
    # realistic sizes
    areas = {k: (gt.labels == k).sum() * scene.map.resolution ** 2 for k in gt.types}
    assert all(1.5 < a < 60 for a in areas.values()), areas
    # furniture in every room, drawn as obstacles; small objects are not obstacles
    rooms_with_furniture = {o.room for o in scene.world_objects if o.obstacle}
    assert rooms_with_furniture == set(scene.meta["rooms"])
    for obj in scene.world_objects:
        row, col = scene.map.world_to_pixel(obj.x, obj.y)
        if obj.obstacle:
            assert scene.map.cells[row, col] == OCCUPIED, obj
    assert any(not o.obstacle and o.type not in ("Painting", "Mirror") for o in scene.world_objects)


def test_doors_join_the_rooms_they_name():
    scene = generate_home(3, rooms=6)
    room_ids = scene.meta["rooms"]
    labels = scene.ground_truth.labels
    for door in scene.meta["doors"]:
        a, b = door["rooms"]
        if a == b:  # the front door
            continue
        (xa, ya), (xb, yb) = door["segment"]
        row, col = scene.map.world_to_pixel((xa + xb) / 2, (ya + yb) / 2)
        window = labels[row - 8:row + 9, col - 8:col + 9]
        assert {room_ids[a], room_ids[b]} <= set(np.unique(window))
        assert scene.map.cells[row, col] == FREE


def test_notched_outlines_leave_a_corner_of_the_bounding_box_outside():
    def outside_share(scene):
        margin = int(round(0.3 / scene.map.resolution)) + 3
        inner = scene.map.cells[margin:-margin, margin:-margin]
        return (inner == UNKNOWN).mean()

    notched = [outside_share(generate_home(seed, rooms=6, notch_probability=1.0)) for seed in range(5)]
    plain = [outside_share(generate_home(seed, rooms=6, notch_probability=0.0)) for seed in range(5)]
    assert max(plain) == 0.0
    assert min(notched) > 0.05


def test_requested_room_types_and_counts():
    scene = generate_home(1, rooms=["Kitchen", "Bathroom", "Bedroom"])
    assert sorted(scene.ground_truth.types.values()) == ["Bathroom", "Bedroom", "Kitchen"]
    assert len(generate_home(2, rooms=10).ground_truth.types) == 10
    assert len(generate_home(2, rooms=1).ground_truth.types) == 1


def test_open_plan_kitchen_and_living_room_share_no_wall():
    def opening(scene):
        (xa, ya), (xb, yb) = scene.meta["doors"][0]["segment"]
        t = np.linspace(0.05, 0.95, 50)
        cells = [scene.map.cells[scene.map.world_to_pixel(xa + (xb - xa) * s, ya + (yb - ya) * s)] for s in t]
        return float(np.hypot(xb - xa, yb - ya)), np.array(cells)

    open_plan = generate_home(5, rooms=["Kitchen", "LivingRoom"], open_plan_probability=1.0)
    with_door = generate_home(5, rooms=["Kitchen", "LivingRoom"], open_plan_probability=0.0)
    kitchen, living = (np.array(p) for p in open_plan.meta["room_polygons"].values())
    # two rooms slicing a rectangle share its full side: the extent they have in common
    shared = max(np.ptp(kitchen[:, d]) for d in (0, 1) if np.isclose(np.ptp(kitchen[:, d]), np.ptp(living[:, d])))
    open_length, open_cells = opening(open_plan)
    door_length, door_cells = opening(with_door)
    assert open_length == pytest.approx(shared, abs=0.02)
    assert door_length <= 1.0
    assert (open_cells == FREE).all() and (door_cells == FREE).all()


def test_bad_room_requests_are_clear_errors():
    with pytest.raises(SelrosError, match="1 to 10 rooms"):
        generate_home(0, rooms=11)
    with pytest.raises(SelrosError, match="Hallway"):
        generate_home(0, rooms=["Kitchen", "Hallway"])


def test_registered_environment_builds_the_same_home():
    registry = default_registry()
    environment = registry.create("environment", "home-simulator", {"seed": 4, "rooms": 3})
    scene = environment.load()
    assert np.array_equal(scene.map.cells, generate_home(4, rooms=3).map.cells)
    with pytest.raises(SelrosError, match="valid keys"):
        registry.create("environment", "home-simulator", {"sead": 4})
