"""Recording a cassette from several processes at once loses no answer."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import yaml

from selros_core import Completion, CompletionRequest, Message
from selros_semantic.replay import ReplayBackend, request_key



def _eval(recipe: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "selros_core.cli", "eval", str(recipe), "--dataset", "generated:3",
                           "--workers", "2", "--out", str(out)], capture_output=True, text=True, timeout=300)


def _recipe(path: Path, cassette: Path, mode: str) -> Path:
    path.write_text(yaml.safe_dump({
        "name": path.stem, "detector": None, "labeler": {"name": "hierarchical", "params": {"max_retries": 0}},
        "backend": {"name": "replay", "params": {"path": str(cassette), "mode": mode, "inner": {"name": "offline"}}}}))
    return path


def _transcripts(out: Path) -> list[dict]:
    return [json.loads(line) for path in sorted(out.glob("*/transcript.jsonl")) for line in path.read_text().splitlines()]


def test_recording_through_two_workers_keeps_every_answer(tmp_path):
    cassette = tmp_path / "answers.cassette.json"
    recorded = _eval(_recipe(tmp_path / "record.yaml", cassette, "record"), tmp_path / "rec")
    assert recorded.returncode == 0, recorded.stderr
    asked = _transcripts(tmp_path / "rec")  # every request and answer, written by the workers themselves
    entries = json.loads(cassette.read_text())["entries"]
    assert len(asked) > 6 and len(entries) == len(asked)
    for entry in asked:
        stored = entries[request_key(CompletionRequest.model_validate(entry["request"]))]
        assert stored["completion"]["text"] == entry["completion"]["text"]

    replayed = _eval(_recipe(tmp_path / "replay.yaml", cassette, "replay"), tmp_path / "play")
    assert replayed.returncode == 0, replayed.stderr
    metrics = json.loads((tmp_path / "play" / "metrics.json").read_text())
    assert len(metrics["homes"]) == 3 and not metrics["failed"]
    played = _transcripts(tmp_path / "play")
    assert [e["completion"]["text"] for e in played] == [e["completion"]["text"] for e in asked]
    assert not list(tmp_path.glob("*.tmp"))


class Numbered:
    """An inner backend answering each request with its own number."""

    supports_schema = False

    def __init__(self) -> None:
        self.count = 0

    def complete(self, request: CompletionRequest) -> Completion:
        self.count += 1
        return Completion(text=f"answer {request.messages[-1].content}")


def _request(text: str) -> CompletionRequest:
    return CompletionRequest(messages=[Message(role="user", content=text)])


def test_interleaved_recorders_merge_their_entries(tmp_path):
    cassette = tmp_path / "c.json"
    first, second = (ReplayBackend(ReplayBackend.Params(path=str(cassette), mode="record")) for _ in range(2))
    for recorder in (first, second):
        recorder.inner = Numbered()
    for index in range(6):  # each recorder writes the whole cassette after every answer, as workers do
        (first if index % 2 else second).complete(_request(f"question {index}"))
    player = ReplayBackend(ReplayBackend.Params(path=str(cassette), mode="replay"))
    assert [player.complete(_request(f"question {i}")).text for i in range(6)] == \
        [f"answer question {i}" for i in range(6)]
    assert not list(tmp_path.glob("*.tmp"))
