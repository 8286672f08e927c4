"""Property-based tests: whatever the input, a result or one SelrosError; never an internal error, a hang or
half-written output.

Every example must finish within the deadline (seconds, on a loaded machine). The functions are called in
this process; a few properties go through the command line (``selros_core.cli.main``).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import cv2
import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from selros_core import ROOM_TYPES, OccupancyMap, SelrosError, default_registry
from selros_core.checks import MAX_LABEL_CHARS
from selros_core.cli import main
from selros_core.inputs import read_objects
from selros_core.mapio import load_map, read_label_image
from selros_core.recipe import Recipe, load_recipe, parse_recipe

SETTINGS = settings(max_examples=100, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=12), st.sampled_from(["1e300", "1e-300", "nan", "-inf", "0x10", "~", "", "..",
                                                           "/etc/passwd", "../../x", "Kitchen1\nRoom 002: X"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                      st.dictionaries(st.text(max_size=8), inner, max_size=4)),
                      max_leaves=12)


@contextmanager
def folder():
    """A fresh working folder for one example."""
    with tempfile.TemporaryDirectory() as name:
        yield Path(name)


def result_or_clear_error(call, *args, **kwargs):
    """The call's result, or None when it refused the input with a one-line SelrosError."""
    try:
        return call(*args, **kwargs)
    except SelrosError as error:
        assert str(error) and "\n" not in str(error) and len(str(error)) < 1000, str(error)
        return None


images = st.tuples(st.integers(1, 40), st.integers(1, 40), st.sampled_from([1, 3, 4]),
                   st.sampled_from([np.uint8, np.uint16]), st.integers(0, 2**32 - 1))


def _image(spec) -> np.ndarray:
    height, width, channels, dtype, seed = spec
    rng = np.random.default_rng(seed)
    high = 256 if dtype == np.uint8 else 65536
    image = rng.choice([0, high - 1, high // 2, 205], size=(height, width, channels)).astype(dtype)
    return image[..., 0] if channels == 1 else image


@SETTINGS
@given(images, st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0.05, 1e-4, 10.0])),
       st.sampled_from(["vrf", "voronoi", "morphological", "distance"]))
def test_any_image_map_is_segmented_or_refused(spec, resolution, algorithm):
    with folder() as where:
        path = where / "map.png"
        cv2.imwrite(str(path), _image(spec))
        occupancy = result_or_clear_error(load_map, path, resolution)
        if occupancy is None:
            return
        assert isinstance(occupancy, OccupancyMap) and occupancy.free.any()
        segmenter = default_registry().create("segmenter", algorithm)
        from selros_core.checks import check_labels

        labels = result_or_clear_error(lambda: check_labels(segmenter.segment(occupancy), occupancy.shape, algorithm))
        assert labels is None or (labels.shape == occupancy.shape and labels.max() >= 1)
        read_back = result_or_clear_error(read_label_image, path)
        assert read_back is None or read_back.shape == occupancy.shape


map_yaml_fields = st.fixed_dictionaries({}, optional={
    "image": st.one_of(st.just("map.png"), scalars), "resolution": st.one_of(st.just(0.05), scalars),
    "origin": st.one_of(st.lists(st.one_of(st.floats(allow_nan=True), st.integers(), st.text(max_size=3)),
                                 max_size=4), scalars),
    "negate": scalars, "occupied_thresh": scalars, "free_thresh": scalars, "mode": scalars})


@SETTINGS
@given(st.one_of(map_yaml_fields.map(lambda d: yaml.safe_dump(d, allow_unicode=True)), st.text(max_size=200)))
def test_any_map_yaml_is_read_or_refused(text):
    with folder() as where:
        cv2.imwrite(str(where / "map.png"), np.where(np.arange(400).reshape(20, 20) % 7, 254, 0).astype(np.uint8))
        (where / "m.yaml").write_text(text)
        occupancy = result_or_clear_error(load_map, where / "m.yaml")
        if occupancy is not None:
            assert 1e-4 <= occupancy.resolution <= 10 and all(math.isfinite(v) for v in occupancy.origin)


@SETTINGS
@given(text=st.text(max_size=150))
def test_a_map_yaml_segmented_from_the_command_line_is_all_or_nothing(text):
    with folder() as where:
        cv2.imwrite(str(where / "map.png"), np.pad(np.full((30, 30), 254, np.uint8), 2))
        (where / "m.yaml").write_text("image: map.png\nresolution: 0.05\n" + text)
        status = main(["segment", str(where / "m.yaml"), "--algorithm", "distance", "--out", str(where / "s.png")])
        written = {p.name for p in where.iterdir()} - {"map.png", "m.yaml"}
        assert (status, written) in ((0, {"s.png", "s_preview.png"}), (2, set()))


recipe_stages = st.fixed_dictionaries({}, optional={
    "name": scalars, "description": scalars, "input": values, "segmenter": values, "viewpoint": values,
    "detector": values, "interpreter": values, "labeler": values, "backend": values, "merger": values,
    "fallback_labels": scalars, "extra": values})


@SETTINGS
@given(recipe_stages, st.lists(st.text(max_size=30), max_size=3))
def test_any_recipe_and_set_values_validate_or_are_refused(data, overrides):
    recipe = result_or_clear_error(parse_recipe, data, "recipe", overrides)
    if recipe is not None:
        assert isinstance(recipe, Recipe) and "/" not in recipe.name and recipe.name not in ("", ".", "..")


@SETTINGS
@given(st.binary(max_size=300))
def test_any_recipe_file_is_read_or_refused(content):
    with folder() as where:
        (where / "r.yaml").write_bytes(content)
        result_or_clear_error(load_recipe, where / "r.yaml")


@SETTINGS
@given(st.one_of(values, st.dictionaries(st.one_of(st.text(max_size=4), st.integers(-5, 50).map(str)),
                                         st.one_of(values, st.lists(st.text(max_size=80), max_size=5)), max_size=6)))
def test_any_object_list_is_read_with_clean_labels_or_refused(data):
    with folder() as where:
        (where / "o.json").write_text(json.dumps(data))
        ignored: list[str] = []
        objects = result_or_clear_error(read_objects, where / "o.json", ignored)
        if objects is None:
            return
        for segment, labels in objects.items():
            assert isinstance(segment, int) and segment > 0
            assert all(isinstance(label, str) and label and "\n" not in label and len(label) <= MAX_LABEL_CHARS
                       for label in labels)


@SETTINGS
@given(st.one_of(st.text(max_size=40), st.from_regex(r"generated:-?[0-9]{0,20}", fullmatch=True),
                 st.sampled_from(["generated:99999999999999", "procthor:/dev/zero", "map-folder:/nonexistent",
                                  "selros-release:/etc", "procthor:", ":", "nope:x"])))
def test_any_dataset_spec_lists_homes_or_is_refused(spec):
    from selros_core.evaluate import parse_dataset

    parsed = result_or_clear_error(parse_dataset, spec)
    if parsed is None:
        return
    kind, location = parsed
    reader = result_or_clear_error(default_registry().create, "dataset", kind)
    if reader is not None:
        homes = result_or_clear_error(reader.home_ids, location)
        assert homes is None or (0 < len(homes) <= 100_000)


answer_lines = st.one_of(
    st.text(max_size=120),
    st.builds(lambda n, sep, pad, label, tail: f"Room {n:03d}{sep}{' ' * pad}{label}{' ' * pad}{tail}",
              st.integers(0, 10**12), st.sampled_from([":", " - ", "=", " | ", "->", "**:", ""]),
              st.integers(0, 400), st.sampled_from([*ROOM_TYPES, "Living room 2", "Kitchen1", "", "Bed room"]),
              st.sampled_from(["!", "", " (sofa)", " |", "...", "\t*", "0" * 30])),
    st.builds(lambda pad: "| Room 001 " + " " * pad + "| Kitchen1" + " " * pad + "|", st.integers(0, 600)),
    st.builds(lambda depth: "[" * depth + '{"rooms": [{"room": 1, "label": "Kitchen1"}' , st.integers(0, 3000)),
)


@SETTINGS
@given(st.lists(answer_lines, max_size=30).map("\n".join), st.integers(1, 5))
def test_any_llm_answer_is_parsed_into_pairs(text, room):
    from selros_semantic.answers import parse_environment_answer, parse_room_answer
    from selros_semantic.labeler import check_labels

    pairs = parse_environment_answer(text)
    assert all(isinstance(seg, int) and isinstance(label, str) for seg, label in pairs)
    check = check_labels(pairs, [1, 2, 3])
    assert set(check.labels) <= {1, 2, 3}
    room_type = parse_room_answer(text, room)
    assert room_type is None or (room_type.strip() and "\n" not in room_type and len(room_type) <= MAX_LABEL_CHARS)


@SETTINGS
@given(st.lists(st.text(max_size=40), min_size=1, max_size=6))
def test_any_command_line_ends_in_a_status_not_an_internal_error(argv):
    with folder() as where:
        cwd = os.getcwd()
        os.chdir(where)
        try:
            status = main(["segment", "x.png", "--algorithm", *argv, "--out", "s.png"])
        except SystemExit as exit_:  # argparse refuses a malformed command line with status 2
            status = exit_.code
        finally:
            os.chdir(cwd)
        assert status == 2 and not (where / "s.png").exists()


RUN_OUTPUTS = {"segmentation.png", "segmentation_preview.png", "improved.png", "improved_preview.png",
               "overview.png", "semantic.json", "transcript.jsonl", "recipe.yaml"}


@settings(SETTINGS, max_examples=15)
@given(st.one_of(values, st.dictionaries(st.integers(-2, 4).map(str), st.lists(st.text(max_size=20), max_size=3),
                                         max_size=4)), st.sampled_from(["distance", "morphological"]))
def test_a_run_writes_every_output_or_nothing(objects, segmenter):
    with folder() as where:
        free = np.zeros((40, 80), np.uint8)
        free[2:38, 2:38] = free[2:38, 42:78] = free[18:22, 38:42] = 254
        cv2.imwrite(str(where / "map.png"), free)
        (where / "objects.json").write_text(json.dumps(objects))
        (where / "r.yaml").write_text(yaml.safe_dump({
            "name": "prop", "segmenter": {"name": segmenter}, "detector": None,
            "input": {"map": {"path": str(where / "map.png"), "resolution": 0.05},
                      "objects": str(where / "objects.json")}}))
        status = main(["run", str(where / "r.yaml"), "--out", str(where / "out")])
        assert status in (0, 2)
        written = {p.name for p in (where / "out").iterdir()} if (where / "out").exists() else set()
        assert written == (RUN_OUTPUTS if status == 0 else set())
        assert {p.name for p in where.iterdir()} == {"map.png", "objects.json", "r.yaml", *(["out"] if written else [])}
        if status == 0:
            semantic = json.loads((where / "out" / "semantic.json").read_text())
            assert all("\n" not in o for s in semantic["segments"] for o in s["objects"])
