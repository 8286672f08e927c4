"""Hostile and broken input: one sentence on stderr, exit status 2, nothing written, no hang.

Each case runs the command line in this process (``selros_core.cli.main``).
"""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from selros_core.cli import main

from core_fixtures import two_rooms_with_sofa

SEGMENTERS = ("vrf", "voronoi", "morphological", "distance")
ALIAS_BOMB = "bomb0: &b0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"bomb{i}: &b{i} [{', '.join([f'*b{i - 1}'] * 9)}]\n" for i in range(1, 9))


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A working folder holding map.png (the two-room test map); the command runs inside it."""
    monkeypatch.chdir(tmp_path)
    cv2.imwrite("map.png", np.where(two_rooms_with_sofa(), 255, 0).astype(np.uint8))
    return tmp_path


def refused(argv: list[str], capsys, message: str, folder: Path | None = None) -> str:
    """Run the command; it must exit 2 with one line naming the problem and leave the folder as it was."""
    before = sorted(p.name for p in folder.iterdir()) if folder else None
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("selros: error: ") and "\n" not in err and len(err) < 600, err
    assert message in err, err
    if folder is not None:
        assert sorted(p.name for p in folder.iterdir()) == before, "the command wrote files"
    return err


def write_recipe(file: str = "r.yaml", **fields) -> str:
    recipe = {"input": {"map": {"path": "map.png", "resolution": 0.05}}, "detector": None, **fields}
    Path(file).write_text(yaml.safe_dump(recipe))
    return file


@pytest.mark.parametrize("segmenter", SEGMENTERS)
@pytest.mark.parametrize("resolution", ["1e300", "1e-300", "nan", "inf", "0", "-0.05"])
def test_impossible_resolutions(folder, capsys, segmenter, resolution):
    refused(["segment", "map.png", "--resolution", resolution, "--algorithm", segmenter, "--out", "s.png"], capsys,
            "resolution must be a positive number of metres per pixel from 0.0001 to 10.0", folder)


@pytest.mark.parametrize("body, message", [
    ("image: map.png\nresolution: 1e300\n", "resolution must be a positive number"),
    ("image: map.png\nresolution: 1e-300\n", "resolution must be a positive number"),
    ("image: map.png\nresolution: fine\n", "resolution must be a positive number of metres per pixel, got 'fine'"),
    ("image: map.png\nresoltion: 0.05\n", "has no resolution key (is 'resoltion' a misspelling?); a map_server YAML "
                                          "needs keys image, resolution"),
    ("image: map.png\n", "has no resolution key; a map_server YAML needs keys image, resolution"),
    ("image: map.png\nresolution: 0.05\noccupied_thresh: high\n", "occupied_thresh must be an occupancy probability"),
    ("image: map.png\nresolution: 0.05\nfree_thresh: -1\n", "free_thresh must be an occupancy probability"),
    ("image: map.png\nresolution: 0.05\noccupied_thresh: 0.1\nfree_thresh: 0.9\n",
     "free_thresh (0.9) must be below occupied_thresh (0.1)"),
    ("image: map.png\nresolution: 0.05\norigin: [a, 0, 0]\n", "origin must be a list of three finite numbers"),
    ("image: map.png\nresolution: 0.05\norigin: [.nan, 0, 0]\n", "origin must be a list of three finite numbers"),
    ("image: map.png\nresolution: 0.05\norigin: [1, 2]\n", "origin must be a list of three finite numbers"),
    ("image: map.png\nresolution: 0.05\nnegate: 'false'\n", "negate must be 0 or 1 (or false / true), got 'false'"),
    ("image: map.png\nresolution: 0.05\nnegate: 2\n", "negate must be 0 or 1"),
    ("image: 5\nresolution: 0.05\n", "image must be the file name of the map image, got 5"),
    ("image: null\nresolution: 0.05\n", "image must be the file name of the map image, got None"),
    ("image: [map.png]\nresolution: 0.05\n", "image must be the file name of the map image"),
    ("image: missing.png\nresolution: 0.05\n", "its image missing.png does not exist (image paths are read beside "
                                                "the YAML)"),
    ("[1, 2, 3]\n", "is not a map_server YAML"),
    ("image: map.png\nresolution: 0.05\n" + ALIAS_BOMB + "origin: *b8\n", "holds too many values"),
    ("image: map.png\nresolution: 0.05\norigin: " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    ("image: map.png\nresolution: !!python/object/apply:os.getcwd []\n", "is not valid YAML"),
])
def test_broken_map_yaml(folder, capsys, body, message):
    Path("m.yaml").write_text(body)
    refused(["segment", "m.yaml", "--algorithm", "vrf", "--out", "s.png"], capsys, message, folder)


def test_map_yaml_numbers_in_exponent_form_are_numbers(folder, capsys):
    Path("m.yaml").write_text("image: map.png\nresolution: 5e-2\norigin: [-1e1, 0, 0]\nnegate: false\n")
    assert main(["segment", "m.yaml", "--algorithm", "vrf", "--out", "s.png"]) == 0
    assert Path("s.png").is_file() and "segments -> s.png" in capsys.readouterr().out


def _special(kind: str) -> str:
    if kind == "fifo":
        os.mkfifo("special")
    elif kind == "directory":
        os.mkdir("special")
    elif kind == "loop":
        os.symlink("special", "special")
    elif kind == "dangling":
        os.symlink("nowhere.png", "special")
    elif kind == "device":
        return "/dev/zero"
    elif kind == "huge header":
        png = bytearray(Path("map.png").read_bytes())
        png[16:24] = (32000).to_bytes(4, "big") * 2  # a 32000 x 32000 image, by its header
        Path("special").write_bytes(bytes(png))
    elif kind == "not an image":
        Path("special").write_bytes(b"GIF89a" + bytes(100))
    elif kind == "non-UTF-8":
        Path("special").write_bytes(b"name: \xff\xfe\n")
    elif kind == "deep JSON":
        Path("special").write_text("[" * 50000 + "]" * 50000)
    elif kind == "NaN JSON":
        Path("special").write_text('{"1": [NaN]}')
    return "special"


FILE_PROBLEMS = {
    "fifo": "is not a regular file (a pipe, device or socket)",
    "device": "is not a regular file (a pipe, device or socket)",
    "directory": "is a directory; expected a file",
    "loop": "Too many levels of symbolic links",
    "dangling": "is a symbolic link to a file that does not exist",
}


@pytest.mark.parametrize("kind", [*FILE_PROBLEMS, "huge header", "not an image"])
def test_unreadable_maps(folder, capsys, kind):
    message = {"huge header": "has 32000x32000 = 1,024,000,000 pixels, more than the limit of 40,000,000; raise "
                              "it with the environment variable SELROS_MAX_MAP_PIXELS",
               "not an image": "is not a readable image"}.get(kind) or FILE_PROBLEMS[kind]
    path = _special(kind)
    refused(["segment", path, "--resolution", "0.05", "--algorithm", "vrf", "--out", "s.png"], capsys, message, folder)


def test_a_truncated_image_is_one_line_on_stderr_without_opencvs_own(folder, capfd):
    cv2.imwrite("whole.pgm", np.full((300, 300), 255, np.uint8))
    Path("cut.pgm").write_bytes(Path("whole.pgm").read_bytes()[:300])
    assert main(["segment", "cut.pgm", "--resolution", "0.05", "--algorithm", "vrf", "--out", "s.png"]) == 2
    err = capfd.readouterr().err.strip()
    assert err.startswith("selros: error: cut.pgm is not a readable image") and "\n" not in err, err


def test_a_detector_that_sees_nothing_anywhere_is_warned_about(folder, capsys):
    assert main(["run", write_recipe(detector={"name": "visibility"}), "--out", "out"]) == 0
    err = capsys.readouterr().err
    assert "warning: detector 'visibility' saw no object from any of the 3 viewpoints; the rooms are named from " \
           "their geometry alone" in err, err
    assert main(["run", write_recipe(detector=None), "--out", "out"]) == 0
    assert "saw no object" not in capsys.readouterr().err


@pytest.mark.parametrize("kind", [*FILE_PROBLEMS, "deep JSON", "NaN JSON", "non-UTF-8"])
def test_unreadable_object_lists(folder, capsys, kind):
    message = {"deep JSON": "nested too deeply", "NaN JSON": "NaN is not a JSON number",
               "non-UTF-8": "is not UTF-8 text"}.get(kind) or FILE_PROBLEMS[kind]
    recipe = write_recipe(input={"map": {"path": "map.png", "resolution": 0.05}, "objects": _special(kind)})
    refused(["run", recipe, "--out", "out"], capsys, message, folder)


@pytest.mark.parametrize("kind", ["fifo", "directory", "loop", "non-UTF-8"])
def test_unreadable_recipes(folder, capsys, kind):
    message = {"non-UTF-8": "is not UTF-8 text"}.get(kind) or FILE_PROBLEMS[kind]
    refused(["run", _special(kind)], capsys, message, folder)


@pytest.mark.parametrize("name", ["../../escape", "/tmp/selros-absolute", "", ".", "..", "a/b", "a\\b", "-rf", "x\ny"])
def test_a_recipe_name_cannot_lead_outside_the_output_folder(folder, capsys, name):
    refused(["run", write_recipe(name=name)], capsys, "cannot name an output folder", folder)
    assert not Path("/tmp/selros-absolute").exists()


@pytest.mark.parametrize("fields, message", [
    ({"labeler": None, "backend": {"name": "offline", "params": yaml.safe_load(ALIAS_BOMB)}}, "holds too many values"),
    ({"viewpoint": {"headings": []}}, "viewpoint.headings: List should have at least 1 item"),
    ({"viewpoint": {"headings": [float("nan")]}}, "headings must be finite numbers"),
    ({"input": {"map": {"path": "map.png", "resolution": 0.05},
                "ground_truth": {"labels": "map.png", "types": {1: "Garage"}}}},
     "room 1 has the type 'Garage'; room types are Kitchen, LivingRoom, Bedroom, Bathroom"),
])
def test_bad_recipes(folder, capsys, fields, message):
    refused(["run", write_recipe(**fields), "--out", "out"], capsys, message, folder)


@pytest.mark.parametrize("override, message", [
    ("segmenter.params=" + "[" * 3000, "is nested too deeply"),
    ("backend.params.x=&a [*a, *a]", "nested too deeply"),
    ("noequals", "is not of the form dotted.key=value"),
    ("input.map.x=1", "input.map.x: unknown key"),
])
def test_bad_set_values(folder, capsys, override, message):
    err = refused(["run", write_recipe(), "--set", override, "--out", "out"], capsys, message, folder)
    assert len(err) < 400


@pytest.mark.parametrize("kind", ["loop", "dangling"])
def test_out_that_leads_nowhere_is_refused_before_the_run(folder, capsys, kind):
    os.symlink("out" if kind == "loop" else "gone/deeper", "out")
    refused(["run", write_recipe(), "--out", "out/home"], capsys, "is a symbolic link that leads nowhere", folder)


def test_huge_generated_datasets_are_refused_at_once(folder, capsys):
    refused(["eval", write_recipe(), "--dataset", "generated:99999999999999", "--out", "e"], capsys,
            "generated:99999999999999 asks for 99,999,999,999,999 homes, more than the limit of 100,000", folder)


def test_a_given_segmentation_with_too_many_segments(folder, capsys):
    cv2.imwrite("seg.png", (np.arange(100 * 200).reshape(100, 200) % 5796 + 1).astype(np.uint16))
    recipe = write_recipe(segmenter=None, input={"map": {"path": "map.png", "resolution": 0.05},
                                                 "segmentation": "seg.png"})
    refused(["run", recipe, "--out", "out"], capsys, "segment ids up to 5,796, more than the limit of 500", folder)


def test_a_broken_cassette(folder, capsys):
    Path("c.json").write_bytes(b'{"format": 1, "entries": {"\xff": 1}}')
    recipe = write_recipe(labeler={"name": "hierarchical"}, backend={"name": "replay", "params": {"path": "c.json"}})
    refused(["run", recipe, "--out", "out"], capsys, "replay cassette c.json is not UTF-8 text", folder)


def test_metrics_reads_a_drawn_ground_truth_as_eval_does(folder, capsys):
    """White rooms separated by black lines (Bormann et al.'s layout), anti-aliased greys included."""
    drawn = np.full((60, 120), 255, np.uint8)
    drawn[:, 59:61] = 0
    drawn[:, 58] = 128
    drawn[[0, -1], :] = 0
    cv2.imwrite("gt.png", cv2.cvtColor(drawn, cv2.COLOR_GRAY2BGR))
    pred = np.zeros((60, 120), np.uint16)
    pred[1:-1, :58] = 1
    pred[1:-1, 61:] = 2
    cv2.imwrite("pred.png", pred)
    assert main(["metrics", "gt.png", "pred.png", "--gt-min-pixels", "10", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["gt_rooms"] == 2 and result["iou"] == pytest.approx(1.0)
    refused(["metrics", "gt.png", "pred.png", "--gt-min-pixels", "-5"], capsys, "--gt-min-pixels is a number of pixels, at least 0; got -5", folder)
    # grey outside the building covering more than the rooms, with many anti-aliased greys (lab_b_scan's drawing)
    wide = np.full((60, 800), 180, np.uint8)  # the rooms' white is 13 % of the lit pixels
    wide[:, :120] = drawn
    wide[10:50, 150:290] = np.arange(140, dtype=np.uint8)[None, :] + 40
    cv2.imwrite("gt.png", cv2.cvtColor(wide, cv2.COLOR_GRAY2BGR))
    cv2.imwrite("pred.png", np.pad(pred, ((0, 0), (0, 680))))
    assert main(["metrics", "gt.png", "pred.png", "--gt-min-pixels", "10", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["gt_rooms"] == 2 and result["iou"] == pytest.approx(1.0)


def test_a_full_disk_leaves_nothing_half_written(folder, capsys, monkeypatch):
    def no_space(self, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Path, "write_bytes", no_space)
    refused(["run", write_recipe(labeler=None), "--out", "out"], capsys, "No space left on device", folder)
    refused(["segment", "map.png", "--resolution", "0.05", "--algorithm", "vrf", "--out", "s.png"], capsys,
            "could not write s.png: No space left on device", folder)


def test_a_failed_preview_removes_its_label_image(folder, capsys, monkeypatch):
    real = Path.write_bytes

    def preview_fails(self, data):
        if self.name.endswith("_preview.png"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", preview_fails)
    refused(["segment", "map.png", "--resolution", "0.05", "--algorithm", "vrf", "--out", "s.png"], capsys,
            "could not write s_preview.png", folder)


def test_image_sizes_come_from_headers_of_every_supported_format(folder):
    from selros_core.mapio import image_size, load_map

    grey = cv2.imread("map.png", cv2.IMREAD_GRAYSCALE)
    for suffix in (".png", ".pgm", ".bmp", ".jpg"):
        cv2.imwrite(f"m{suffix}", grey)
        assert image_size(Path(f"m{suffix}").read_bytes()[:65536]) == (200, 100), suffix
    header = b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n200 100\n255\n"  # as ROS map_saver writes it
    Path("saved.pgm").write_bytes(header + grey.tobytes())
    assert load_map("saved.pgm", resolution=0.05).shape == (100, 200)
    assert image_size(b"GIF89a") is None and image_size(b"P5\n# only a comment") is None
