import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from selros_core import SelrosError
from selros_core.cli import main
from selros_core.inputs import load_scene
from selros_core.interfaces import Segmenter
from selros_core.outputs import write_outputs
from selros_core.pipeline import Pipeline
from selros_core.recipe import parse_recipe

from core_fixtures import TEST_RECIPE, two_rooms_with_sofa

import yaml


def test_pipeline_merges_the_split_room_and_scores_it(test_plugins):
    recipe = parse_recipe(yaml.safe_load(TEST_RECIPE))
    pipeline = Pipeline.from_recipe(recipe)
    result = pipeline.run(load_scene(recipe.input))
    assert len(result.segmentation.rooms) == 3
    assert len(result.improved.rooms) == 2
    assert sorted(result.improved.room_labels.values()) == ["Bedroom1", "Kitchen1"]
    assert result.metrics["improved"]["iou"] > result.metrics["input"]["iou"]
    assert result.metrics["accuracy"] == 1.0
    for seg, viewpoint in result.viewpoints.items():
        assert result.segmentation.labels[viewpoint.row, viewpoint.col] == seg


def test_run_writes_every_output(tmp_path, test_plugins, capsys):
    recipe_path = tmp_path / "tiny.yaml"
    recipe_path.write_text(TEST_RECIPE)
    out = tmp_path / "out"
    assert main(["run", str(recipe_path), "--out", str(out)]) == 0
    for name in ("segmentation.png", "improved.png", "semantic.json", "overview.png", "transcript.jsonl",
                 "metrics.json", "segmentation_preview.png", "recipe.yaml"):
        assert (out / name).exists(), name
    improved = cv2.imread(str(out / "improved.png"), cv2.IMREAD_UNCHANGED)
    assert improved.dtype == np.uint16 and improved.max() == 2
    semantic = json.loads((out / "semantic.json").read_text())
    bedroom = next(room for room in semantic["rooms"] if room["label"] == "Bedroom1")
    assert bedroom["type"] == "Bedroom" and len(bedroom["merged_from"]) == 2 and "Bed" in bedroom["objects"]
    assert {"id", "area_m2", "length_m", "width_m", "adjacent", "viewpoint"} <= bedroom.keys()
    metrics = json.loads((out / "metrics.json").read_text())
    assert 0 <= metrics["iou"] <= 1 and metrics["accuracy"] == 1.0
    assert len((out / "transcript.jsonl").read_text().splitlines()) == 1
    assert "2 rooms" in capsys.readouterr().out


def test_set_override_reaches_the_plugin(tmp_path, test_plugins):
    recipe_path = tmp_path / "tiny.yaml"
    recipe_path.write_text(TEST_RECIPE)
    out = tmp_path / "out"
    assert main(["run", str(recipe_path), "--out", str(out), "--set", "labeler=null"]) == 0
    semantic = json.loads((out / "semantic.json").read_text())
    assert len(semantic["rooms"]) == 3  # no labeler: nothing merged


@pytest.mark.parametrize("recipe_text, message", [
    (TEST_RECIPE.replace("test-components", "test-componnets"), "known segmenter plugins: "),
    (TEST_RECIPE.replace("erosion_px: 6", "erosion: 6"), "segmenter.params.erosion: unknown key"),
    (TEST_RECIPE + "colour: red\n", "colour: unknown key"),
])
def test_bad_recipes_exit_2_with_one_clear_line(tmp_path, test_plugins, capsys, recipe_text, message):
    recipe_path = tmp_path / "bad.yaml"
    recipe_path.write_text(recipe_text)
    out = tmp_path / "out"
    assert main(["run", str(recipe_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.count("\n") == 1
    assert not out.exists()


def test_unwritable_output_fails_before_running(tmp_path, test_plugins, capsys):
    recipe_path = tmp_path / "tiny.yaml"
    recipe_path.write_text(TEST_RECIPE)
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["run", str(recipe_path), "--out", str(blocker / "out")]) == 2
    assert "cannot be created" in capsys.readouterr().err


def test_failed_write_leaves_nothing_half_written(tmp_path, test_plugins):
    recipe = parse_recipe(yaml.safe_load(TEST_RECIPE))
    result = Pipeline.from_recipe(recipe).run(load_scene(recipe.input))
    result.metrics = {"not serialisable": object()}
    out = tmp_path / "out"
    with pytest.raises(TypeError):
        write_outputs(result, out)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def _write_map(tmp_path):
    path = tmp_path / "map.png"
    cv2.imwrite(str(path), np.where(two_rooms_with_sofa(), 255, 0).astype(np.uint8))
    return path


def test_segment_command(tmp_path, test_plugins, capsys):
    out = tmp_path / "labels.png"
    assert main(["segment", str(_write_map(tmp_path)), "--algorithm", "test-components", "--resolution", "0.05",
                 "--set", "erosion_px=6", "--out", str(out)]) == 0
    labels = cv2.imread(str(out), cv2.IMREAD_UNCHANGED)
    assert labels.dtype == np.uint16 and labels.max() == 3
    assert (tmp_path / "labels_preview.png").exists()


@pytest.mark.parametrize("args, message", [
    (["--algorithm", "nope", "--resolution", "0.05"], "unknown segmenter plugin 'nope'"),
    (["--algorithm", "test-components"], "without a resolution"),
    (["--algorithm", "test-components", "--resolution", "0"], "positive number"),
])
def test_segment_bad_input(tmp_path, test_plugins, capsys, args, message):
    out = tmp_path / "labels.png"
    assert main(["segment", str(_write_map(tmp_path)), *args, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_segment_refuses_to_overwrite_its_map_or_write_to_a_directory(tmp_path, test_plugins, capsys):
    map_path = _write_map(tmp_path)
    before = map_path.read_bytes()
    (tmp_path / "folder.png").mkdir()
    for out, message in ((map_path, "would overwrite the input map"), (tmp_path / "folder.png", "is a directory")):
        assert main(["segment", str(map_path), "--algorithm", "test-components", "--resolution", "0.05",
                     "--out", str(out)]) == 2
        assert message in capsys.readouterr().err
    assert map_path.read_bytes() == before


def test_segment_missing_map(tmp_path, test_plugins, capsys):
    assert main(["segment", str(tmp_path / "none.png"), "--algorithm", "test-components", "--resolution", "0.05",
                 "--out", str(tmp_path / "o.png")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_metrics_command_json(tmp_path, capsys):
    gt = np.zeros((20, 20), np.uint16)
    gt[:, :10], gt[:, 10:] = 1, 2
    pred = np.zeros((20, 20), np.uint16)
    pred[:, :15], pred[:, 15:] = 1, 2
    cv2.imwrite(str(tmp_path / "gt.png"), gt)
    cv2.imwrite(str(tmp_path / "pred.png"), pred)
    assert main(["metrics", str(tmp_path / "gt.png"), str(tmp_path / "pred.png"), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    # room 1: best IoU 200/300; room 2: max(100/200, 100/200) = 0.5
    assert result["iou"] == pytest.approx((2 / 3 + 0.5) / 2)
    cv2.imwrite(str(tmp_path / "small.png"), gt[:10])
    assert main(["metrics", str(tmp_path / "gt.png"), str(tmp_path / "small.png")]) == 2
    assert "same size" in capsys.readouterr().err


def test_plugins_command_lists_kinds_with_distribution(test_plugins, capsys):
    assert main(["plugins", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert {"name": "room-info", "distribution": "selros-core"}.items() <= listing["plugins"]["interpreter"][0].items()
    assert any(entry["name"] == "test-components" for entry in listing["plugins"]["segmenter"])


def test_segments_a_labeler_skips_are_kept_with_a_warning(test_plugins):
    from selros_core import SemanticInfo, SemanticLabeler

    class ForgetfulLabeler(SemanticLabeler):
        def label(self, segments, backend, transcript):
            return SemanticInfo(labels={segments[0].info.id: "Bedroom1"})

    recipe = parse_recipe(yaml.safe_load(TEST_RECIPE))
    pipeline = Pipeline.from_recipe(recipe)
    pipeline.labeler = ForgetfulLabeler()
    result = pipeline.run(load_scene(recipe.input))
    assert len(result.semantic.labels) == 3
    assert sum(label.startswith("Unlabelled") for label in result.semantic.labels.values()) == 2
    assert len(result.improved.rooms) == 3 and result.semantic.warnings


def test_accuracy_leaves_out_segments_of_untyped_rooms():
    from selros_core.metrics import semantic_accuracy

    gt = np.zeros((4, 6), np.int32)
    gt[:, :3], gt[:, 3:] = 1, 2
    pred = gt.copy()
    result = semantic_accuracy(gt, {1: "Kitchen"}, pred, {1: "kitchen2", 2: "Bedroom1"})
    assert (result["correct"], result["judged"]) == (1, 1)
    assert result["per_segment"][1] == {"predicted": "Kitchen", "true": "Kitchen", "correct": True}


def test_observation_counts_views_per_label_and_keeps_best_score():
    from selros_core import DetectedObject
    from selros_core.pipeline import Observation

    observation = Observation.from_detections([
        [DetectedObject(label="Bed", score=0.4), DetectedObject(label="Bed", score=0.9)],
        [DetectedObject(label="Bed", score=0.5), DetectedObject(label="Lamp", score=0.3)],
        [],
    ])
    assert observation.objects == ["Bed", "Lamp"]
    assert observation.sightings == {"Bed": 2, "Lamp": 1}
    assert observation.best_score == {"Bed": 0.9, "Lamp": 0.3}


def test_metrics_do_not_depend_on_how_ids_are_numbered():
    from selros_core.metrics import segmentation_metrics

    gt = np.zeros((20, 20), np.int32)
    gt[:, :10], gt[:, 10:] = 1, 2
    pred = np.zeros((20, 20), np.int32)
    pred[:, :15], pred[:, 15:] = 1, 2
    small = segmentation_metrics(gt, pred)
    big = segmentation_metrics(gt * 30000, np.where(pred == 2, 65000, pred))
    assert small == big
    with pytest.raises(SelrosError, match="no ground-truth room pixel lies inside the evaluation mask"):
        segmentation_metrics(gt, pred, mask=np.zeros(gt.shape, bool))


@pytest.mark.parametrize("assign", ["location", "viewpoint"])
def test_located_detections_count_for_the_segment_they_stand_in(tmp_path, test_plugins, assign):
    recipe = parse_recipe(yaml.safe_load(TEST_RECIPE))
    overrides = {"detector": {"name": "test-nearest", "params": {"located": True}}, "viewpoint": {"assign": assign}}
    recipe = parse_recipe(recipe.model_dump() | overrides)
    result = Pipeline.from_recipe(recipe).run(load_scene(recipe.input))
    labels = result.segmentation.labels
    bed_segment = int(labels[result.scene.map.world_to_pixel(4.0, 2.5)])
    behind_sofa = int(labels[result.scene.map.world_to_pixel(1.5, 2.5)])
    assert bed_segment and behind_sofa and bed_segment != behind_sofa
    seen_behind_sofa = result.observations[behind_sofa]
    if assign == "location":
        # the bed is seen from behind the sofa, but it stands in the other piece of the room
        assert seen_behind_sofa.objects == []
        assert seen_behind_sofa.seen_elsewhere == {bed_segment: {"Bed": 4}}
        assert result.observations[bed_segment].sightings["Bed"] == 8  # four views from each piece
        assert all("Ghost" not in o.objects for o in result.observations.values())  # off the map: nowhere
        written = json.loads((write_outputs(result, tmp_path / "out") / "semantic.json").read_text())
        entry = next(e for e in written["segments"] if e["id"] == behind_sofa)
        assert entry["objects"] == [] and entry["seen_elsewhere"] == {str(bed_segment): {"Bed": 4}}
    else:
        assert seen_behind_sofa.objects == ["Bed", "Ghost"]
        assert seen_behind_sofa.seen_elsewhere == {}


def test_nearest_segment_reaches_over_furniture_but_not_beyond_the_limit():
    from selros_core.viewpoints import nearest_segment

    labels = np.zeros((5, 12), np.int32)
    labels[:, :3], labels[:, 9:] = 1, 2
    owner = nearest_segment(labels, max_distance_px=2)
    assert owner[2].tolist() == [1, 1, 1, 1, 1, 0, 0, 2, 2, 2, 2, 2]
    assert nearest_segment(np.zeros((3, 3), np.int32), 5).max() == 0


def _two_room_recipe(tmp_path, types: dict, labeler: dict | None) -> Path:
    free = np.zeros((60, 100), bool)
    free[5:55, 5:45] = free[5:55, 55:95] = free[28:32, 45:55] = True
    cv2.imwrite(str(tmp_path / "map.png"), np.where(free, 255, 0).astype(np.uint8))
    truth = np.zeros(free.shape, np.uint16)
    truth[:, :50], truth[:, 50:] = 1, 2
    cv2.imwrite(str(tmp_path / "truth.png"), np.where(free, truth, 0).astype(np.uint16))
    recipe = tmp_path / "r.yaml"
    recipe.write_text(yaml.safe_dump({
        "name": "untyped", "input": {"map": {"path": str(tmp_path / "map.png"), "resolution": 0.05},
                                     "ground_truth": {"labels": str(tmp_path / "truth.png"), "min_pixels": 10,
                                                      "types": types}},
        "segmenter": {"name": "test-components", "params": {"erosion_px": 3}}, "detector": None,
        "labeler": labeler, "backend": {"name": "test-echo"}}))
    return recipe


def test_ground_truth_without_room_types_leaves_accuracy_unjudged(tmp_path, test_plugins, capsys):
    recipe = _two_room_recipe(tmp_path, {}, {"name": "test-oneshot"})
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 0
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["accuracy"] is None and metrics["accuracy_improved"] is None and metrics["iou"] > 0.9
    assert metrics["semantic"]["input"]["accuracy"] is None and metrics["semantic"]["input"]["judged"] == 0
    assert "accuracy not judged (no segment lies mostly in a typed ground-truth room)" in capsys.readouterr().out


def test_without_a_labeler_accuracy_is_not_judged_even_with_typed_rooms(tmp_path, test_plugins, capsys):
    recipe = _two_room_recipe(tmp_path, {1: "Kitchen", 2: "Bedroom"}, None)
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 0
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["accuracy"] is None and metrics["accuracy_improved"] is None
    assert metrics["semantic"]["input"]["judged"] == 0  # the segments are only numbered: nothing to judge
    assert "accuracy not judged (no labeler named the rooms)" in capsys.readouterr().out


def test_a_plugin_that_raises_is_named_in_the_internal_error(tmp_path, test_plugins, capsys):
    class Raising(Segmenter):
        def segment(self, occupancy):
            raise ValueError("boom inside plugin")

    test_plugins.add("segmenter", "test-raising", Raising)
    recipe = tmp_path / "r.yaml"
    recipe.write_text(TEST_RECIPE.replace("test-components, params: {erosion_px: 6}", "test-raising"))
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 1
    assert ("selros: internal error in segmenter 'test-raising': ValueError: boom inside plugin"
            in capsys.readouterr().err)
    assert not (tmp_path / "out").exists()


def test_a_labeler_without_detector_or_object_lists_is_warned_that_it_names_from_geometry(tmp_path, test_plugins,
                                                                                           capsys):
    recipe = _two_room_recipe(tmp_path, {}, {"name": "test-oneshot"})  # detector: null, no input.objects
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 0
    assert ("warning: there is no detector and the input has no object lists, so the rooms are named from their "
            "geometry alone" in capsys.readouterr().err)
    semantic = json.loads((tmp_path / "out" / "semantic.json").read_text())
    assert any("no detector" in warning for warning in semantic["warnings"])
