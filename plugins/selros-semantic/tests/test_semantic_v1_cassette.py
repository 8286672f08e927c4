"""The recorded answers of a real LLM to prompts v1 (../shared/data/llm) as a regression test.

Every request the hierarchical labeler makes on the dev homes must still be found in the cassette (prompts
v1 and the facts they show are unchanged), and every recorded answer must parse into a complete labelling
without a re-ask or a fallback, so the merge works on the model's own labels.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

DATA = Path(__file__).resolve().parents[3].parent / "shared" / "data"
CASSETTE = DATA / "llm" / "selros30-dev-v1.cassette.json"


@pytest.mark.skipif(not CASSETTE.is_file(), reason="the shared LLM answers are not present")
def test_v1_cassette_replays_and_parses_on_every_dev_home(tmp_path):
    recipe = {"name": "v1", "segmenter": None, "detector": None, "interpreter": {"name": "room-info"},
              "labeler": {"name": "hierarchical", "params": {"mode": "selros", "prompt_version": "v1",
                                                               "max_retries": 2}},
              "backend": {"name": "replay", "params": {"path": str(CASSETTE)}}, "merger": {"name": "adjacency"}}
    (tmp_path / "recipe.yaml").write_text(yaml.safe_dump(recipe))
    subprocess.run([sys.executable, "-m", "selros_core.cli", "eval", str(tmp_path / "recipe.yaml"), "--dataset",
                    f"selros-release:{DATA / 'selros30-dev'}", "--out", str(tmp_path / "eval"), "--workers", "1"],
                   check=True, capture_output=True)
    metrics = json.loads((tmp_path / "eval" / "metrics.json").read_text())
    assert len(metrics["homes"]) == 15 and all("iou" in m for m in metrics["homes"].values())
    recorded = len(json.loads(CASSETTE.read_text())["entries"])
    asked = 0
    for home in metrics["homes"]:
        entries = [json.loads(line) for line in (tmp_path / "eval" / home / "transcript.jsonl").read_text().splitlines()]
        asked += len(entries)
        assert all(entry.get("error") is None for entry in entries), home
        semantic = json.loads((tmp_path / "eval" / home / "semantic.json").read_text())
        assert not [w for w in semantic["warnings"] if "fallback" in w or "no usable answer" in w], home
        labels = {s["id"]: s["label"] for s in semantic["segments"]}
        for room in semantic["rooms"]:  # a final room is one label's segments
            assert {labels[i] for i in room["merged_from"]} == {room["label"]}
    assert asked == recorded
