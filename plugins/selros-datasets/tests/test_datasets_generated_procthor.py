"""The generated and procthor dataset readers (through selros-environments), on data written by the tests."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import numpy as np
import pytest

from selros_core import ROOM_TYPES, SelrosError, default_registry

pytest.importorskip("selros_environments.simulator")


def test_generated_ids_are_padded_seeds_and_homes_are_deterministic():
    reader = default_registry().create("dataset", "generated", {"seed": 7, "rooms": 3})
    ids = reader.home_ids("5")
    assert ids == ["07", "08", "09", "10", "11"]
    first, again = reader.load("5", "08"), reader.load("5", "08")
    assert first.id == "08"
    assert np.array_equal(first.map.cells, again.map.cells)
    assert np.array_equal(first.ground_truth.labels, again.ground_truth.labels)
    assert len(first.ground_truth.types) == 3 and set(first.ground_truth.types.values()) <= set(ROOM_TYPES)
    other = reader.load("5", "09")
    assert not (first.map.shape == other.map.shape and np.array_equal(first.map.cells, other.map.cells))


@pytest.mark.parametrize("location", ["0", "-3", "ten", "2.5", ""])
def test_generated_count_must_be_a_positive_whole_number(location):
    reader = default_registry().create("dataset", "generated", {})
    with pytest.raises(SelrosError, match="generated:COUNT"):
        reader.home_ids(location)


def test_generated_home_outside_the_count_is_refused():
    reader = default_registry().create("dataset", "generated", {})
    with pytest.raises(SelrosError, match="not one of generated:3"):
        reader.load("3", "3")


def _point(x: float, z: float, y: float = 0.0) -> dict:
    return {"x": x, "y": y, "z": z}


def tiny_house(kitchen_width: float) -> dict:
    """Two rooms side by side (kitchen, bedroom), walls around each, one door, a fridge and a bed."""
    rooms = [("room|1", "Kitchen", 0.0, kitchen_width), ("room|2", "Bedroom", kitchen_width, kitchen_width + 3.0)]
    walls = []
    for room_id, _, x0, x1 in rooms:
        corners = [(x0, 0.0), (x1, 0.0), (x1, 3.0), (x0, 3.0)]
        for index, (a, b) in enumerate(zip(corners, corners[1:] + corners[:1])):
            walls.append({"id": f"wall|{room_id}|{index}", "roomId": room_id,
                          "polygon": [_point(*a), _point(*b), _point(*b, 2.5), _point(*a, 2.5)]})
    door_wall = "wall|room|1|1"  # the kitchen's east wall, from (w, 0) to (w, 3)
    return {
        "rooms": [{"id": rid, "roomType": kind, "floorPolygon": [_point(x0, 0), _point(x1, 0), _point(x1, 3),
                                                                  _point(x0, 3)]}
                  for rid, kind, x0, x1 in rooms],
        "walls": walls,
        "doors": [{"id": "door|1", "wall0": door_wall, "wall1": "wall|room|2|3",
                   "holePolygon": [{"x": 1.0, "y": 0.0, "z": 0}, {"x": 2.0, "y": 2.0, "z": 0}]}],
        "objects": [{"id": "Fridge|1", "assetId": "Fridge_1", "position": _point(0.5, 0.5, 0.9)},
                    {"id": "Bed|1", "assetId": "Bed_1", "position": _point(kitchen_width + 1.5, 1.5, 0.3)}],
    }


def write_assets(path: Path) -> Path:
    path.write_text(json.dumps({
        "Fridge": [{"assetId": "Fridge_1", "objectType": "Fridge", "boundingBox": {"x": 0.7, "y": 1.8, "z": 0.7}}],
        "Bed": [{"assetId": "Bed_1", "objectType": "Bed", "boundingBox": {"x": 1.6, "y": 0.6, "z": 2.0}}],
    }))
    return path


@pytest.fixture
def procthor_reader(tmp_path):
    return default_registry().create("dataset", "procthor", {"asset_database": str(write_assets(tmp_path / "a.json"))})


def test_procthor_jsonl_gz_and_json_files_in_a_folder(tmp_path, procthor_reader):
    data = tmp_path / "houses"
    data.mkdir()
    with gzip.open(data / "split.jsonl.gz", "wt") as handle:
        for width in (3.0, 4.0):
            handle.write(json.dumps(tiny_house(width)) + "\n")
    (data / "single.json").write_text(json.dumps(tiny_house(5.0)))
    (data / "notes.txt").write_text("not a house")
    ids = procthor_reader.home_ids(str(data))
    assert ids == ["single", "split-0", "split-1"]
    narrow, wide = procthor_reader.load(str(data), "split-0"), procthor_reader.load(str(data), "single")
    assert narrow.id == "split-0"
    assert sorted(narrow.ground_truth.types.values()) == ["Bedroom", "Kitchen"]
    kitchen = next(room for room, kind in narrow.ground_truth.types.items() if kind == "Kitchen")
    area = lambda scene, room: (scene.ground_truth.labels == room).sum() * scene.map.resolution ** 2
    kitchen_wide = next(room for room, kind in wide.ground_truth.types.items() if kind == "Kitchen")
    assert area(wide, kitchen_wide) > area(narrow, kitchen) * 1.5
    assert {o.type for o in narrow.world_objects} == {"Fridge", "Bed"}
    assert procthor_reader.home_ids(str(data / "split.jsonl.gz")) == ["split-0", "split-1"]


def test_procthor_bad_locations(tmp_path, procthor_reader):
    with pytest.raises(SelrosError, match="does not exist"):
        procthor_reader.home_ids(str(tmp_path / "nowhere.jsonl"))
    (tmp_path / "empty").mkdir()
    with pytest.raises(SelrosError, match="holds no .json"):
        procthor_reader.home_ids(str(tmp_path / "empty"))
    (tmp_path / "bad.jsonl").write_text(json.dumps(tiny_house(3.0)) + "\n{not json\n[1, 2]\n"
                                        + json.dumps(tiny_house(4.0)) + "\n")
    bad = str(tmp_path / "bad.jsonl")
    assert procthor_reader.home_ids(bad) == ["bad-0", "bad-1", "bad-2", "bad-3"]  # a corrupt line keeps its id
    with pytest.raises(SelrosError, match="line 2 is not valid JSON"):
        procthor_reader.load(bad, "bad-1")
    with pytest.raises(SelrosError, match="house 'bad-2' is a list, not a ProcTHOR house object"):
        procthor_reader.load(bad, "bad-2")
    assert procthor_reader.load(bad, "bad-3").ground_truth is not None  # the houses after it are still read
    (tmp_path / "good.jsonl").write_text(json.dumps(tiny_house(3.0)) + "\n")
    with pytest.raises(SelrosError, match="is not in"):
        procthor_reader.load(str(tmp_path / "good.jsonl"), "good-4")


PROCTHOR = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "procthor"


@pytest.mark.skipif(not (PROCTHOR / "tiny-val.jsonl.gz").is_file(), reason="the shared ProcTHOR houses are absent")
def test_procthor_shared_houses_are_listed():
    reader = default_registry().create("dataset", "procthor", {})
    ids = reader.home_ids(str(PROCTHOR))
    assert len(ids) == 40 and ids[0] == "tiny-train-0" and ids[-1] == "tiny-val-19"
