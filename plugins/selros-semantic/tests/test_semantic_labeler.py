"""Validation, re-asking and fallbacks of the hierarchical labeler, against a scripted stand-in for an LLM."""

import json
from typing import ClassVar

from pydantic import BaseModel, ConfigDict, Field

from selros_core import Completion, LLMBackend, Registry, Transcript
from selros_semantic.labeler import HierarchicalLabeler


class ScriptedLLM(LLMBackend):
    """Test double of an external LLM: answers each level from a script; '!timeout' raises."""

    supports_schema: ClassVar[bool] = False

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        room: dict[int, list[str]] = Field(default_factory=dict, description="answers per segment, in order")
        environment: list[str] = Field(default_factory=list, description="environment-level answers, in order")

    def __init__(self, params=None):
        super().__init__(params)
        self.room_calls = 0
        self.batches = []

    def complete(self, request):
        query = request.query
        script = self.params.environment if query.level == "environment" else \
            self.params.room.setdefault(query.segments[0].info.id, [])
        answer = script.pop(0) if script else ""
        if answer == "!timeout":
            raise TimeoutError("the server did not answer within 60 s")
        return Completion(text=answer, model="scripted")

    def complete_many(self, requests):
        self.batches.append(len(requests))
        return super().complete_many(requests)


def _backend(**script):
    registry = Registry(load_entry_points=False)
    registry.add("backend", "scripted", ScriptedLLM)
    return registry.create("backend", "scripted", script)


def _label(home, backend, mode="selros", max_retries=2):
    transcript = Transcript()
    labeler = HierarchicalLabeler(HierarchicalLabeler.Params(mode=mode, max_retries=max_retries))
    return labeler.label(home, backend, transcript), transcript


def test_good_answers_are_used_as_given(home):
    backend = _backend(room={1: ["Room 001: Bathroom"], 2: ["Room 002: Bedroom"], 3: ["Bedroom"],
                             4: ["Room 004: Kitchen"]},
                       environment=["Room 001: Bathroom1\nRoom 002: Bedroom1\nRoom 003: Bedroom1\nRoom 004: Kitchen1"])
    info, transcript = _label(home, backend)
    assert info.labels == {1: "Bathroom1", 2: "Bedroom1", 3: "Bedroom1", 4: "Kitchen1"}
    assert info.first_guess == {1: "Bathroom", 2: "Bedroom", 3: "Bedroom", 4: "Kitchen"}
    assert info.warnings == [] and backend.batches == [4]
    assert [(e.stage, e.attempt) for e in transcript.entries][-1] == ("environment-level", 1)
    assert "Room 001: <Type><n>" in transcript.entries[-1].request.messages[1].content  # line format asked


def test_missing_room_and_unknown_type_are_asked_again(home):
    backend = _backend(
        room={1: ["I am not sure.", "Room 001: Bathroom"], 2: ["Bedroom"], 3: ["Bedroom"], 4: ["Kitchen"]},
        environment=["Room 001: Bathroom1\nRoom 002: Garage1\nRoom 009: Bedroom1",
                     json.dumps({"rooms": [{"room": 1, "label": "Bathroom1"}, {"room": 2, "label": "Bedroom1"},
                                           {"room": 3, "label": "Bedroom2"}, {"room": 4, "label": "Kitchen1"}]})])
    info, transcript = _label(home, backend)
    assert info.labels == {1: "Bathroom1", 2: "Bedroom1", 3: "Bedroom2", 4: "Kitchen1"}
    assert backend.batches == [4, 1]  # only the unreadable room-level answer is asked again
    stages = [(e.stage, e.attempt) for e in transcript.entries]
    assert stages.count(("room-level", 2)) == 1 and stages[-1] == ("environment-level", 2)
    reask = transcript.entries[-1].request.messages
    assert [m.role for m in reask] == ["system", "user", "assistant", "user"]
    assert "Garage1" in reask[-1].content and "no label for Room 003, Room 004" in reask[-1].content
    assert "segments that do not exist: Room 009" in reask[-1].content
    assert info.warnings == []  # the second answer was complete


def test_rooms_never_labelled_get_fallbacks_with_warnings(home):
    backend = _backend(room={1: ["Bathroom"], 2: ["Bedroom"], 3: ["?", "?", "?"], 4: ["Kitchen"]},
                       environment=["Room 002: Bedroom1", "Room 002: Bedroom1"])
    info, transcript = _label(home, backend, max_retries=1)
    assert info.labels[2] == "Bedroom1"
    assert info.labels[1] == "Bathroom1" and info.labels[4] == "Kitchen1"  # their room-level guesses
    assert info.labels[3].startswith("Bedroom") and info.labels[3] != "Bedroom1"  # from facts, not merged
    assert len([e for e in transcript.entries if e.stage == "environment-level"]) == 2
    text = " ".join(info.warnings)
    assert "Room 003 was not labelled" in text and "offline knowledge" in text and "room-level guess" in text


def test_timeouts_do_not_end_the_run(home):
    backend = _backend(room={1: ["!timeout", "Bathroom"], 2: ["!timeout"] * 3, 3: ["Bedroom"], 4: ["Kitchen"]},
                       environment=["!timeout"] * 3)
    info, transcript = _label(home, backend)
    assert sorted(info.labels) == [1, 2, 3, 4]
    assert info.labels[1] == "Bathroom1" and info.labels[4] == "Kitchen1"
    errors = [e for e in transcript.entries if e.error]
    assert all("TimeoutError" in e.error for e in errors) and len(errors) == 1 + 3 + 3
    assert 2 not in info.first_guess
    assert any("Room 002 gave no usable answer" in w for w in info.warnings)


def test_label_without_number_becomes_a_room_of_its_own(home):
    backend = _backend(environment=["Room 001: Bathroom\nRoom 002: Bedroom1\nRoom 003: Bedroom\n"
                                    "Room 004: Kitchen1"])
    info, _ = _label(home, backend, mode="obj_room_info")
    assert info.labels == {1: "Bathroom1", 2: "Bedroom1", 3: "Bedroom2", 4: "Kitchen1"}
    assert sum("no room number" in w for w in info.warnings) == 2


def test_no_segments_asks_nothing():
    info, transcript = _label([], _backend())
    assert info.labels == {} and transcript.entries == []
