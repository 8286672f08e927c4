import json

import pytest

from selros_core import SelrosError, Transcript, default_registry
from selros_semantic.labeler import HierarchicalLabeler
from selros_semantic.replay import ReplayBackend


def _run(backend, segments):
    transcript = Transcript()
    info = HierarchicalLabeler().label(segments, backend, transcript)
    return info, transcript


def test_record_then_replay_exactly(tmp_path, home):
    cassette = tmp_path / "run.cassette.json"
    recorder = default_registry().create("backend", "replay", {
        "path": str(cassette), "mode": "record", "inner": {"name": "offline", "params": {"guess_weight": 1.0}}})
    recorded, recorded_transcript = _run(recorder, home)
    stored = json.loads(cassette.read_text())
    assert stored["supports_schema"] is True and len(stored["entries"]) == len(home) + 1

    player = ReplayBackend(ReplayBackend.Params(path=str(cassette), mode="replay"))
    assert player.supports_schema is True and player.inner is None
    replayed, replayed_transcript = _run(player, home)
    assert replayed.labels == recorded.labels and replayed.first_guess == recorded.first_guess
    assert [e.completion.text for e in replayed_transcript.entries] == \
        [e.completion.text for e in recorded_transcript.entries]


def test_a_miss_names_the_request(tmp_path, home, segment):
    cassette = tmp_path / "run.cassette.json"
    _run(ReplayBackend(ReplayBackend.Params(path=str(cassette), mode="record")), home)
    player = ReplayBackend(ReplayBackend.Params(path=str(cassette), mode="replay"))
    other = [segment(1, ["sofa"], area_m2=20.0)]
    info, transcript = _run(player, other)  # inside a run, a miss becomes a fallback with a warning
    assert transcript.entries[0].error.startswith("SelrosError: replay cassette")
    assert "has no answer for the room-level request 'room_guess' starting 'Room-level question: consider this " \
           "one segment" in transcript.entries[0].error
    assert any("not labelled" in w for w in info.warnings)


def test_missing_or_foreign_cassette(tmp_path):
    with pytest.raises(SelrosError, match="does not exist; record it first"):
        ReplayBackend(ReplayBackend.Params(path=str(tmp_path / "none.json")))
    foreign = tmp_path / "foreign.json"
    foreign.write_text('{"hello": 1}')
    with pytest.raises(SelrosError, match="is not a SeLRoS replay cassette"):
        ReplayBackend(ReplayBackend.Params(path=str(foreign)))
    with pytest.raises(SelrosError, match="unknown backend plugin 'nope'"):
        ReplayBackend(ReplayBackend.Params(path=str(tmp_path / "x.json"), mode="record", inner={"name": "nope"}))
