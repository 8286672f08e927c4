"""What a run promises beyond its outputs: stage callbacks, the recipe's headings, the default output
folder, and the input limits raised through their environment variables."""

import json

import pytest
import yaml

from selros_core import SelrosError, default_registry, use_registry
from selros_core.cli import main
from selros_core.limits import parse_yaml
from selros_core.pipeline import Pipeline
from selros_core.recipe import parse_recipe

from core_fixtures import TEST_RECIPE, FixedEnvironment, NearestObjectDetector, registry_with_test_plugins

STAGES = ["segment", "interpret", "observe", "label", "merge"]


class HeadingRecorder(NearestObjectDetector):
    """The nearest-object detector, remembering the headings of every call's views."""

    calls: list[list[float]] = []

    def detect(self, scene, views):
        HeadingRecorder.calls.append([view.heading for view in views])
        return super().detect(scene, views)


@pytest.fixture
def registry():
    with use_registry(registry_with_test_plugins(("detector", "test-headings", HeadingRecorder))) as registry:
        yield registry


def test_on_stage_reports_every_stage_once_in_order(registry):
    stages = []
    result = Pipeline.from_recipe(parse_recipe(yaml.safe_load(TEST_RECIPE))).run(FixedEnvironment().load(),
                                                                                 on_stage=stages.append)
    assert stages == STAGES and list(result.timings) == STAGES
    without_labeler = parse_recipe(yaml.safe_load(TEST_RECIPE) | {"labeler": None, "detector": None})
    stages.clear()
    Pipeline.from_recipe(without_labeler).run(FixedEnvironment().load(), on_stage=stages.append)
    assert stages == STAGES


def test_the_recipe_s_headings_reach_the_detector_for_every_segment(registry):
    recipe = yaml.safe_load(TEST_RECIPE) | {"detector": {"name": "test-headings"}, "viewpoint": {"headings": [45, 225]}}
    HeadingRecorder.calls.clear()
    result = Pipeline.from_recipe(parse_recipe(recipe)).run(FixedEnvironment().load())
    assert len(HeadingRecorder.calls) == len(result.segmentation.rooms) >= 2
    assert all(headings == [45.0, 225.0] for headings in HeadingRecorder.calls)


def test_run_without_out_writes_to_out_slash_the_recipe_name(registry, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "tiny.yaml").write_text(TEST_RECIPE)
    assert main(["run", "tiny.yaml"]) == 0
    semantic = json.loads((tmp_path / "out" / "tiny" / "semantic.json").read_text())
    assert {room["label"] for room in semantic["rooms"]} == {"Bedroom1", "Kitchen1"}


def test_the_file_size_limit_is_set_by_its_variable(registry, tmp_path, monkeypatch, capsys):
    recipe = tmp_path / "tiny.yaml"
    recipe.write_text(TEST_RECIPE)
    size = recipe.stat().st_size
    monkeypatch.setenv("SELROS_MAX_FILE_BYTES", str(size - 1))
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 2
    assert (f"recipe {recipe} has {size:,} bytes, more than the limit of {size - 1:,}; raise it with the "
            "environment variable SELROS_MAX_FILE_BYTES") in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    monkeypatch.setenv("SELROS_MAX_FILE_BYTES", str(size))
    assert main(["run", str(recipe), "--out", str(tmp_path / "out")]) == 0


def test_document_limits_are_set_by_their_variables(monkeypatch):
    deep = "a: " + "[" * 70 + "]" * 70
    with pytest.raises(SelrosError, match="nested too deeply .*limit of 64; raise it with the environment variable "
                                          "SELROS_MAX_NESTING_DEPTH"):
        parse_yaml(deep, "recipe r.yaml")
    monkeypatch.setenv("SELROS_MAX_NESTING_DEPTH", "80")
    value = parse_yaml(deep, "recipe r.yaml")["a"]
    for _ in range(69):
        (value,) = value
    assert value == []
    wide = "[" + ", ".join(["1"] * 50) + "]"
    monkeypatch.setenv("SELROS_MAX_DOCUMENT_VALUES", "40")
    with pytest.raises(SelrosError, match="holds too many values .*limit of 40; raise it with the environment "
                                          "variable SELROS_MAX_DOCUMENT_VALUES"):
        parse_yaml(wide, "recipe r.yaml")
    monkeypatch.setenv("SELROS_MAX_DOCUMENT_VALUES", "60")
    assert parse_yaml(wide, "recipe r.yaml") == [1] * 50


def test_a_pipeline_is_built_from_a_recipe_dict_or_file_as_from_a_recipe(registry, tmp_path):
    (tmp_path / "tiny.yaml").write_text(TEST_RECIPE)
    scene = FixedEnvironment().load()
    results = [Pipeline.from_recipe(recipe).run(scene).improved.room_labels
               for recipe in (parse_recipe(yaml.safe_load(TEST_RECIPE)), yaml.safe_load(TEST_RECIPE),
                              tmp_path / "tiny.yaml", str(tmp_path / "tiny.yaml"))]
    assert all(labels == results[0] for labels in results) and sorted(results[0].values()) == ["Bedroom1", "Kitchen1"]
    with pytest.raises(SelrosError, match="built from a Recipe, a recipe dict or a recipe file path, not int"):
        Pipeline.from_recipe(3)
    with pytest.raises(SelrosError, match="segmenter.params.erosion: unknown key"):
        Pipeline.from_recipe(yaml.safe_load(TEST_RECIPE) | {"segmenter": {"name": "test-components",
                                                                          "params": {"erosion": 6}}})


def test_the_map_pixel_limit_holds_for_maps_built_in_code_and_from_ros_grids(registry, monkeypatch):
    from selros_core.mapio import from_ros_occupancy_grid

    scene = FixedEnvironment().load()
    height, width = scene.map.shape
    monkeypatch.setenv("SELROS_MAX_MAP_PIXELS", str(height * width - 1))
    with pytest.raises(SelrosError, match=f"the map of home fixed has {width}x{height} = {width * height:,} pixels, "
                                          "more than the limit of .*SELROS_MAX_MAP_PIXELS"):
        Pipeline.from_recipe(yaml.safe_load(TEST_RECIPE)).run(scene)
    with pytest.raises(SelrosError, match=f"OccupancyGrid has {width}x{height} = "):
        from_ros_occupancy_grid([0] * (width * height), width, height, 0.05)
    monkeypatch.setenv("SELROS_MAX_MAP_PIXELS", str(height * width))
    assert Pipeline.from_recipe(yaml.safe_load(TEST_RECIPE)).run(scene).improved.rooms


def test_a_plugin_whose_init_takes_no_params_is_one_clear_error(registry):
    from selros_core import Segmenter

    class NoParams(Segmenter):
        def __init__(self):
            super().__init__()

    registry.add("segmenter", "no-params", NoParams)
    with pytest.raises(SelrosError, match=r"segmenter plugin 'no-params' \(.*NoParams\) cannot be built: too many "
                                          r"positional arguments; a plugin's __init__ takes its validated params"):
        registry.create("segmenter", "no-params")


def test_an_empty_map_path_is_named_in_the_recipe(registry):
    with pytest.raises(SelrosError, match=r"input.map.path: the map path is empty; give a map file"):
        parse_recipe({"input": {"map": ""}})
    with pytest.raises(SelrosError, match=r"input.map.path: the map path is empty"):
        parse_recipe({"input": {"map": {"path": "  ", "resolution": 0.05}}})


def test_semantic_json_gives_each_room_its_outline_in_world_metres(registry):
    from selros_core.outputs import semantic_document

    scene = FixedEnvironment().load()
    scene = scene.model_copy(update={  # the map and its objects moved to another origin
        "map": scene.map.model_copy(update={"origin": (10.0, -5.0, 0.0)}),
        "world_objects": [o.model_copy(update={"x": o.x + 10.0, "y": o.y - 5.0}) for o in scene.world_objects]})
    result = Pipeline.from_recipe(yaml.safe_load(TEST_RECIPE)).run(scene)
    rooms = semantic_document(result)["rooms"]
    assert len(rooms) == 2
    for room in rooms:
        (ring,) = room["outline_m"]  # rectangles: one outer ring, no holes
        xs, ys = zip(*ring)
        shoelace = abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]))) / 2
        # pixel centres of the boundary: the ring encloses the room less half a pixel all round
        assert room["area_m2"] * 0.9 < shoelace <= room["area_m2"]
        assert min(xs) >= 10.0 and max(ys) <= -5.0 + scene.map.shape[0] * scene.map.resolution
        rows, cols = scene.map.world_to_pixel(sum(xs) / len(xs), sum(ys) / len(ys))
        assert result.improved.labels[rows, cols] == room["id"]


def test_an_empty_json_document_and_a_nan_bag_stamp_are_refused_clearly():
    from selros_core.limits import parse_json

    with pytest.raises(SelrosError, match="object list o.json is empty; expected a JSON document"):
        parse_json(" \n", "object list o.json")
    pytest.importorskip("selros_ros")
    with pytest.raises(SelrosError, match="environment.params.stamp: Input should be a finite number"):
        default_registry().create("environment", "rosbag", {"bag": "run.mcap", "stamp": float("nan")})
