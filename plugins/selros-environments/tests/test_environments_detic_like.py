import numpy as np
import pytest
from selros_core import SelrosError, View, default_registry
from selros_core.merge import label_jaccard
from selros_environments.corpus import corpus_home
from selros_environments.detic_like import (DeticLikeModel, draw_home_wide, fitted_model, load_models,
                                            home_state, object_types_by_room, report_rate, room_labels, room_rng,
                                            scene_rng, segment_lists)
from selros_environments.list_statistics import (SIGNATURES, SegmentContext, home_statistics, label_class,
                                                 segment_contexts, segment_rooms, summarise)
from selros_environments.lvis import HALLUCINATIONS, OBJECT_NAMES, salience_class
from selros_environments.procthor import Asset, AssetDatabase, house_to_scene


def point(x, z, y=0.0):
    return {"x": x, "y": y, "z": z}


def house():
    """A kitchen (0-4 m) with a fridge and a microwave, a door, a bathroom (4-8 m) with a toilet and a sink."""
    corners = [[(0, 0), (4, 0), (4, 3), (0, 3)], [(4, 0), (8, 0), (8, 3), (4, 3)]]
    walls = [{"id": f"w{r}{i}", "polygon": [point(*c[i]), point(*c[(i + 1) % 4]), point(*c[i], 2.5)]}
             for r, c in enumerate(corners) for i in range(4)]
    objects = [("fridge", "Fridge_1", 0.5, 2.5), ("microwave", "Microwave_1", 2.0, 2.8),
               ("toilet", "Toilet_1", 7.5, 2.5), ("sink", "Sink_1", 6.0, 2.8)]
    return {
        "rooms": [{"id": f"room|{r}", "roomType": t, "floorPolygon": [point(*p) for p in c]}
                  for r, (t, c) in enumerate(zip(("Kitchen", "Bathroom"), corners))],
        "walls": walls,
        "doors": [{"id": "door", "wall0": "w01", "holePolygon": [point(1.0, 0), point(2.0, 0, 2.1)]}],
        "objects": [{"id": i, "assetId": a, "position": point(x, z, 0.3), "rotation": point(0, 0)}
                    for i, a, x, z in objects],
    }


ASSETS = AssetDatabase({name: Asset(name.split("_")[0], (0.4, 0.6, 0.4))
                        for name in ("Fridge_1", "Microwave_1", "Toilet_1", "Sink_1")})
SILENT = dict(own_rate=0.0, neighbour_rate=0.0, far_rate=0.0, home_wide_labels=0.0, fixtures=0.0, hallucinations=0.0)


def names_of(types):
    return {name for t in types for name, _ in OBJECT_NAMES[t][1]}


def test_lists_come_from_the_rooms_the_rates_name():
    scene = house_to_scene(house(), resolution=0.05, assets=ASSETS)
    by_room = object_types_by_room(scene)
    assert sorted(map(sorted, by_room.values())) == [["Fridge", "Microwave"], ["Sink", "Toilet"]]
    kitchen = next(r for r, t in scene.ground_truth.types.items() if t == "Kitchen")
    bathroom = next(r for r, t in scene.ground_truth.types.items() if t == "Bathroom")
    segmentation = scene.ground_truth.labels  # one segment per room
    own = segment_lists(scene, segmentation, DeticLikeModel(**{**SILENT, "own_rate": 1.0}))
    assert own[kitchen] and set(own[kitchen]) <= names_of(["Fridge", "Microwave"])
    assert own[bathroom] and set(own[bathroom]) <= names_of(["Sink", "Toilet"])
    across = segment_lists(scene, segmentation, DeticLikeModel(**{**SILENT, "neighbour_rate": 1.0}))
    assert across[kitchen] and set(across[kitchen]) <= names_of(["Sink", "Toilet"])
    nothing = segment_lists(scene, segmentation, DeticLikeModel(**{**SILENT, "hallucinations": 30.0}), seed=1)
    assert all(set(labels) <= set(HALLUCINATIONS) and len(labels) > 10 for labels in nothing.values())
    assert nothing == segment_lists(scene, segmentation, DeticLikeModel(**{**SILENT, "hallucinations": 30.0}), seed=1)


def test_detector_plugin_reports_the_viewers_room_over_its_views():
    scene = house_to_scene(house(), resolution=0.05, assets=ASSETS)
    detector = default_registry().create("detector", "detic-like", {"kind": "02m", "overrides": {
        **SILENT, "own_rate": 1.0}})
    views = [View(x=6.0, y=1.5, heading=h) for h in (0, 90, 180, 270)]
    per_view = detector.detect(scene, views)
    labels = {d.label for detections in per_view for d in detections}
    assert len(per_view) == 4 and labels and labels <= names_of(["Sink", "Toilet"])
    with pytest.raises(SelrosError, match=r"overrides \{'own_rate': 2.0\} are not valid rates of own_rate, .*less than or equal to 1"):
        default_registry().create("detector", "detic-like", {"overrides": {"own_rate": 2.0}})
    with pytest.raises(SelrosError, match="kinds are"):
        fitted_model("3m")


def report_shares(model, types_by_room, room, labels, draws=1500):
    """How often each label appears in ``draws`` lists of a viewer in ``room`` (two rooms, neighbours)."""
    counts = dict.fromkeys(labels, 0)
    for draw in range(draws):
        listed = room_labels(room, types_by_room, {1: {2}, 2: {1}}, [], model, scene_rng(0, "test", draw),
                             room_rng(0, f"test{draw}", room, model))
        for label in labels:
            counts[label] += label in listed
    return {label: count / draws for label, count in counts.items()}


def test_conspicuous_objects_are_reported_more_often_in_their_room():
    assert (salience_class("Fridge"), salience_class("Microwave"), salience_class("Mug")) == ("large", "medium",
                                                                                              "small")
    assert report_rate(0.3, "Fridge", 1.0) > report_rate(0.3, "Microwave", 1.0) == pytest.approx(0.3)
    assert report_rate(0.3, "Microwave", 1.0) > report_rate(0.3, "Mug", 1.0)
    assert report_rate(0.3, "Fridge", 0.0) == report_rate(0.3, "Mug", 0.0) == pytest.approx(0.3)
    types = {1: ["Fridge", "Mug"], 2: ["Toilet", "SoapBar"]}
    salient = DeticLikeModel(**{**SILENT, "own_rate": 0.3, "salience": 1.0})
    shares = report_shares(salient, types, 1, ["refrigerator", "mug"])
    assert shares["refrigerator"] > 0.6 and shares["mug"] < 0.15
    alike = report_shares(salient.model_copy(update={"salience": 0.0}), types, 1, ["refrigerator", "mug"])
    assert alike["refrigerator"] == pytest.approx(0.3 * 0.95, abs=0.05)
    assert alike["mug"] == pytest.approx(0.3 * 0.8, abs=0.05)


def test_negative_leak_salience_lets_small_things_leak_more_than_large_ones():
    types = {1: ["Fridge", "Mug"], 2: ["Toilet", "SoapBar"]}
    leaky = DeticLikeModel(**{**SILENT, "neighbour_rate": 0.3, "leak_salience": -1.0})
    shares = report_shares(leaky, types, 1, ["toilet", "soap", "refrigerator"])
    assert shares["refrigerator"] == 0  # the own room's objects have own_rate 0
    assert shares["soap"] > 0.5 and shares["toilet"] < 0.15


def test_home_wide_object_labels_are_mostly_small_things():
    model = DeticLikeModel(home_wide_labels=4.0)
    counts = {"bed": 0, "pen": 0}
    for draw in range(600):
        labels = draw_home_wide({1: ["Bed", "Pen"]}, model, scene_rng(0, "home", draw))
        for label in counts:
            counts[label] += label in labels
    assert counts["pen"] > 5 * max(counts["bed"], 1)


def test_signature_statistics_per_room_type():
    contexts = {1: SegmentContext("Bathroom", frozenset({"Bedroom"})), 2: SegmentContext("Bedroom", frozenset()),
                3: SegmentContext("Bedroom", frozenset()), 4: SegmentContext(None, frozenset())}
    # a television stands in bedrooms too: no leak of the living room's signature into segment 2
    lists = {1: ["toilet", "pillow", "cup"], 2: ["bed", "television_set"], 3: ["cup", "sofa"], 4: ["bed"]}
    summary = summarise([home_statistics(lists, contexts)])
    assert summary["Bathroom_segments"] == 1 and summary["Bedroom_segments"] == 2
    assert summary["Bathroom_own_signature"] == 1.0 and summary["Bathroom_other_signature"] == 1.0
    assert summary["Bedroom_own_signature"] == 0.5 and summary["Bedroom_other_signature"] == 0.5
    assert summary["Bathroom_away_share"] == pytest.approx(2 / 3) and summary["Bedroom_away_share"] == 0.5
    assert summary["Kitchen_segments"] == 0 and summary["Kitchen_own_signature"] == 0.0


def test_viewpoints_of_one_room_share_draws_by_room_agreement():
    types = {1: ["Fridge", "Mug", "Microwave", "Toaster"], 2: ["Toilet", "SoapBar"]}
    noisy = DeticLikeModel(own_rate=0.5, neighbour_rate=0.2, fixtures=3.0, hallucinations=4.0)

    def list_pairs(model, draws=300):
        return [tuple(room_labels(1, types, {1: {2}, 2: {1}}, [], model, scene_rng(0, "test", draw, viewer),
                                  room_rng(0, f"test{draw}", 1)) for viewer in (1, 2)) for draw in range(draws)]

    def mean_similarity(model):
        return float(np.mean([label_jaccard(first, second) for first, second in list_pairs(model)]))

    alone = mean_similarity(noisy)
    assert mean_similarity(noisy.model_copy(update={"room_agreement": 0.5})) > alone + 0.1
    # with full agreement only the number of fixtures and false detections is the viewpoint's own
    silent_extras = {"room_agreement": 1.0, "fixtures": 0.0, "hallucinations": 0.0}
    assert all(first == second for first, second in list_pairs(noisy.model_copy(update=silent_extras)))
    # the shares reported stay those of the rates: agreement changes how alike two lists are, not what one holds
    assert report_shares(noisy.model_copy(update={"room_agreement": 0.7}), types, 1, ["refrigerator"]) == \
        pytest.approx(report_shares(noisy, types, 1, ["refrigerator"]), abs=0.05)
    # without agreement a model draws its lists as before room agreement existed
    assert room_rng(0, "test", 1, noisy) is None and room_rng(0, "test", 0) is None
    scene = house_to_scene(house(), resolution=0.05, assets=ASSETS)
    segmentation = scene.ground_truth.labels.copy()
    state = home_state(scene, noisy, 0)
    assert segment_lists(scene, segmentation, noisy) == {
        segment: room_labels(room, *state, noisy, scene_rng(0, scene.id, "segment", segment))
        for segment, room in segment_rooms(segmentation, scene.ground_truth.labels).items()}


def test_list_similarity_of_segments_of_one_room_and_of_two():
    contexts = {1: SegmentContext("Bedroom", frozenset(), room=1), 2: SegmentContext("Bedroom", frozenset(), room=1),
                3: SegmentContext("Kitchen", frozenset(), room=2)}
    lists = {1: ["bed", "lamp"], 2: ["bed", "lamp", "rug", "pillow"], 3: ["lamp", "stove"]}
    summary = summarise([home_statistics(lists, contexts)])
    assert summary["same_room_jaccard"] == pytest.approx(0.5)
    assert summary["other_room_jaccard"] == pytest.approx((1 / 3 + 1 / 5) / 2)


def test_label_classes():
    bathroom_next_to_kitchen = SegmentContext("Bathroom", frozenset({"Kitchen"}))
    assert label_class("toilet", bathroom_next_to_kitchen) == "own"
    assert label_class("refrigerator", bathroom_next_to_kitchen) == "neighbour"
    assert label_class("bed", bathroom_next_to_kitchen) == "elsewhere"
    assert label_class("trash_can", bathroom_next_to_kitchen) == "anywhere"
    assert label_class("dolphin", bathroom_next_to_kitchen) == "nowhere"


@pytest.mark.parametrize("kind", ["02m", "025m"])
def test_fitted_model_reproduces_its_statistics_on_unseen_generated_homes(kind):
    """The shipped rates were fitted on corpus seed 0; homes of another seed show the fitted statistics."""
    shipped = load_models()
    if kind not in shipped.dev:
        pytest.skip("the shipped models file records no fitted statistics")
    statistics, scenes = [], [corpus_home(index, kind, seed=7, resolution=0.05) for index in range(24)]
    for scene in scenes:
        contexts = segment_contexts(scene.segmentation, scene.ground_truth.labels, scene.ground_truth.types,
                                    scene.map.resolution)
        statistics.append(home_statistics(scene.objects, contexts))
    measured, target = summarise(statistics), shipped.dev[kind]
    assert measured["own_share"] == pytest.approx(target["own_share"], abs=0.05)
    assert measured["nowhere_share"] == pytest.approx(target["nowhere_share"], abs=0.05)
    assert measured["neighbour_share"] == pytest.approx(target["neighbour_share"], abs=0.05)
    assert measured["labels_per_segment"] == pytest.approx(target["labels_per_segment"], rel=0.2)
    assert 0 < measured["home_wide_share"] < 0.6
    # a room type's signature objects are listed more often in its own segments than in other types'
    for room, signature in SIGNATURES.items():
        own, other = [], []
        for scene in scenes:
            for segment, context in segment_contexts(scene.segmentation, scene.ground_truth.labels,
                                                     scene.ground_truth.types, scene.map.resolution).items():
                if context.own is not None:
                    (own if context.own == room else other).append(bool(signature & set(scene.objects[segment])))
        assert np.mean(own) > np.mean(other) + 0.05, room


def test_corpus_homes_are_reproducible_and_release_like():
    first = corpus_home(3, "025m", seed=2, resolution=0.05)
    again = corpus_home(3, "025m", seed=2, resolution=0.05)
    assert first.id == "025m-00003" and first.meta["corpus"]["kind"] == "025m"
    assert np.array_equal(first.segmentation, again.segmentation) and first.objects == again.objects
    assert set(first.objects) == set(np.unique(first.segmentation).tolist()) - {0}
    assert first.meta["raster"]["kind"] == "reachable"
    assert not (first.segmentation[~first.map.free]).any()
    other = corpus_home(3, "025m", seed=3, resolution=0.05)
    assert other.objects != first.objects


@pytest.mark.parametrize("symmetry", range(8))
def test_transformed_house_keeps_rooms_objects_and_doorways(symmetry):
    from selros_environments.corpus import transform_house
    from selros_environments.reachable import ReachableGrid

    swap, flip_x, flip_z = bool(symmetry & 1), bool(symmetry & 2), bool(symmetry & 4)
    original = house_to_scene(house(), resolution=0.05, assets=ASSETS)
    moved_house = transform_house(house(), swap, flip_x, flip_z, 0.9, (0.125, 0.0))
    moved = house_to_scene(moved_house, resolution=0.05, assets=ASSETS)
    areas = sorted((original.ground_truth.labels == r).sum() for r in original.ground_truth.types)
    moved_areas = sorted((moved.ground_truth.labels == r).sum() for r in moved.ground_truth.types)
    assert moved_areas == pytest.approx([a * 0.81 for a in areas], rel=0.06)
    assert object_types_by_room(moved) == object_types_by_room(original)
    fridge = next(o for o in moved.world_objects if o.type == "Fridge")
    x, z = (2.5, 0.5) if swap else (0.5, 2.5)
    assert (fridge.x, fridge.y) == pytest.approx(((-x if flip_x else x) * 0.9 + 0.125, (-z if flip_z else z) * 0.9))
    # the 1 m doorway keeps its width: both rooms stay one reachable piece
    reachable = house_to_scene(moved_house, resolution=0.05, assets=ASSETS, reachable=ReachableGrid())
    assert len(reachable.ground_truth.types) == 2


@pytest.mark.parametrize("symmetry", range(8))
def test_transformed_footprints_are_the_transformed_original_ones(symmetry):
    from selros_environments.corpus import transform_house

    swap, flip_x, flip_z = bool(symmetry & 1), bool(symmetry & 2), bool(symmetry & 4)
    one = house()
    one["objects"] = [{"id": "bed", "assetId": "Bed_1", "position": point(1.5, 1.2, 0.3),
                       "rotation": {"x": 0, "y": 30.0, "z": 0}}]
    assets = AssetDatabase({"Bed_1": Asset("Bed", (2.0, 0.5, 0.9))})
    before = np.array(house_to_scene(one, resolution=0.05, assets=assets).world_objects[0].footprint)
    after = np.array(house_to_scene(transform_house(one, swap, flip_x, flip_z, 1.0, (0.0, 0.0)), resolution=0.05,
                                    assets=assets).world_objects[0].footprint)
    expected = before[:, ::-1] if swap else before.copy()
    expected *= [-1 if flip_x else 1, -1 if flip_z else 1]
    assert np.allclose(sorted(map(tuple, after.round(3))), sorted(map(tuple, expected.round(3))), atol=2e-3)


def test_fitting_recovers_the_rates_that_made_the_statistics():
    """Statistics drawn with known rates on generated homes lead the search (from salience 0) to rates that
    give them, with conspicuous objects reported more often."""
    from selros_environments.fit_detector import fit_model, generated_homes, generated_summary, mismatch

    homes = generated_homes("02m", 20, seed=5, resolution=0.05)
    truth = DeticLikeModel(own_rate=0.4, neighbour_rate=0.15, far_rate=0.02, salience=1.5, leak_salience=-0.5,
                           home_wide_labels=4.0, home_wide_rate=0.8, fixtures=1.0, hallucinations=3.0)
    target = generated_summary(homes, truth)
    fitted = fit_model(homes, target)
    start = mismatch(generated_summary(homes, DeticLikeModel()), target)
    assert mismatch(generated_summary(homes, fitted), target) < min(5.0, 0.05 * start)
    assert fitted.salience > 0.75 and fitted.leak_salience < 0
