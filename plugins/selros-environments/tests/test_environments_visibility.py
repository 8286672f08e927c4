import numpy as np
import pytest
from selros_core import (
    FREE,
    OCCUPIED,
    DetectedObject,
    OccupancyMap,
    Scene,
    SelrosError,
    View,
    WorldObject,
    default_registry,
)
from selros_environments.simulator import generate_home
from selros_environments.visibility import (
    VOCABULARY,
    VisibilityDetector,
    apply_noise,
    occluder_owners,
    random_surface_point,
    visible_objects,
)

RES = 0.05


def square(x, y, size):
    h = size / 2
    return [(x - h, y - h), (x + h, y - h), (x + h, y + h), (x - h, y + h)]


def two_room_scene(objects):
    """10 x 10 m, outer walls, and a wall at x = 5 m splitting it in two (no door)."""
    cells = np.full((200, 200), FREE, np.uint8)
    cells[:2, :] = cells[-2:, :] = cells[:, :2] = cells[:, -2:] = OCCUPIED
    cells[:, 99:101] = OCCUPIED
    occupancy = OccupancyMap(cells=cells, resolution=RES)
    for obj in objects:
        if obj.obstacle:
            r0, c0 = occupancy.world_to_pixel(min(p[0] for p in obj.footprint), max(p[1] for p in obj.footprint))
            r1, c1 = occupancy.world_to_pixel(max(p[0] for p in obj.footprint), min(p[1] for p in obj.footprint))
            cells[r0:r1, c0:c1] = OCCUPIED
    return Scene(id="two-rooms", map=OccupancyMap(cells=cells, resolution=RES), world_objects=objects,
                 meta={"wall_thickness_m": 0.1})


def thing(name, x, y, size=0.3, height=0.5, obstacle=True):
    return WorldObject(id=name, type=name, x=x, y=y, footprint=square(x, y, size), height=height, obstacle=obstacle)


def seen(scene, view, **options):
    options.setdefault("min_angular_size_deg", 0.0)
    options.setdefault("min_visible_share", 0.0)
    return {scene.world_objects[i].id for i in visible_objects(scene, view, **options)}


def test_wall_hides_the_other_room_and_field_of_view_limits():
    scene = two_room_scene([thing("front", 4.0, 5.0), thing("behind_wall", 7.5, 5.0), thing("behind_me", 1.0, 5.0)])
    assert seen(scene, View(x=2.5, y=5.0, heading=0)) == {"front"}
    assert seen(scene, View(x=2.5, y=5.0, heading=180)) == {"behind_me"}
    assert seen(scene, View(x=2.5, y=5.0, heading=90)) == set()
    assert seen(scene, View(x=8.0, y=5.0, heading=180)) == {"behind_wall"}


def test_range_limits_what_is_seen():
    scene = two_room_scene([thing("near", 3.0, 5.0), thing("far", 4.6, 5.0)])
    assert seen(scene, View(x=0.5, y=5.0, heading=0), range_m=3.0) == {"near"}
    assert seen(scene, View(x=0.5, y=5.0, heading=0), range_m=5.0) == {"near", "far"}


def test_objects_too_small_at_their_distance_are_not_recognised():
    scene = two_room_scene([thing("cup", 1.5, 5.0, size=0.1, height=0.1),
                            thing("far_cup", 4.0, 5.0, size=0.1, height=0.1), thing("far_sofa", 4.0, 6.0, size=2.0)])
    view = View(x=0.5, y=5.0, heading=0)
    assert seen(scene, view, min_angular_size_deg=5.0) == {"cup", "far_sofa"}
    assert seen(scene, view) == {"cup", "far_cup", "far_sofa"}


def test_mostly_hidden_objects_are_not_recognised():
    # a wardrobe hides the left part of a sofa: one of its five sample points stays visible
    wardrobe = thing("wardrobe", 2.5, 5.0, size=0.8, height=2.0)
    sofa = WorldObject(id="sofa", type="Sofa", x=4.0, y=5.6, height=0.9,
                       footprint=[(3.0, 5.2), (4.8, 5.2), (4.8, 6.0), (3.0, 6.0)])
    scene = two_room_scene([wardrobe, sofa])
    view = View(x=1.0, y=5.0, heading=0)
    assert seen(scene, view) == {"wardrobe", "sofa"}
    assert seen(scene, view, min_visible_share=0.6) == {"wardrobe"}


def test_tall_furniture_hides_what_is_behind_it_low_furniture_does_not():
    wardrobe = thing("wardrobe", 3.0, 5.0, size=1.0, height=2.0)
    hidden = thing("hidden", 4.3, 5.0, size=0.2)
    table = thing("table", 3.0, 1.0, size=1.0, height=0.7)
    beyond_table = thing("beyond_table", 4.3, 1.0, size=0.2)
    on_wardrobe = thing("on_wardrobe", 2.7, 5.0, size=0.15, obstacle=False)
    scene = two_room_scene([wardrobe, hidden, table, beyond_table, on_wardrobe])
    assert seen(scene, View(x=1.0, y=5.0, heading=0)) == {"wardrobe", "on_wardrobe"}
    assert seen(scene, View(x=1.0, y=1.0, heading=0)) == {"table", "beyond_table"}
    # from the other side of the wardrobe the hidden object is in plain view
    assert "hidden" in seen(scene, View(x=4.8, y=5.0, heading=180))
    # with a higher threshold the wardrobe no longer occludes
    assert "hidden" in seen(scene, View(x=1.0, y=5.0, heading=0), occluding_height=2.5)


def test_painting_is_seen_from_its_own_side_of_the_wall_only():
    painting = WorldObject(id="painting", type="Painting", x=4.93, y=5.0, height=0.6, obstacle=False,
                           footprint=[(4.9, 4.6), (4.98, 4.6), (4.98, 5.4), (4.9, 5.4)])
    scene = two_room_scene([painting])
    assert seen(scene, View(x=2.0, y=5.0, heading=0)) == {"painting"}
    assert seen(scene, View(x=8.0, y=5.0, heading=180)) == set()


def test_simulated_home_room_objects_are_mostly_seen_from_inside_the_room():
    scene = generate_home(11, rooms=4)
    detector = VisibilityDetector()
    for key, room_id in scene.meta["rooms"].items():
        mask = scene.ground_truth.labels == room_id
        rows, cols = np.nonzero(mask)
        x, y = scene.map.pixel_to_world(int(np.median(rows)), int(np.median(cols)))
        views = [View(x=x, y=y, heading=h) for h in (0, 90, 180, 270)]
        labels = {d.label for per_view in detector.detect(scene, views) for d in per_view}
        furniture = {o.type for o in scene.world_objects if o.room == key and o.obstacle}
        assert len(furniture & labels) >= 0.6 * len(furniture)


def _labels(detections):
    return [d.label for d in detections]


def test_noise_model_rates_and_determinism():
    rng = np.random.default_rng(0)
    beds = [DetectedObject(label="Bed", position=(1.0, 2.0))] * 20000
    noisy = apply_noise(beds, rng, miss_rate=0.2, false_positive_rate=0.0, confusion_rate=0.0, vocabulary=VOCABULARY)
    assert len(noisy) / len(beds) == pytest.approx(0.8, abs=0.01)
    assert {d.position for d in noisy} == {(1.0, 2.0)}
    noisy = apply_noise(beds, rng, miss_rate=0.0, false_positive_rate=0.2, confusion_rate=0.0, vocabulary=("Toilet",),
                        place_false=lambda rng: (9.0, 9.0))
    false = [d for d in noisy if d.label == "Toilet"]
    assert len(false) / len(beds) == pytest.approx(0.2, abs=0.01)
    assert {d.position for d in false} == {(9.0, 9.0)}
    sofas = [DetectedObject(label="Sofa")] * 20000
    noisy = _labels(apply_noise(sofas, rng, miss_rate=0.0, false_positive_rate=0.0, confusion_rate=0.3,
                                vocabulary=VOCABULARY))
    assert noisy.count("ArmChair") / 20000 == pytest.approx(0.3, abs=0.01)
    assert noisy.count("ArmChair") + noisy.count("Sofa") == 20000


def test_position_noise_has_the_given_spread():
    beds = [DetectedObject(label="Bed", position=(1.0, 2.0))] * 5000
    noisy = apply_noise(beds, np.random.default_rng(3), 0.0, 0.0, 0.0, VOCABULARY, position_noise_m=0.1)
    positions = np.array([d.position for d in noisy])
    assert positions.mean(axis=0) == pytest.approx([1.0, 2.0], abs=0.01)
    assert positions.std(axis=0) == pytest.approx([0.1, 0.1], abs=0.01)


def test_detections_stand_where_the_objects_are_and_false_ones_inside_the_view():
    scene = generate_home(4, rooms=4)
    room = np.argwhere(scene.ground_truth.labels == 1)
    x, y = scene.map.pixel_to_world(*room[len(room) // 2])
    view = View(x=x, y=y, heading=0)
    clean = VisibilityDetector().detect(scene, [view])[0]
    where = {(o.type, (o.x, o.y)) for o in scene.world_objects}
    assert clean and all((d.label, d.position) in where for d in clean)
    owners = occluder_owners(scene, 1.2)
    rng = np.random.default_rng(0)
    for _ in range(200):
        px, py = random_surface_point(owners, scene.map, view, 90.0, 8.0, rng)
        distance, bearing = np.hypot(px - x, py - y), np.degrees(np.arctan2(py - y, px - x))
        assert distance <= 8.0 and abs(bearing) <= 45.0 + 1e-6
        row, col = scene.map.world_to_pixel(px, py)
        assert owners[row, col] == 0  # on the free stretch before the first occluder


def test_detector_is_seeded_and_deterministic():
    scene = generate_home(2, rooms=5)
    x, y = scene.map.pixel_to_world(*np.argwhere(scene.ground_truth.labels == 1)[0])
    views = [View(x=x, y=y, heading=h) for h in (0, 90, 180, 270)]
    noisy = {"miss_rate": 0.3, "false_positive_rate": 0.3, "confusion_rate": 0.1}
    first = VisibilityDetector(VisibilityDetector.Params(seed=1, **noisy)).detect(scene, views)
    again = VisibilityDetector(VisibilityDetector.Params(seed=1, **noisy)).detect(scene, views)
    other = VisibilityDetector(VisibilityDetector.Params(seed=2, **noisy)).detect(scene, views)
    clean = VisibilityDetector().detect(scene, views)
    assert first == again
    assert first != other
    assert first != clean
    # without noise, every view reports exactly the visible objects
    for view, detections in zip(views, clean):
        assert sorted(d.label for d in detections) == sorted(
            scene.world_objects[i].type for i in visible_objects(scene, view))


def test_scene_without_objects_gives_empty_lists_and_bad_params_are_rejected():
    scene = Scene(id="empty", map=OccupancyMap(cells=np.zeros((10, 10), np.uint8), resolution=0.1))
    assert VisibilityDetector().detect(scene, [View(x=0.5, y=0.5, heading=0)] * 2) == [[], []]
    with pytest.raises(SelrosError, match="detector.params.miss_rate: Input should be less than or equal to 1"):
        default_registry().create("detector", "visibility", {"miss_rate": 1.5})
