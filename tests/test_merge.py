import numpy as np
import pytest
from core_fixtures import registry_with_test_plugins

from selros_core import (
    OccupancyMap,
    RoomInfo,
    Scene,
    SegmentFacts,
    SelrosError,
    SemanticInfo,
    SemanticLabeler,
    use_registry,
)
from selros_core.interpret import interpret_rooms
from selros_core.merge import AdjacencyMerger, label_jaccard, merge_segments
from selros_core.pipeline import Pipeline


def _strip():
    labels = np.zeros((10, 40), np.int32)
    for seg in range(4):
        labels[:, seg * 10:(seg + 1) * 10] = seg + 1
    return labels


def test_same_label_chain_merges_and_mapping_is_kept():
    labels = _strip()
    adjacency = {1: [2], 2: [1, 3], 3: [2, 4], 4: [3]}
    merged, mapping = merge_segments(labels, {1: "Bedroom1", 2: "Bedroom1", 3: "Bedroom1", 4: "Kitchen1"}, adjacency)
    assert mapping == {1: 1, 2: 1, 3: 1, 4: 2}
    assert set(np.unique(merged)) == {1, 2}
    assert (merged[:, :30] == 1).all() and (merged[:, 30:] == 2).all()


def test_same_label_without_adjacency_stays_apart():
    labels = _strip()
    adjacency = {1: [2], 2: [1, 3], 3: [2, 4], 4: [3]}
    merged, mapping = merge_segments(labels, {1: "Bedroom1", 2: "Kitchen1", 3: "Bedroom1", 4: "Kitchen1"}, adjacency)
    assert len(set(mapping.values())) == 4
    assert np.array_equal(merged, labels)


def test_merger_plugin_uses_interpreted_adjacency_and_keeps_background():
    labels = _strip()
    labels[:, 38:] = 0
    rooms = interpret_rooms(labels, 0.05)
    merged, mapping = AdjacencyMerger().merge(
        labels, SemanticInfo(labels={1: "LivingRoom1", 2: "LivingRoom1", 3: "Bathroom1", 4: "Bathroom1"}), rooms)
    assert mapping == {1: 1, 2: 1, 3: 2, 4: 2}
    assert (merged[:, 38:] == 0).all()


def _two_rooms_and_a_door(door_px: int = 16, right_width_px: int = 60) -> np.ndarray:
    """Two 3 m deep segments at 0.05 m/px side by side, a 2 px wall between them with a door of door_px."""
    labels = np.zeros((64, 64 + right_width_px), np.int32)
    labels[2:62, 2:62] = 1
    labels[2:62, 64:64 + right_width_px] = 2
    labels[2 + (60 - door_px) // 2:2 + (60 - door_px) // 2 + door_px, 62:64] = 1
    return labels


def _merged_pairs(labels, semantic, **params):
    rooms = interpret_rooms(labels, 0.05)
    _, mapping = AdjacencyMerger(AdjacencyMerger.Params(**params)).merge(labels, semantic, rooms)
    return len(set(mapping.values()))


def test_two_rooms_behind_a_door_with_one_label_need_their_own_objects_to_join():
    labels = _two_rooms_and_a_door()
    rooms = interpret_rooms(labels, 0.05)
    assert rooms[1].boundaries[0].kind == "passage" and min(r.area_m2 for r in rooms.values()) > 2.5
    same = {1: "Bedroom1", 2: "Bedroom1"}
    # each room's own objects said something else: one label is not evidence enough
    disagreeing = SemanticInfo(labels=same, first_guess={1: "Bedroom", 2: "LivingRoom"})
    assert _merged_pairs(labels, disagreeing) == 2
    assert _merged_pairs(labels, disagreeing, evidence=False) == 1   # the paper's merge joins them
    seen = {1: ["bed"], 2: ["bed", "lamp"]}
    agreeing = SemanticInfo(labels=same, first_guess={1: "Bedroom", 2: "Bedroom"}, objects=seen)
    assert _merged_pairs(labels, agreeing) == 1
    # guesses made with no object seen (a floor plan with no object lists) come from geometry alone
    unseen = SemanticInfo(labels=same, first_guess={1: "Bedroom", 2: "Bedroom"}, objects={1: ["bed"]})
    assert _merged_pairs(labels, unseen) == 2


def test_a_fragment_behind_a_narrow_gap_joins_its_room():
    labels = _two_rooms_and_a_door(door_px=8, right_width_px=16)   # 3 m x 0.8 m: 2.4 m2, below the fragment size
    semantic = SemanticInfo(labels={1: "Kitchen1", 2: "Kitchen1"}, first_guess={1: "Kitchen", 2: "Bathroom"})
    assert _merged_pairs(labels, semantic) == 1
    assert _merged_pairs(labels, semantic, fragment_m2=2.0) == 2


def test_a_fragment_joins_through_a_corner_contact_only_the_neighbour_it_touches_most():
    labels = np.zeros((130, 136), np.int32)
    labels[2:62, 2:62] = 1                   # two 9 m2 rooms that do not touch
    labels[62:122, 70:130] = 2
    labels[62:66, 40:70] = 3                 # a 0.3 m2 sliver along room 1, touching room 2 at a corner
    rooms = interpret_rooms(labels, 0.05)
    assert [(b.neighbour, b.kind) for b in rooms[3].boundaries] == [(1, "passage"), (2, "corner")]
    semantic = SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1", 3: "Bedroom1"})
    _, mapping = AdjacencyMerger(AdjacencyMerger.Params()).merge(labels, semantic, rooms)
    assert mapping[3] == mapping[1] != mapping[2]  # the sliver does not chain the two rooms together


def test_a_wide_border_joins_room_sized_pieces_and_a_corner_never_does():
    wide = _two_rooms_and_a_door(door_px=60)
    semantic = SemanticInfo(labels={1: "LivingRoom1", 2: "LivingRoom1"}, first_guess={1: "Kitchen", 2: "Bedroom"})
    assert interpret_rooms(wide, 0.05)[1].boundaries[0].kind == "opening"
    assert _merged_pairs(wide, semantic) == 1
    assert _merged_pairs(wide, semantic, wide_border_share=1.5) == 2
    corner = np.zeros((120, 120), np.int32)
    corner[:60, :60] = 1                     # two 9 m2 rooms touching at a corner
    corner[60:, 60:] = 2
    assert interpret_rooms(corner, 0.05)[1].boundaries[0].kind == "corner"
    both = SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1"}, first_guess={1: "Bedroom", 2: "Bedroom"})
    assert _merged_pairs(corner, both) == 2 and _merged_pairs(corner, both, evidence=False) == 1
    corner[60:, 60:] = 0
    corner[60:66, 60:66] = 2                 # a sliver at the corner is a fragment of the room
    assert _merged_pairs(corner, both) == 1


def test_shared_objects_join_room_sized_pieces_whose_lists_are_alike():
    labels = _two_rooms_and_a_door()
    same = {1: "Bedroom1", 2: "Bedroom1"}
    alike = SemanticInfo(labels=same, objects={1: ["bed", "lamp", "pillow", "rug"], 2: ["bed", "lamp", "pillow"]})
    unlike = SemanticInfo(labels=same, objects={1: ["bed", "lamp", "pillow", "rug"], 2: ["bed", "towel", "mirror"]})
    assert label_jaccard(alike.objects[1], alike.objects[2]) == 0.75
    assert label_jaccard(unlike.objects[1], unlike.objects[2]) == 1 / 6
    assert _merged_pairs(labels, alike, first_guesses=False) == 2                       # off by default
    assert _merged_pairs(labels, alike, first_guesses=False, shared_objects=0.5) == 1
    assert _merged_pairs(labels, unlike, first_guesses=False, shared_objects=0.5) == 2
    assert _merged_pairs(labels, SemanticInfo(labels={1: "Bedroom1", 2: "Kitchen1"}, objects=alike.objects),
                         shared_objects=0.5) == 2                                      # labels still decide
    corner = np.zeros((120, 120), np.int32)
    corner[:60, :60], corner[60:, 60:] = 1, 2
    assert _merged_pairs(corner, alike, shared_objects=0.5) == 2                        # a corner is two rooms


class OneBedroom(SemanticLabeler):
    """Labels every segment Bedroom1 and says nothing of its objects."""

    def label(self, segments, backend, transcript):
        return SemanticInfo(labels={s.info.id: "Bedroom1" for s in segments})


def test_the_pipeline_gives_the_merger_each_segments_object_list_when_the_labeler_does_not():
    labels = _two_rooms_and_a_door()
    recipe = {"name": "t", "segmenter": None, "detector": None, "labeler": {"name": "test-one-bedroom"},
              "backend": {"name": "test-echo"},
              "merger": {"name": "adjacency", "params": {"first_guesses": False, "shared_objects": 0.5}}}
    rooms = {}
    with use_registry(registry_with_test_plugins(("labeler", "test-one-bedroom", OneBedroom))):
        for second in (["bed", "lamp", "pillow"], ["sink", "towel", "mirror"]):
            scene = Scene(id="two", map=OccupancyMap.from_free(labels > 0, 0.05), segmentation=labels,
                          objects={1: ["bed", "lamp", "pillow"], 2: second})
            result = Pipeline.from_recipe(recipe).run(scene)
            assert {k: sorted(v) for k, v in result.semantic.objects.items()} == \
                {k: sorted(v) for k, v in scene.objects.items()}
            rooms[second[0]] = len(set(result.improved.mapping.values()))
    assert rooms == {"bed": 1, "sink": 2}


def test_with_object_lists_fills_only_the_segments_without_a_list():
    facts = [SegmentFacts(info=RoomInfo(id=i, area_m2=9, area_pct=50, length_m=3, width_m=3), objects=objects)
             for i, objects in ((1, ["bed"]), (2, ["sink", "towel"]))]
    given = SemanticInfo(labels={1: "Bedroom1", 2: "Bathroom1"}, objects={1: ["bed", "lamp"]})
    assert given.with_object_lists(facts).objects == {1: ["bed", "lamp"], 2: ["sink", "towel"]}
    assert given.objects == {1: ["bed", "lamp"]}                                          # a copy


def test_without_first_guesses_the_label_is_the_object_evidence():
    labels = _two_rooms_and_a_door()
    single_query = SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1"}, objects={1: ["bed"], 2: ["bed"]})
    assert _merged_pairs(labels, single_query) == 1
    assert _merged_pairs(labels, single_query, first_guesses=False) == 2
    assert _merged_pairs(labels, SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1"})) == 2  # nothing seen


def test_the_model_evidence_joins_a_pair_when_its_probability_reaches_the_threshold():
    semantic = SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1"})
    weights = {"bias": -2.0, "border_per_perimeter": 10.0}   # log-odds -2 + 10 x border / smaller perimeter
    door, wide = _two_rooms_and_a_door(door_px=16), _two_rooms_and_a_door(door_px=60)
    # perimeters 12 m: a 0.8 m door gives log-odds -1.3, a 3 m opening +0.5
    assert _merged_pairs(door, semantic, evidence="model", join_weights=weights) == 2
    assert _merged_pairs(wide, semantic, evidence="model", join_weights=weights) == 1
    assert _merged_pairs(wide, semantic, evidence="model", join_weights=weights, join_probability=0.7) == 2
    assert _merged_pairs(door, SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom2"}), evidence="model",
                         join_weights={"bias": 5.0}) == 2   # only equal labels are ever joined


def test_merge_segments_refuses_float_labels_and_ids_that_are_strings():
    labels = np.ones((4, 6), np.int32)
    labels[:, 3:] = 2
    with pytest.raises(SelrosError, match="the caller of merge_segments gave labels of type float64"):
        merge_segments(labels.astype(float), {1: "Bedroom1", 2: "Bedroom1"}, {1: [2], 2: [1]})
    with pytest.raises(SelrosError, match=r"segment_labels must be keyed by segment id \(an int\), got the key '1'"):
        merge_segments(labels, {"1": "Bedroom1", "2": "Bedroom1"}, {1: [2], 2: [1]})
    with pytest.raises(SelrosError, match=r"adjacency must be keyed by segment id"):
        merge_segments(labels, {1: "Bedroom1", 2: "Bedroom1"}, {"1": [2]})
    merged, _ = merge_segments(labels, {1: "Bedroom1", 2: "Bedroom1"}, {1: [2], 2: [1]})
    assert merged.max() == 1


def test_the_default_chain_keeps_the_rooms_of_a_floor_plan_with_no_objects_apart():
    from selros_segmenters.floorplans import generate_floorplan

    plan = generate_floorplan(2, "lab")  # read at twice its resolution: a lab of rooms as large as living rooms
    occupancy = OccupancyMap(cells=np.where(plan.free, 0, 1).astype(np.uint8), resolution=2 * plan.resolution)
    result = Pipeline.from_recipe({"input": {"map": {"path": "unused.png"}}}).run(Scene(id="plan", map=occupancy))
    segments, rooms = len(result.segmentation.rooms), len(result.improved.rooms)
    # every label is a guess from geometry (nothing was seen), so no two segments show they are one room; when
    # such guesses counted as evidence, the 23 segments of this plan became one room
    assert segments >= 15 and rooms >= segments - 3
