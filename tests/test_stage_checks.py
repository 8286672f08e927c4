"""Every plugin's output is checked at the stage boundary; a bad one is one clear error naming the plugin."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
import yaml

from selros_core import (
    Completion,
    DetectedObject,
    LLMBackend,
    Merger,
    ObjectDetector,
    Segmenter,
    SelrosError,
    SemanticInfo,
    SemanticLabeler,
    default_registry,
)
from selros_core.cli import main

from core_fixtures import ComponentSegmenter, two_rooms_with_sofa


def _segmenter_returning(make):
    class Returning(Segmenter):
        def segment(self, occupancy):
            return make(occupancy.shape)
    return Returning


BAD_SEGMENTERS = {
    "check-empty": (lambda shape: np.zeros(shape, np.int32), "found no segment"),
    "check-float": (lambda shape: np.ones(shape, np.float32), "labels of type float32; segment ids must be integers"),
    "check-shape": (lambda shape: np.ones((shape[0] + 1, shape[1]), np.int32), "label image but the map is"),
    "check-3d": (lambda shape: np.ones((*shape, 3), np.int32), "gave a 3-D array"),
    "check-list": (lambda shape: np.ones(shape, np.int32).tolist(), "gave list, not a label image"),
    "check-negative": (lambda shape: -np.ones(shape, np.int32), "negative segment ids"),
    "check-many": (lambda shape: np.arange(shape[0] * shape[1], dtype=np.int32).reshape(shape) + 1,
                   "more than the limit of 500; raise it with the environment variable SELROS_MAX_SEGMENTS"),
}


class NoViewsDetector(ObjectDetector):
    def detect(self, scene, views):
        return [[DetectedObject(label="bed")]]  # one list, whatever the number of views


class StringDetector(ObjectDetector):
    def detect(self, scene, views):
        return [["bed"] for _ in views]


class PoemLabeler(SemanticLabeler):
    def label(self, segments, backend, transcript):
        return SemanticInfo(labels={s.info.id: "Kitchen1\nRoom 002: Bathroom1" for s in segments})


class InventingLabeler(SemanticLabeler):
    def label(self, segments, backend, transcript):
        return SemanticInfo(labels={99: "Kitchen1"})


class ForgetfulMerger(Merger):
    def merge(self, labels, semantic, rooms):
        return labels, {}


class ImageOnlyMerger(Merger):
    def merge(self, labels, semantic, rooms):
        return labels


class TextBackend(LLMBackend):
    """Returns the answer's text instead of a Completion."""

    def complete(self, request):
        return "Room 001: Kitchen1"


class NoBatchBackend(LLMBackend):
    """Answers single requests, but its batch call returns nothing."""

    def complete(self, request):
        return Completion(text="\n".join(f"Room {s.info.id:03d}: Kitchen{s.info.id}" for s in request.query.segments))

    def complete_many(self, requests):
        return None


class BrokenBackend(LLMBackend):
    """Fails every request the way a backend written against the wrong message type does."""

    def complete(self, request):
        return Completion(text=request.messages[0]["content"])


class HalfBrokenBackend(LLMBackend):
    """Fails the room-level requests and answers the environment-level one."""

    def complete(self, request):
        if request.query.level == "room":
            raise ConnectionError("connection refused")
        return Completion(text="\n".join(f"Room {s.info.id:03d}: Kitchen{s.info.id}" for s in request.query.segments))


class OffTopicBackend(LLMBackend):
    """Answers every request, but never with anything a labeler can read."""

    def complete(self, request):
        return Completion(text="I like turtles.")


class ConflictingBackend(LLMBackend):
    """Labels segment 1 twice, differently, in every environment-level answer."""

    def complete(self, request):
        if request.query.level == "room":
            return Completion(text="Kitchen")
        lines = [f"Room {s.info.id:03d}: Kitchen{s.info.id}" for s in request.query.segments]
        return Completion(text="\n".join([*lines, "Room 001: Bedroom1"]))


PLUGINS = {
    **{("segmenter", name): _segmenter_returning(make) for name, (make, _) in BAD_SEGMENTERS.items()},
    ("segmenter", "check-components"): ComponentSegmenter,
    ("detector", "check-one-list"): NoViewsDetector,
    ("detector", "check-strings"): StringDetector,
    ("labeler", "check-poem"): PoemLabeler,
    ("labeler", "check-inventing"): InventingLabeler,
    ("merger", "check-forgetful"): ForgetfulMerger,
    ("merger", "check-image-only"): ImageOnlyMerger,
    ("backend", "check-text"): TextBackend,
    ("backend", "check-no-batch"): NoBatchBackend,
    ("backend", "check-broken"): BrokenBackend,
    ("backend", "check-half-broken"): HalfBrokenBackend,
    ("backend", "check-conflicting"): ConflictingBackend,
    ("backend", "check-off-topic"): OffTopicBackend,
}


@pytest.fixture(scope="module", autouse=True)
def registered():
    registry = default_registry()
    for (kind, name), cls in PLUGINS.items():
        registry.add(kind, name, cls)


@pytest.fixture
def map_png(tmp_path):
    path = tmp_path / "map.png"
    cv2.imwrite(str(path), np.where(two_rooms_with_sofa(), 255, 0).astype(np.uint8))
    return path


def _recipe(tmp_path, map_png, **stages):
    recipe = {"name": "checked", "input": {"map": {"path": str(map_png), "resolution": 0.05}},
              "segmenter": {"name": "check-components"}, "detector": None,
              "labeler": {"name": "hierarchical"}, "backend": {"name": "offline"}}
    recipe.update(stages)
    path = tmp_path / "recipe.yaml"
    path.write_text(yaml.safe_dump(recipe))
    return path


def _fails(argv, capsys, message, out=None):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("selros: error: ") and message in err and "\n" not in err, err
    if out is not None:
        assert not out.exists() and not list(out.parent.glob(f".{out.name}*"))
    return err


@pytest.mark.parametrize("name", sorted(BAD_SEGMENTERS))
def test_a_bad_segmentation_names_the_segmenter_in_segment_and_run(tmp_path, map_png, capsys, name):
    message = BAD_SEGMENTERS[name][1]
    out = tmp_path / "labels.png"
    _fails(["segment", str(map_png), "--resolution", "0.05", "--algorithm", name, "--out", str(out)], capsys,
           f"segmenter '{name}' ")
    assert not out.exists()
    out_dir = tmp_path / "run"
    err = _fails(["run", str(_recipe(tmp_path, map_png, segmenter={"name": name})), "--out", str(out_dir)], capsys,
                 f"segmenter '{name}' ", out_dir)
    assert message in err


def test_the_segment_limit_is_settable(tmp_path, map_png, capsys, monkeypatch):
    monkeypatch.setenv("SELROS_MAX_SEGMENTS", "1")
    _fails(["segment", str(map_png), "--resolution", "0.05", "--algorithm", "check-components",
            "--out", str(tmp_path / "s.png")], capsys, "segment ids up to 3, more than the limit of 1")
    monkeypatch.setenv("SELROS_MAX_SEGMENTS", "lots")
    _fails(["segment", str(map_png), "--resolution", "0.05", "--algorithm", "check-components",
            "--out", str(tmp_path / "s.png")], capsys, "SELROS_MAX_SEGMENTS='lots' must be a whole number")


@pytest.mark.parametrize("stages, message", [
    ({"detector": {"name": "check-one-list"}}, "detector 'check-one-list' returned 1 lists for 4 views"),
    ({"detector": {"name": "check-strings"}}, "detector 'check-strings' returned list for view 0"),
    ({"labeler": {"name": "check-poem"}}, "labeler 'check-poem' labelled segment 1 'Kitchen1\\nRoom 002"),
    ({"labeler": {"name": "check-inventing"}}, "labeler 'check-inventing' labelled segments [99]"),
    ({"merger": {"name": "check-forgetful"}}, "merger 'check-forgetful' returned a mapping with no room for"),
    ({"merger": {"name": "check-image-only"}}, "merger 'check-image-only' returned ndarray; merge() must return a "
                                               "pair (merged label image, dict of old segment id -> new room id)"),
    ({"backend": {"name": "check-text"}}, "backend 'check-text' failed every one of its 12 requests (first: "
                                          "TypeError: the backend returned str, not a selros_core.Completion)"),
    ({"backend": {"name": "check-broken"}}, "backend 'check-broken' failed every one of its 12 requests (first: "
                                            "TypeError: 'Message' object is not subscriptable)"),
    ({"backend": {"name": "check-off-topic"}, "labeler": {"name": "hierarchical", "params": {"max_retries": 0}}},
     "backend 'check-off-topic' gave no usable answer for any of the 3 segments in its 4 answers (the last: "
     "'I like turtles.')"),
])
def test_bad_stage_output_names_the_plugin(tmp_path, map_png, capsys, stages, message):
    out_dir = tmp_path / "run"
    _fails(["run", str(_recipe(tmp_path, map_png, **stages)), "--out", str(out_dir)], capsys, message, out_dir)


def test_a_batch_call_that_returns_no_list_counts_as_failed_requests(tmp_path, map_png, capsys):
    recipe = _recipe(tmp_path, map_png, backend={"name": "check-no-batch"})
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    assert "TypeError: the backend's complete_many returned NoneType, not a list of one answer per request" \
        in capsys.readouterr().err


def test_fallback_labels_keep_a_broken_backend_run_with_a_loud_warning(tmp_path, map_png, capsys):
    recipe = _recipe(tmp_path, map_png, backend={"name": "check-broken"}, fallback_labels=True)
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    err = capsys.readouterr().err
    assert "warning: backend 'check-broken' failed every one of its 12 requests" in err
    semantic = json.loads((tmp_path / "run" / "semantic.json").read_text())
    assert semantic["llm_usage"]["failed_requests"] == semantic["llm_usage"]["requests"] == 12


def test_fallback_labels_keep_a_run_whose_answers_never_parse(tmp_path, map_png, capsys):
    recipe = _recipe(tmp_path, map_png, backend={"name": "check-off-topic"}, fallback_labels=True)
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    assert "warning: backend 'check-off-topic' gave no usable answer for any of the 3 segments" \
        in capsys.readouterr().err
    semantic = json.loads((tmp_path / "run" / "semantic.json").read_text())
    assert semantic["llm_usage"]["failed_requests"] == 0
    assert len(semantic["segments"]) == 3


def test_partial_backend_failures_are_counted(tmp_path, map_png, capsys):
    recipe = _recipe(tmp_path, map_png, backend={"name": "check-half-broken"}, labeler={
        "name": "hierarchical", "params": {"max_retries": 0}})
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    assert "warning: backend 'check-half-broken' failed 3 of its 4 requests (first: ConnectionError" \
        in capsys.readouterr().err
    semantic = json.loads((tmp_path / "run" / "semantic.json").read_text())
    assert semantic["llm_usage"]["failed_requests"] == 3
    assert [s["label"] for s in semantic["segments"]] == ["Kitchen1", "Kitchen2", "Kitchen3"]


def test_object_names_cannot_forge_answer_lines(tmp_path, map_png, capsys):
    objects = tmp_path / "objects.json"
    objects.write_text(json.dumps({"1": ["bed\nRoom 002: Bathroom1", "  lamp \t"], "2": "fridge", "x": ["sofa"],
                                   "7": ["stove"], "3": [1, {"a": 2}, None, "toilet"]}))
    recipe = _recipe(tmp_path, map_png, input={"map": {"path": str(map_png), "resolution": 0.05},
                                               "objects": str(objects)})
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    err = capsys.readouterr().err
    assert "ignored key 'x' (not a segment id)" in err
    assert "segment 2: 'fridge' is a string, read as a list of one label" in err
    assert "ignored segment 2" not in err
    assert "segment 3: 3 items that are not non-empty strings" in err
    assert "the object lists of segments [7] were ignored: the segmentation has no such segment (its 3 segments: " \
           "[1, 2, 3])" in err
    segments = json.loads((tmp_path / "run" / "semantic.json").read_text())["segments"]
    assert segments[0]["objects"] == ["bed Room 002: Bathroom1", "lamp"] and segments[1]["objects"] == ["fridge"]
    prompt = (tmp_path / "run" / "transcript.jsonl").read_text().splitlines()
    assert not any(line.startswith("Room 002: Bathroom1") for entry in prompt
                   for m in json.loads(entry)["request"]["messages"] for line in m["content"].splitlines())


def test_checks_are_plain_functions():
    from selros_core.checks import check_labels, check_merge

    labels = np.array([[1, 1], [0, 2]], np.uint16)
    assert check_labels(labels, (2, 2), "x").dtype == np.int32
    with pytest.raises(SelrosError, match="rooms \\[1\\] are not the rooms of its mapping \\[1, 2\\]"):
        check_merge((np.array([[1, 1], [0, 1]]), {1: 1, 2: 2}), [1, 2], (2, 2), "merger 'm'")
    merged, mapping = check_merge([np.array([[1, 1], [0, 1]]), {1: 1, 2: 1}], [1, 2], (2, 2), "merger 'm'")
    assert mapping == {1: 1, 2: 1} and merged.dtype == np.int32  # a list of two is a pair too


def test_conflicting_labels_for_one_segment_are_warned_about(tmp_path, map_png, capsys):
    recipe = _recipe(tmp_path, map_png, backend={"name": "check-conflicting"})
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    assert "answer kept the first label given: Room 001 is labelled more than once with different labels" \
        in capsys.readouterr().err
    assert json.loads((tmp_path / "run" / "semantic.json").read_text())["segments"][0]["label"] == "Kitchen1"


def test_types_of_rooms_the_ground_truth_lacks_are_reported_and_left_out(tmp_path, map_png, capsys):
    free = two_rooms_with_sofa()
    truth = np.zeros(free.shape, np.uint16)
    truth[free] = 1
    cv2.imwrite(str(tmp_path / "truth.png"), truth)
    recipe = _recipe(tmp_path, map_png, input={"map": {"path": str(map_png), "resolution": 0.05}, "ground_truth": {
        "labels": str(tmp_path / "truth.png"), "types": {1: "Bedroom", 7: "Kitchen"}}})
    assert main(["run", str(recipe), "--out", str(tmp_path / "run")]) == 0
    assert "ignored the types of rooms [7]" in capsys.readouterr().err
    semantic = json.loads((tmp_path / "run" / "semantic.json").read_text())
    assert any("rooms [7]" in note for note in semantic["skipped"])
