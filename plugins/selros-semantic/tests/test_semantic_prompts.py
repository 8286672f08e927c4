import pytest

from selros_core import ROOM_TYPES, SelrosError, Transcript
from selros_semantic.labeler import HierarchicalLabeler
from selros_semantic.offline import OfflineReasoner
from selros_semantic.prompts import PromptSet, describe_neighbours, prompt_versions


def test_versions_ship_as_package_data():
    assert "v1" in prompt_versions()
    with pytest.raises(SelrosError, match="unknown prompt version 'v9'; available: v1"):
        PromptSet("v9")


def test_role_and_segment_lines_are_filled_from_the_templates(home, segment):
    prompts = PromptSet("v1")
    role = prompts.role()
    assert all(t in role for t in ROOM_TYPES) and "${" not in role
    facts = home[1]
    full = prompts.segment(facts, with_room_info=True, guess="Bedroom", show_guess=True)
    assert full.startswith("Room 002: area 7.00 m²")
    assert "Room 003 (wide opening, 2.4 m)" in full and "Room 001 (narrow passage, 0.9 m)" in full
    assert "{bed, pillow, lamp, chair}" in full and full.endswith("first guess: Bedroom")
    only_objects = prompts.segment(facts, with_room_info=False)
    assert only_objects == "Room 002: observed objects {bed, pillow, lamp, chair}"
    assert describe_neighbours(segment(9, [])) == "none"
    assert "observed objects {none}" in prompts.segment(segment(9, []), with_room_info=False)


def _requests(mode, home):
    transcript = Transcript()
    HierarchicalLabeler(HierarchicalLabeler.Params(mode=mode)).label(home, OfflineReasoner(), transcript)
    return transcript.entries


def test_hierarchical_mode_asks_each_room_then_the_environment(home):
    entries = _requests("selros", home)
    assert [e.stage for e in entries] == ["room-level"] * 4 + ["environment-level"]
    room = entries[0].request
    assert room.query.level == "room" and [s.info.id for s in room.query.segments] == [1]
    assert room.response_schema["title"] == "RoomGuess" and "Room 001" in room.messages[1].content
    environment = entries[-1].request
    assert environment.query.level == "environment" and environment.query.guesses[1] == "Bathroom"
    text = environment.messages[1].content
    assert "first guess: Bathroom" in text and "Room 004" in text and '"rooms"' in text  # the JSON schema


def test_single_query_ablations_differ_in_what_they_show(home):
    objects_only = _requests("obj_info", home)
    with_facts = _requests("obj_room_info", home)
    assert [e.stage for e in objects_only] == ["single-query"] == [e.stage for e in with_facts]
    assert "m²" not in objects_only[0].request.messages[1].content
    assert "m²" in with_facts[0].request.messages[1].content
    assert "first guess" not in with_facts[0].request.messages[1].content


def test_objects_seen_in_other_rooms_are_named_apart(segment):
    from selros_semantic.prompts import PromptSet

    facts = segment(4, ["chair"], neighbours=[(5, "opening", 2.0)])
    facts.seen_elsewhere = {5: {"Pillow": 1, "Bed": 2}, 7: {"Lamp": 1}}
    text = PromptSet().segment(facts, with_room_info=True)
    assert "chair; seen from here but standing in other rooms: Room 005: Bed, Pillow; Room 007: Lamp" in text


def test_v2_marks_objects_reported_from_most_segments(home):
    from selros_semantic.prompts import LabelSpread

    spread = LabelSpread.of(home)
    assert spread.widespread("chair") and not spread.widespread("bed")  # four of four; two of four is not most
    text = PromptSet("v2").segment(home[1], with_room_info=True, spread=spread)
    assert "objects {bed, pillow, lamp, chair (4 of 4 segments)}" in text
    assert "borders Room 001 (0.9 m), Room 003 (2.4 m), Room 004 (1.0 m)" in text
    assert "passage" not in text and "opening" not in text
    assert not LabelSpread.of(home[:2]).widespread("chair")  # fewer than three segments: nothing is widespread


def test_v2_environment_query_shows_the_floor_area_and_asks_for_rooms_before_the_answer(home):
    transcript = Transcript()
    labeler = HierarchicalLabeler(HierarchicalLabeler.Params(mode="selros", prompt_version="v2"))

    class LineBackend(OfflineReasoner):
        supports_schema = False

    labeler.label(home, LineBackend(), transcript)
    text = transcript.entries[-1].request.messages[1].content
    assert "26.0 m² of floor in all" in text and 'write a line "Answer:"' in text


def test_answer_section_reads_after_the_last_marker_only_in_versions_that_have_one():
    answer = "Bedroom1 = Room 001 + Room 002: bed\nRoom 002: Kitchen1 (a draft)\n**Answer:**\nRoom 001: Bedroom1\nRoom 002: Bedroom1"
    assert PromptSet("v2").answer_section(answer) == "Room 001: Bedroom1\nRoom 002: Bedroom1"
    assert PromptSet("v2").answer_section("Room 001: Bedroom1") == "Room 001: Bedroom1"
    assert PromptSet("v1").answer_section(answer) == answer
