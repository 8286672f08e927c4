import json

import numpy as np
import pytest

from selros_core import CompletionRequest, Message, Query, ROOM_TYPES, SelrosError, SegmentFacts, Transcript
from selros_core.interpret import interpret_rooms
from selros_semantic.knowledge import load_knowledge, normalise_object_name
from selros_semantic.labeler import HierarchicalLabeler
from selros_semantic.offline import OfflineReasoner
from selros_semantic.reasoner import ReasonerSettings, object_discounts, robust_weights, room_level_type


def _labels(segments, mode="selros"):
    transcript = Transcript()
    info = HierarchicalLabeler(HierarchicalLabeler.Params(mode=mode)).label(segments, OfflineReasoner(), transcript)
    return info, transcript


def test_toilet_and_bath_mat_make_a_bathroom(segment):
    segments = [segment(1, ["toilet", "bath_mat", "painting"], area_m2=4.0, neighbours=[(2, "passage", 0.8)]),
                segment(2, ["sofa", "coffee_table", "television_set"], area_m2=18.0, neighbours=[(1, "passage", 0.8)])]
    info, _ = _labels(segments)
    assert info.labels == {1: "Bathroom1", 2: "LivingRoom1"}
    assert info.first_guess == {1: "Bathroom", 2: "LivingRoom"}


def test_two_bedroom_halves_across_a_wide_opening_are_one_room(home):
    info, transcript = _labels(home)
    assert info.labels[2] == info.labels[3] and info.labels[2].startswith("Bedroom")
    assert info.labels[1] == "Bathroom1" and info.labels[4] == "Kitchen1" and not info.warnings
    answer = json.loads(transcript.entries[-1].completion.text)
    assert "one room together with Room 003" in answer["rooms"][1]["reason"]
    assert transcript.entries[-1].completion.model == "offline-reasoner"


def test_two_full_size_bedrooms_behind_a_doorway_stay_apart(segment):
    segments = [segment(1, ["bed", "pillow", "dresser"], area_m2=12.0, neighbours=[(2, "passage", 0.9)]),
                segment(2, ["bed", "blanket", "alarm_clock"], area_m2=11.0, neighbours=[(1, "passage", 0.9)])]
    info, _ = _labels(segments)
    assert info.labels == {1: "Bedroom1", 2: "Bedroom2"}


def test_a_toilet_room_is_not_made_the_missing_kitchen(segment):
    # Two 4 m x 4 m rooms behind a 1 m door, as a robot's map may show them: the toilet
    # and the sink are seen in the first, the bed in the second is seen through the door.
    segments = [segment(1, ["Toilet", "Sink", "Bed"], area_m2=16.25, neighbours=[(2, "passage", 1.0)],
                        length_m=4.0, width_m=4.0),
                segment(2, ["Bed"], area_m2=16.25, neighbours=[(1, "passage", 1.0)], length_m=4.0, width_m=4.0)]
    assert _labels(segments)[0].labels == {1: "Bathroom1", 2: "Bedroom1"}


def test_a_room_seeing_the_kitchen_through_its_door_stays_a_room_of_its_own(segment):
    # Both are first guessed Kitchen (the second sees the fridge and the counter through
    # the door); its dresser and side table, and the shared objects given back to the
    # kitchen, keep two full-size rooms behind a doorway apart.
    kitchen = ["Fridge", "StoveBurner", "CounterTop", "Microwave"]
    for own in (["Dresser", "SideTable"], ["Dresser", "SideTable", "Bed"]):
        segments = [segment(1, kitchen, area_m2=11.0, neighbours=[(2, "passage", 0.9)]),
                    segment(2, ["Fridge", "CounterTop", "Microwave", *own], area_m2=11.0,
                            neighbours=[(1, "passage", 0.9)])]
        info, _ = _labels(segments)
        assert info.first_guess == {1: "Kitchen", 2: "Kitchen"}
        assert info.labels == {1: "Kitchen1", 2: "Bedroom1"}


def test_a_fragment_joins_its_room(segment):
    segments = [segment(1, ["sofa", "coffee_table", "remote_control"], area_m2=19.0, neighbours=[(2, "passage", 0.6)]),
                segment(2, ["cushion", "vase"], area_m2=0.8, neighbours=[(1, "passage", 0.6)])]
    assert _labels(segments)[0].labels == {1: "LivingRoom1", 2: "LivingRoom1"}


def test_one_segment_and_no_objects(segment):
    info, transcript = _labels([segment(1, [], area_m2=15.0)])
    assert list(info.labels) == [1] and info.labels[1][:-1] in ROOM_TYPES and not info.warnings
    assert len(transcript.entries) == 2
    blank = [segment(i, [], area_m2=10.0, neighbours=[(j, "passage", 0.9) for j in (1, 2, 3) if j != i])
             for i in (1, 2, 3)]
    info, _ = _labels(blank, mode="obj_info")
    assert sorted(info.labels) == [1, 2, 3] and len(set(info.labels.values())) == 3


def test_objects_seen_everywhere_count_less():
    discounts = object_discounts([{"bed", "tv"}, {"tv"}, {"tv", "sofa"}, {"tv"}, {"tv", "bed"}], discount_from_share=0.5)
    assert discounts["tv"] == 0.0 and discounts["bed"] == 1.0
    assert object_discounts([{"bed", "tv"}, {"tv"}, {"tv"}, {"tv"}, {"sofa"}], 0.5)["tv"] == pytest.approx(0.4)
    # a small home: a fridge seen from all four segments through their openings keeps its weight
    assert object_discounts([{"fridge"}, {"fridge", "sofa"}, {"fridge"}, {"fridge", "bed"}], 0.5)["fridge"] == 1.0


def test_detector_tv_everywhere_does_not_make_living_rooms(segment):
    segments = [segment(i, ["television_set", "bed", "pillow"] if i < 3 else ["television_set", "toilet", "sink"],
                        area_m2=6.0 if i < 3 else 4.0, neighbours=[(j, "passage", 0.9) for j in (i - 1, i + 1) if 1 <= j <= 4])
                for i in (1, 2, 3, 4)]
    labels = _labels(segments)[0].labels
    assert labels[1].startswith("Bedroom") and labels[4].startswith("Bathroom")


def test_lvis_and_ai2thor_names_are_known():
    knowledge = load_knowledge()
    assert normalise_object_name("StoveBurner") == "stove_burner" and normalise_object_name("TVStand") == "tv_stand"
    for name, room_type in [("speaker_(stero_equipment)", "LivingRoom"), ("bath_mat", "Bathroom"),
                            ("television_set", "LivingRoom"), ("Toilet", "Bathroom"), ("ShowerHead", "Bathroom"),
                            ("Fridge", "Kitchen"), ("StoveBurner", "Kitchen"), ("Bed", "Bedroom"),
                            ("Sofa", "LivingRoom"), ("Television", "LivingRoom"), ("mixer_(kitchen_tool)", "Kitchen")]:
        assert ROOM_TYPES[int(np.argmax(knowledge.weights(name)))] == room_type, name
    assert knowledge.weights("chair") is None and knowledge.weights("DiningTable") is not None


def test_requests_without_facts_are_refused():
    with pytest.raises(SelrosError, match="structured query"):
        OfflineReasoner().complete(CompletionRequest(messages=[Message(role="user", content="Which room?")]))
    with pytest.raises(SelrosError, match="no segments"):
        OfflineReasoner().complete(CompletionRequest(messages=[], query=Query(
            level="environment", mode="selros", segments=[], room_types=list(ROOM_TYPES))))


def test_bad_knowledge_file_is_one_clear_error(tmp_path):
    bad = tmp_path / "objects.yaml"
    bad.write_text("objects:\n  toilet: {Garage: 3}\n")
    with pytest.raises(SelrosError, match="unknown room types"):
        OfflineReasoner(OfflineReasoner.Params(objects_knowledge=str(bad)))


def test_every_segment_of_a_twelve_segment_home_is_labelled():
    labels = np.zeros((120, 160), dtype=np.int32)
    for k in range(12):
        r, c = divmod(k, 4)
        labels[r * 40:(r + 1) * 40, c * 40:(c + 1) * 40] = k + 1
    rooms = interpret_rooms(labels, 0.05)
    vocabulary = ["bed", "pillow", "sofa", "television_set", "toilet", "sink", "refrigerator", "bowl", "chair",
                  "painting", "dining_table", "lamp"]
    segments = [SegmentFacts(info=rooms[k + 1], objects=[vocabulary[(k * 5 + j) % 12] for j in range(6)])
                for k in range(12)]
    info, _ = _labels(segments)
    assert sorted(info.labels) == list(range(1, 13))
    assert not info.fallback and set(info.first_guess) == set(range(1, 13))


def _seen(segment, sightings):
    """The segment with per-label view counts, as the pipeline's detectors report them."""
    return segment.model_copy(update={"sightings": sightings})


def test_one_false_label_does_not_flip_a_clearly_typed_segment(segment):
    # A pillow and a watch, each seen in two of the four views, and a toilet in one view only
    # (a detector's false label): the bedroom stays a bedroom. 2 m² is below the minimum
    # room area, so no area term takes part.
    bedroom = segment(1, ["pillow", "watch", "toilet"], area_m2=2.0)
    seen = _seen(bedroom, {"pillow": 2, "watch": 2, "toilet": 1})
    assert room_level_type(seen, load_knowledge(), ReasonerSettings(), use_area=True)[0] == "Bedroom"
    # Trusted as a given list without view counts (the release), the toilet decides.
    assert room_level_type(bedroom, load_knowledge(), ReasonerSettings(), use_area=True)[0] == "Bathroom"
    # The same when the toilet is the only object: a lone label still types the segment.
    lone = _seen(segment(2, ["toilet"], area_m2=2.0), {"toilet": 1})
    assert room_level_type(lone, load_knowledge(), ReasonerSettings(), use_area=True)[0] == "Bathroom"


def test_a_label_seen_by_the_neighbour_too_is_trusted():
    weights = np.array([0.0, 0.0, 0.0, 3.0])
    assert np.array_equal(robust_weights(weights, 2, ReasonerSettings(), np.zeros(4)), weights)
    once = robust_weights(weights, 1, ReasonerSettings(chance_evidence=0), np.zeros(4))
    assert once[3] == 3.0 and np.allclose(once[3] - once[:3], np.log(1 / (0.9 * np.exp(-3) + 0.1)))
    assert once[3] - once[0] < np.log(1 / 0.1)


def test_counts_past_the_listed_ones_keep_getting_less_likely():
    knowledge = load_knowledge()
    kitchens = [knowledge.log_count_probability("Kitchen", n) for n in range(8)]
    assert all(later < earlier for earlier, later in zip(kitchens[2:], kitchens[3:]))


def test_stray_kitchen_labels_do_not_outvote_a_bedroom(segment):
    # A dresser and a pillow, each seen in two views, and three food labels seen once each:
    # most kinds of objects belong to the kitchen, so stray labels point there more often
    # than anywhere; measured against what random labels give, the bedroom stays.
    bedroom = segment(1, ["dresser", "pillow", "apple", "egg", "tomato"], area_m2=2.0)
    seen = _seen(bedroom, {"dresser": 2, "pillow": 2, "apple": 1, "egg": 1, "tomato": 1})
    knowledge = load_knowledge()
    assert room_level_type(seen, knowledge, ReasonerSettings())[0] == "Bedroom"
    assert room_level_type(seen, knowledge, ReasonerSettings(chance_evidence=0))[0] == "Kitchen"
    assert knowledge.mean_weights.argmax() == ROOM_TYPES.index("Kitchen")


def test_a_piece_with_nothing_in_it_takes_its_type_from_what_it_sees_in_the_next_piece(segment):
    # located detections: the bed stands in segment 2; from segment 1 it is seen across the opening
    pieces = [segment(1, ["chair"], area_m2=6.0, neighbours=[(2, "opening", 2.0), (3, "passage", 0.9)]),
              segment(2, ["bed", "pillow"], area_m2=7.0, neighbours=[(1, "opening", 2.0)]),
              segment(3, ["refrigerator", "stove_burner"], area_m2=9.0, neighbours=[(1, "passage", 0.9)])]
    blind = OfflineReasoner(OfflineReasoner.Params(seen_elsewhere_weight=0.0))
    pieces[0].seen_elsewhere = {2: {"bed": 2, "pillow": 2}}
    with_sight = HierarchicalLabeler().label(pieces, OfflineReasoner(), Transcript()).labels
    assert with_sight[1].startswith("Bedroom") and with_sight[3] == "Kitchen1"
    from selros_semantic.reasoner import segment_evidence

    seeing = OfflineReasoner()
    bedroom = ROOM_TYPES.index("Bedroom")
    sees = segment_evidence(pieces, seeing.knowledge, seeing.settings).log_q[1][bedroom]
    blind_to = segment_evidence(pieces, blind.knowledge, blind.settings).log_q[1][bedroom]
    assert sees > blind_to + 1.0


def test_a_named_knowledge_variant_is_laid_over_the_packaged_file():
    everyday, procthor = load_knowledge(), load_knowledge("", "procthor")
    assert procthor.rooms.typical_area_m2["Kitchen"] > 1.5 * everyday.rooms.typical_area_m2["Kitchen"]
    assert procthor.rooms.count_probabilities == everyday.rooms.count_probabilities
    assert procthor.objects.objects == everyday.objects.objects
    with pytest.raises(SelrosError, match="no packaged rooms knowledge named 'mansion'; packaged variants: procthor"):
        load_knowledge("", "mansion")


def _small_mapped_home(segment):
    """16 m² of reachable floor: a 1.5 m² bathroom, a bedroom, a living room seeing the bed next door, a kitchen."""
    segments = [segment(1, ["toilet", "toilet_tissue", "bed"], area_m2=1.5, neighbours=[(2, "passage", 0.6)],
                        length_m=1.5, width_m=1.0),
                segment(2, ["bed", "pillow", "toilet"], area_m2=5.0, neighbours=[(1, "passage", 0.6), (3, "passage", 0.8)]),
                segment(3, ["sofa", "television_set", "bed"], area_m2=6.0,
                        neighbours=[(2, "passage", 0.8), (4, "passage", 0.8)]),
                segment(4, ["refrigerator", "stove", "sofa"], area_m2=3.5, neighbours=[(3, "passage", 0.8)])]
    total = sum(s.info.area_m2 for s in segments)
    for s in segments:
        s.info.area_pct = 100 * s.info.area_m2 / total
    return segments


def test_room_areas_scale_with_a_small_mapped_home(segment):
    def labels(power):
        backend = OfflineReasoner(OfflineReasoner.Params(area_scale_power=power))
        return HierarchicalLabeler().label(_small_mapped_home(segment), backend, Transcript()).labels

    # with the everyday areas a 6 m² living room is too small and joins the bedroom it sees
    assert labels(0.0) == {1: "Bathroom1", 2: "Bedroom1", 3: "Bedroom1", 4: "Kitchen1"}
    assert labels(1.0) == {1: "Bathroom1", 2: "Bedroom1", 3: "LivingRoom1", 4: "Kitchen1"}
    # knowledge/rooms.yaml: typical area x expected count (counts 0, 1, 2, ... weighted by their probabilities):
    # kitchen 10 m² x 0.97 + living room 20 x 1.1 + bedroom 12 x 1.9 + bathroom 6 x 1.6 = 64.1 m²
    assert load_knowledge().expected_home_area_m2 == pytest.approx(64.1, abs=0.1)


def test_long_given_lists_are_doubted_as_a_room_gives_only_so_many_labels(segment):
    stray = ["bowl", "cup", "knife", "fork", "spoon", "plate", "kettle", "toaster", "pot", "frying_pan", "apple",
             "banana", "sink", "towel"]
    segments = [segment(1, ["bed", "pillow", "dresser", "lamp", *stray], area_m2=12.0, neighbours=[(2, "passage", 0.9)]),
                segment(2, ["refrigerator", "stove", "microwave_oven", "dishwasher", "oven", *stray], area_m2=10.0,
                        neighbours=[(1, "passage", 0.9)])]

    def labels(k):
        backend = OfflineReasoner(OfflineReasoner.Params(own_labels_per_room=k))
        return HierarchicalLabeler().label(segments, backend, Transcript()).labels

    assert labels(0.0) == {1: "Kitchen1", 2: "Kitchen1"}       # every stray kitchen label trusted
    assert labels(10.0) == {1: "Bedroom1", 2: "Kitchen1"}
