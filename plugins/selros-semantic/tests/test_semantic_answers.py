from selros_semantic.answers import parse_environment_answer, parse_room_answer, split_label
from selros_semantic.labeler import check_labels


def test_paper_format_lines_with_prose_around():
    text = ("Sure! Here is the semantic information:\n\nRoom 001: Bedroom1\n- Room 002: Bedroom1 (same bed)\n"
            "**Room 003**: Living room 1\nroom_4 = Kitchen1.\nI hope this helps.")
    assert parse_environment_answer(text) == [(1, "Bedroom1"), (2, "Bedroom1"), (3, "Living room 1"),
                                              (4, "Kitchen1")]


def test_json_in_a_code_fence_inside_prose():
    text = 'The answer:\n```json\n{"rooms": [{"room": 1, "label": "Bathroom1"}, {"room": "Room 002", ' \
           '"label": "Kitchen1"}]}\n```\nDone.'
    assert parse_environment_answer(text) == [(1, "Bathroom1"), (2, "Kitchen1")]


def test_broken_json_is_repaired():
    truncated = '{"rooms": [{"room": 1, "label": "Bedroom1"}, {"room": 2, "label": "Bedroom2",}'
    assert parse_environment_answer(truncated) == [(1, "Bedroom1"), (2, "Bedroom2")]
    single_quotes = "{'Room 001': 'Kitchen1', 'Room 002': 'LivingRoom1'}"
    assert parse_environment_answer(single_quotes) == [(1, "Kitchen1"), (2, "LivingRoom1")]


def test_unreadable_answer_gives_nothing():
    assert parse_environment_answer("I cannot tell from this information.") == []


def test_room_level_answers():
    assert parse_room_answer('{"room": 3, "room_type": "bath room"}', 3) == "Bathroom"
    assert parse_room_answer("Room 003: Living room, because of the sofa", 3) == "LivingRoom"
    assert parse_room_answer("This is most likely a bedroom.", 3) == "Bedroom"
    assert parse_room_answer("Either a kitchen or a bedroom.", 3) is None


def test_split_label():
    assert split_label("Living room 2") == ("LivingRoom", 2)
    assert split_label("Bedroom") == ("Bedroom", None)
    assert split_label("Hallway3") == ("Hallway", 3)


def test_check_finds_missing_unknown_and_conflicting_rooms():
    check = check_labels([(1, "Bedroom1"), (7, "Kitchen1"), (2, "Garage1"), (3, "Bedroom1"), (3, "Bedroom2")],
                         [1, 2, 3, 4])
    assert check.labels == {1: ("Bedroom", 1), 3: ("Bedroom", 1)}
    assert any("Room 007" in r for r in check.repairs)
    assert any("Room 002 is labelled 'Garage1'" in p for p in check.problems)
    assert any("Room 003 is labelled more than once" in p for p in check.problems)
    assert any(p == "no label for Room 004" for p in check.problems)
    assert not check_labels([(1, "Kitchen1"), (2, "Bathroom1")], [1, 2]).problems


def test_padded_and_hostile_answers_are_read_without_backtracking():
    """Lines that made the old pattern backtrack for hours: each is now read in one pass."""
    padded = "Room 001: Kitchen" + " " * 100_000 + "!"
    assert parse_environment_answer(padded) == [] and parse_room_answer(padded, 1) == "Kitchen"
    rows = "\n".join(f"| Room {i:03d} {' ' * 2000}| Bedroom{i} {' ' * 2000}|" for i in range(1, 40))
    assert parse_environment_answer(rows) == [(i, f"Bedroom{i}") for i in range(1, 40)]
    assert parse_environment_answer("Room " + "0" * 50_000 + "1: Kitchen1") == []
    assert parse_environment_answer("[" * 100_000) == []
    assert split_label("Kitchen" + " " * 100_000 + "!") == ("Kitchen", None)
