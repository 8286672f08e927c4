"""``selros eval`` through run_eval and the CLI, on small datasets written by the tests."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from selros_core import DatasetReader, GroundTruth, OccupancyMap, Scene, SelrosError
from selros_core.cli import main
from selros_core.evaluate import run_eval
from selros_core.mapio import read_label_image
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry

SEGMENT_ONLY = """
segmenter: {name: test-components, params: {erosion_px: 6}}
detector: null
labeler: null
"""


def draw_home(door_rows: tuple[int, int] = (25, 35), size: tuple[int, int] = (60, 100)) -> tuple[np.ndarray, np.ndarray]:
    """A map (grey) of two rooms with a wall and a door, and its ground truth (door closed by a black line)."""
    grey = np.zeros(size, np.uint8)
    grey[5:55, 5:95] = 255
    grey[5:55, 48:52] = 0
    grey[door_rows[0]:door_rows[1], 48:52] = 255
    gt = grey.copy()
    gt[:, 49:51] = 0
    return grey, gt


def write_map_folder(root: Path, names=("alpha", "beta", "gamma")) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    for index, name in enumerate(names):
        grey, gt = draw_home(door_rows=(20 + index, 30 + index))
        cv2.imwrite(str(root / f"{name}.png"), grey)
        cv2.imwrite(str(root / f"{name}_gt_segmentation.png"), gt)
    return root


def write_recipe(path: Path, text: str = SEGMENT_ONLY, name: str | None = None) -> Path:
    path.write_text((f"name: {name}\n" if name else "") + text)
    return path


def test_eval_scores_every_home_and_writes_its_files(tmp_path, test_plugins, capsys):
    data = write_map_folder(tmp_path / "maps")
    recipe = write_recipe(tmp_path / "components.yaml")
    out = tmp_path / "out"
    document = run_eval([recipe], f"map-folder:{data}", out, [], workers=1, progress=False)

    stored = json.loads((out / "metrics.json").read_text())
    assert stored["homes"].keys() == {"alpha", "beta", "gamma"} and stored["failed"] == {}
    assert stored["mean"] == document["mean"]
    for home, entry in stored["homes"].items():
        for name in ("segmentation.png", "improved.png", "semantic.json", "overview.png", "transcript.jsonl",
                     "score.json"):
            assert (out / home / name).is_file(), name
        written = read_label_image(out / home / "improved.png")
        white = cv2.imread(str(data / f"{home}_gt_segmentation.png"), cv2.IMREAD_GRAYSCALE) > 250
        rooms = cv2.connectedComponents(white.astype(np.uint8), connectivity=4)[1]
        expected = segmentation_metrics(rooms, written)
        assert entry["iou"] == pytest.approx(expected["iou"]) and entry["msiou"] == pytest.approx(expected["msiou"])
        assert entry["segments"] == 2 and entry["gt_rooms"] == 2
        assert entry["accuracy"] is None  # no labeler and no room types: nothing to judge
    mean_iou = np.mean([entry["iou"] for entry in stored["homes"].values()])
    assert stored["mean"]["iou"] == pytest.approx(mean_iou) and 0.9 < mean_iou <= 1.0
    assert stored["mean"]["accuracy"] is None

    table = (out / "results.md").read_text()
    assert "| IoU | " + f"{100 * mean_iou:.2f}" in table and "| alpha |" in table
    assert "accuracy" not in table and "before merge" not in table  # no labeler: nothing to show there
    for plot in ("per_home.png", "iou_vs_segments.png"):
        image = cv2.imread(str(out / plot))
        assert image is not None and image.shape[0] > 100
    printed = capsys.readouterr()
    assert "3 home runs scored (0 reused, 0 failed)" in printed.out
    assert printed.err == ""  # progress is quiet when not on a terminal


def test_several_recipes_give_one_comparison_table(tmp_path, test_plugins):
    data = write_map_folder(tmp_path / "maps", names=("alpha", "beta"))
    fine = write_recipe(tmp_path / "fine.yaml")
    coarse = write_recipe(tmp_path / "coarse.yaml", SEGMENT_ONLY.replace("erosion_px: 6", "erosion_px: 1"))
    out = tmp_path / "out"
    document = run_eval([fine, coarse], f"map-folder:{data}", out, [], workers=1, progress=False)

    assert set(document["methods"]) == {"fine", "coarse"}
    for name in ("fine", "coarse"):
        per_method = json.loads((out / name / "metrics.json").read_text())
        assert per_method["homes"].keys() == {"alpha", "beta"}
        assert (out / name / "alpha" / "segmentation.png").is_file()
    # erosion by 1 px does not cut the door: one segment for two rooms
    assert document["methods"]["coarse"]["homes"]["alpha"]["segments"] == 1
    assert document["methods"]["fine"]["mean"]["iou"] > document["methods"]["coarse"]["mean"]["iou"]
    header = next(line for line in (out / "results.md").read_text().splitlines() if line.startswith("| |"))
    assert header == "| | fine | coarse |"


def test_a_broken_home_is_reported_and_the_rest_go_on(tmp_path, test_plugins, capsys):
    data = write_map_folder(tmp_path / "maps", names=("alpha", "beta", "delta", "gamma", "omega"))
    cv2.imwrite(str(data / "beta_gt_segmentation.png"), np.full((30, 30), 255, np.uint8))   # other size
    cv2.imwrite(str(data / "gamma_gt_segmentation.png"), np.zeros((60, 100), np.uint8))    # no room
    (data / "delta.png").write_bytes(b"\x89PNG truncated")                                  # corrupt map
    recipe = write_recipe(tmp_path / "components.yaml")
    out = tmp_path / "out"
    assert main(["eval", str(recipe), "--dataset", f"map-folder:{data}", "--out", str(out), "--workers", "1"]) == 0
    stored = json.loads((out / "metrics.json").read_text())
    assert list(stored["homes"]) == ["alpha", "omega"]
    assert "same size" in stored["failed"]["beta"]
    assert "no ground truth" in stored["failed"]["gamma"] and "no room" in stored["failed"]["gamma"]
    assert "not a readable image" in stored["failed"]["delta"]
    assert stored["mean"]["homes"] == 2
    assert not (out / "beta").exists() and not (out / "delta").exists()  # nothing half-written
    err = capsys.readouterr().err
    assert "home beta failed" in err and "Traceback" not in err
    assert "| homes scored / failed | 2 / 3 |" in (out / "results.md").read_text()


def test_every_home_failing_is_an_error(tmp_path, test_plugins, capsys):
    data = write_map_folder(tmp_path / "maps", names=("alpha",))
    cv2.imwrite(str(data / "alpha_gt_segmentation.png"), np.zeros((60, 100), np.uint8))
    recipe = write_recipe(tmp_path / "components.yaml")
    assert main(["eval", str(recipe), "--dataset", f"map-folder:{data}", "--out", str(tmp_path / "out"),
                 "--workers", "1"]) == 2
    assert "every home failed" in capsys.readouterr().err


def test_resume_skips_finished_homes_only(tmp_path, test_plugins):
    data = write_map_folder(tmp_path / "maps")
    recipe = write_recipe(tmp_path / "components.yaml")
    out = tmp_path / "out"
    first = run_eval([recipe], f"map-folder:{data}", out, [], workers=1, progress=False)
    (out / "beta" / "score.json").unlink()  # as if interrupted before beta finished
    stamp = (out / "alpha" / "segmentation.png").stat().st_mtime_ns
    again = run_eval([recipe], f"map-folder:{data}", out, [], workers=1, resume=True, progress=False)
    assert again["reused_homes"] == 2
    assert (out / "alpha" / "segmentation.png").stat().st_mtime_ns == stamp
    assert (out / "beta" / "score.json").is_file()
    assert again["mean"]["iou"] == pytest.approx(first["mean"]["iou"])
    changed = run_eval([recipe], f"map-folder:{data}", out, ["segmenter.params.erosion_px=1"], workers=1,
                       resume=True, progress=False)
    assert changed["reused_homes"] == 0 and changed["homes"]["alpha"]["segments"] == 1


@pytest.mark.parametrize("dataset, message", [
    ("map-folder", "not of the form KIND:PATH"),
    ("no-such-kind:somewhere", "known dataset plugins: "),
    ("map-folder:{tmp}/nowhere", "does not exist"),
    ("map-folder:{tmp}", "holds no map with ground truth"),
])
def test_bad_datasets_fail_before_any_work(tmp_path, test_plugins, capsys, dataset, message):
    recipe = write_recipe(tmp_path / "components.yaml")
    out = tmp_path / "out"
    code = main(["eval", str(recipe), "--dataset", dataset.format(tmp=tmp_path), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1
    assert not out.exists()


def test_the_homes_limit_holds_for_every_dataset_kind(tmp_path, test_plugins, capsys, monkeypatch):
    data = write_map_folder(tmp_path / "maps")
    recipe = write_recipe(tmp_path / "components.yaml")
    monkeypatch.setenv("SELROS_MAX_HOMES", "2")
    out = tmp_path / "out"
    assert main(["eval", str(recipe), "--dataset", f"map-folder:{data}", "--out", str(out)]) == 2
    assert "holds 3 homes, more than the limit of 2; raise it with the environment variable SELROS_MAX_HOMES" \
        in capsys.readouterr().err
    assert not out.exists()


def test_dataset_params_come_from_dataset_overrides(tmp_path, test_plugins, capsys):
    data = write_map_folder(tmp_path / "maps", names=("alpha",))
    recipe = write_recipe(tmp_path / "components.yaml")
    out = tmp_path / "out"
    document = run_eval([recipe], f"map-folder:{data}", out, ["dataset.resolution=0.1"], workers=1, progress=False)
    semantic = json.loads((out / "alpha" / "semantic.json").read_text())
    assert semantic["resolution"] == 0.1 and document["homes"]["alpha"]["iou"] > 0.9
    assert main(["eval", str(recipe), "--dataset", f"map-folder:{data}", "--out", str(tmp_path / "o2"),
                 "--set", "dataset.resolutoin=0.1"]) == 2
    assert "dataset.resolutoin: unknown key" in capsys.readouterr().err


def test_duplicate_recipe_names_are_refused(tmp_path, test_plugins):
    data = write_map_folder(tmp_path / "maps", names=("alpha",))
    one = write_recipe(tmp_path / "one.yaml", name="same")
    two = write_recipe(tmp_path / "two.yaml", name="same")
    with pytest.raises(SelrosError, match="distinct"):
        run_eval([one, two], f"map-folder:{data}", tmp_path / "out", [], workers=1, progress=False)


def test_a_recipe_with_a_bad_parameter_is_named_among_several(tmp_path, test_plugins):
    data = write_map_folder(tmp_path / "maps", names=("alpha",))
    good = write_recipe(tmp_path / "good.yaml", name="good")
    bad = write_recipe(tmp_path / "bad.yaml", SEGMENT_ONLY.replace("erosion_px", "erosion"), name="bad")
    with pytest.raises(SelrosError, match=r"^recipe .*bad\.yaml: segmenter\.params\.erosion: unknown key"):
        run_eval([good, bad], f"map-folder:{data}", tmp_path / "out", [], workers=1, progress=False)
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- semantic accuracy over a dataset

class LabelledHomes(DatasetReader):
    """Two homes with given segmentations and object lists, and typed ground truth.

    Home ``a``: GT room 1 (Bedroom) holds segments 1 and 2 (both with a bed), GT room
    2 (Kitchen) holds segment 3 (a stove). Home ``b``: one GT room (Bathroom) and
    one segment with no objects, which the echo backend calls Kitchen1 (wrong).
    Home ``c``: like ``b`` but its room has no type, so nothing can be judged.
    """

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

    def home_ids(self, location: str) -> list[str]:
        return ["a", "b", "c"]

    def load(self, location: str, home_id: str) -> Scene:
        free = np.zeros((40, 60), bool)
        free[5:35, 5:55] = True
        occupancy = OccupancyMap.from_free(free, resolution=0.1)
        gt = np.zeros(free.shape, np.int32)
        labels = np.zeros(free.shape, np.int32)
        if home_id == "a":
            gt[5:35, 5:30], gt[5:35, 30:55] = 1, 2
            labels[5:35, 5:18], labels[5:35, 18:30], labels[5:35, 30:55] = 1, 2, 3
            return Scene(id="a", map=occupancy, segmentation=labels,
                         objects={1: ["Bed"], 2: ["Bed"], 3: ["Stove"]},
                         ground_truth=GroundTruth(labels=gt, types={1: "Bedroom", 2: "Kitchen"}))
        gt[free], labels[free] = 1, 1
        types = {1: "Bathroom"} if home_id == "b" else {}
        return Scene(id=home_id, map=occupancy, segmentation=labels, objects={1: []},
                     ground_truth=GroundTruth(labels=gt, types=types))


LABELLING = """
segmenter: {name: test-components}
detector: null
labeler: {name: test-oneshot}
backend: {name: test-echo}
"""


def test_accuracy_is_pooled_over_all_judged_segments(tmp_path, test_plugins):
    default_registry().add("dataset", "test-labelled", LabelledHomes)
    recipe = write_recipe(tmp_path / "labels.yaml", LABELLING)
    document = run_eval([recipe], "test-labelled:anywhere", tmp_path / "out", [], workers=1, progress=False)
    homes = document["homes"]
    assert homes["a"]["accuracy"] == 1.0 and homes["b"]["accuracy"] == 0.0 and homes["c"]["accuracy"] is None
    assert homes["a"]["segments"] == 3 and homes["a"]["rooms"] == 2  # the two bed segments merged
    # pooled: 3 of the 4 judged segments of S are right (the mean of per-home shares would be 0.5)
    assert document["mean"]["accuracy"] == pytest.approx(3 / 4)
    assert document["mean"]["accuracy_counts"] == [3, 4]
    # S': home a has 2 rooms, both right; home b's room is wrong
    assert document["mean"]["accuracy_improved"] == pytest.approx(2 / 3)
    table = (tmp_path / "out" / "results.md").read_text()
    assert "| semantic accuracy (S) | 75.00 |" in table and "| semantic accuracy (S') | 66.67 |" in table
    assert "| segments per home (S) | 1.7 |" in table and "| rooms per home (S') | 1.3 |" in table


# --------------------------------------------------------------------------- parallel executors

def installed(kind: str, name: str) -> bool:
    try:
        default_registry().load_class(kind, name)
    except SelrosError:
        return False
    return True


PARALLEL_RECIPE = """
segmenter: {name: morphological}
detector: null
labeler: null
"""


@pytest.mark.skipif(not installed("segmenter", "morphological"), reason="selros-segmenters is not installed")
def test_process_pool_gives_the_in_process_scores(tmp_path):
    data = write_map_folder(tmp_path / "maps")
    recipe = write_recipe(tmp_path / "morph.yaml", PARALLEL_RECIPE)
    serial = run_eval([recipe], f"map-folder:{data}", tmp_path / "serial", [], workers=1, progress=False)
    pooled = run_eval([recipe], f"map-folder:{data}", tmp_path / "pooled", [], workers=2, progress=False)
    assert pooled["homes"] == {home: entry | {"seconds": pooled["homes"][home]["seconds"]}
                               for home, entry in serial["homes"].items()}
    assert (tmp_path / "pooled" / "gamma" / "improved.png").is_file()


@pytest.mark.skipif(not installed("segmenter", "morphological"), reason="selros-segmenters is not installed")
def test_ray_executor_on_a_local_instance(tmp_path):
    pytest.importorskip("ray")
    data = write_map_folder(tmp_path / "maps", names=("alpha", "beta"))
    cv2.imwrite(str(data / "beta_gt_segmentation.png"), np.full((30, 30), 255, np.uint8))
    recipe = write_recipe(tmp_path / "morph.yaml", PARALLEL_RECIPE)
    serial = run_eval([recipe], f"map-folder:{data}", tmp_path / "serial", [], workers=1, progress=False)
    on_ray = run_eval([recipe], f"map-folder:{data}", tmp_path / "ray", [], executor="ray", workers=2,
                      progress=False)
    assert on_ray["homes"]["alpha"]["iou"] == serial["homes"]["alpha"]["iou"]
    assert "same size" in on_ray["failed"]["beta"]
    assert (tmp_path / "ray" / "alpha" / "segmentation.png").is_file()


def test_address_without_ray_executor_is_refused(tmp_path, test_plugins):
    recipe = write_recipe(tmp_path / "components.yaml")
    with pytest.raises(SelrosError, match="--executor ray"):
        run_eval([recipe], f"map-folder:{tmp_path}", tmp_path / "out", [], address="127.0.0.1:6379")


def test_unreachable_ray_address_is_a_clear_error(tmp_path, test_plugins, capsys):
    pytest.importorskip("ray")
    import socket

    with socket.socket() as probe:  # a port nobody listens on once closed
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    data = write_map_folder(tmp_path / "maps", names=("alpha",))
    recipe = write_recipe(tmp_path / "components.yaml")
    code = main(["eval", str(recipe), "--dataset", f"map-folder:{data}", "--out", str(tmp_path / "out"),
                 "--executor", "ray", "--address", f"127.0.0.1:{port}"])
    err = capsys.readouterr().err
    assert code == 2 and f"no Ray cluster answers at 127.0.0.1:{port}" in err
    assert not (tmp_path / "out").exists()


def test_a_dying_worker_costs_only_the_homes_it_held(tmp_path):
    from selros_core.executors import WORKER_DIED, run_process_pool

    from core_fixtures import job_that_may_kill_its_worker

    marker = tmp_path / "died-once"
    jobs = [{"key": f"k{home}", "home": home, "marker": str(marker)}
            for home in ("a", "b", "dies-once", "c", "dies", "d")]
    results = {r["home"]: r for r in run_process_pool(jobs, 2, None, task=job_that_may_kill_its_worker)}
    assert sorted(results) == ["a", "b", "c", "d", "dies", "dies-once"]
    assert results["dies"]["error"] == WORKER_DIED  # killed its worker when run alone
    assert results["dies-once"]["summary"] == {"ok": True} and marker.exists()  # run again, alone
    assert all(results[home]["summary"] == {"ok": True} for home in "abcd")  # in flight at a death, yet kept
