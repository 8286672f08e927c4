"""The full offline chain on the real ProcTHOR houses, with and without detector noise, for both viewpoints.

    nice .venv/bin/python benchmarks/procthor_pipeline.py [--data ../shared/data/procthor] [--write-docs]

Runs ``examples/procthor.yaml`` (VRF -> visibility detector -> hierarchical labeler
with the offline reasoner -> adjacency merger) through ``selros_core.pipeline.Pipeline``
on every house of the ``*.jsonl.gz`` files of ``--data``, in four conditions: the
viewpoint inside each segment or at its pixel mean, and the detector clean or with
20 % misses and 20 % false positives. Each house is segmented once; the conditions
reuse that segmentation. Also measures the environments themselves: ProcTHOR
reading time, home-simulator speed and detector speed. Prints the figures and, with
``--write-docs``, writes them to ``docs/environments.md``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from selros_core import DetectedObject, View
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe
from selros_core.viewpoints import choose_viewpoint
from selros_environments.procthor import house_to_scene, iter_houses, load_asset_database
from selros_environments.simulator import generate_home
from selros_environments.visibility import VOCABULARY, VisibilityDetector, apply_noise

ROOT = Path(__file__).resolve().parents[1]
RECIPE = ROOT / "examples" / "procthor.yaml"
NOISE = {"detector.params.miss_rate": 0.2, "detector.params.false_positive_rate": 0.2}
FOUR_VIEWS = {"viewpoint.headings": "[0,90,180,270]", "backend.params.false_label_share": 0.1}
CONDITIONS = {
    "clean, inside": {"viewpoint.method": "inside"},
    "clean, mean": {"viewpoint.method": "mean"},
    "noisy, inside": {"viewpoint.method": "inside", **NOISE},
    "noisy, mean": {"viewpoint.method": "mean", **NOISE},
}
# What the recipe's choices give: each variant clean and noisy (viewpoint inside).
VARIANTS = {
    "four views": FOUR_VIEWS,
    "four views, objects counted where seen from": {**FOUR_VIEWS, "viewpoint.assign": "viewpoint"},
    "everyday room areas": {"backend.params.rooms_knowledge": '""'},
}
CONDITIONS |= {f"{condition}, {name}": {**settings, **extra}
               for name, settings in VARIANTS.items()
               for condition, extra in (("clean", {}), ("noisy", NOISE))}
CONDITIONS |= {
    "noisy, 0.15 m position error": {**NOISE, "detector.params.position_noise_m": 0.15},
    "noisy, 10 % confusions": {**NOISE, "detector.params.confusion_rate": 0.1},
}
# Sensitivity of the clean chain to the detector's recognition limits (one parameter changed at a time).
SENSITIVITY = {f"clean, inside, {key}={value}": {"viewpoint.method": "inside", f"detector.params.{key}": value}
               for key, values in (("min_angular_size_deg", (0, 5)), ("min_visible_share", (0, 0.8)),
                                   ("range_m", (5, 12))) for value in values}
# Diagnostics: the same chain given each segment's true room contents instead of observations.
ORACLES = {"room contents as objects": False, "room contents + noise": True}


def overrides(settings: dict[str, object], segmenter: str, extra: list[str]) -> list[str]:
    # the recipe's parameters are VRF's; another segmenter starts from its own defaults
    chosen = [f"segmenter.name={segmenter}"] + (["segmenter.params={}"] if segmenter != "vrf" else [])
    return chosen + [f"{key}={value}" for key, value in settings.items()] + extra


def read_houses(data: Path) -> tuple[list, dict[str, float]]:
    files = sorted(data.glob("*.jsonl.gz"))
    if not files:
        sys.exit(f"no *.jsonl.gz ProcTHOR house files in {data}")
    assets = load_asset_database()
    scenes, seconds = [], []
    for path in files:
        for house_id, house in iter_houses(path):
            start = time.process_time()
            scenes.append(house_to_scene(house, house_id=house_id, assets=assets))
            seconds.append(time.process_time() - start)
    skipped = sum(len(s.skipped) for s in scenes)
    return scenes, {"houses": len(scenes), "read_cpu_ms": 1000 * statistics.mean(seconds), "skipped": skipped}


def simulator_speed(count: int = 200) -> dict[str, float]:
    """Homes per second of CPU time (what one free core gives) and of wall-clock time (on the shared machine)."""
    cpu, wall = time.process_time(), time.perf_counter()
    rooms = [len(generate_home(seed).ground_truth.types) for seed in range(count)]
    return {"homes_per_cpu_s": count / (time.process_time() - cpu), "homes_per_s": count / (time.perf_counter() - wall),
            "mean_rooms": float(np.mean(rooms))}


def detector_speed(scenes: list) -> dict[str, float]:
    detector = VisibilityDetector()
    views, start = 0, time.process_time()
    for scene in scenes[:10]:
        rows, cols = np.nonzero(scene.ground_truth.labels)
        picks = np.random.default_rng(0).integers(len(rows), size=8)
        batch = [View(x=x, y=y, heading=h) for x, y in (scene.map.pixel_to_world(rows[i], cols[i]) for i in picks)
                 for h in (0, 90, 180, 270)]
        detector.detect(scene, batch)
        views += len(batch)
    return {"cpu_ms_per_view": 1000 * (time.process_time() - start) / views}


def room_objects(scene, labels: np.ndarray, noisy: bool) -> dict[int, list[str]]:
    """Oracle observations: for each segment, the objects of the ground-truth room it overlaps most.

    With ``noisy`` the detector's noise model (20 % misses, 20 % false positives) is applied to them.
    """
    key_of = {room_id: key for key, room_id in scene.meta["rooms"].items()}
    rng = np.random.default_rng(0)
    objects = {}
    for segment in np.unique(labels[labels > 0]):
        rooms, counts = np.unique(scene.ground_truth.labels[labels == segment], return_counts=True)
        counts[rooms == 0] = 0
        room_key = key_of.get(int(rooms[np.argmax(counts)]))
        truth = [o.type for o in scene.world_objects if o.room == room_key]
        if noisy:
            truth = [d.label for d in apply_noise([DetectedObject(label=t) for t in truth], rng, 0.2, 0.2, 0.0,
                                                  VOCABULARY)]
        objects[int(segment)] = sorted(set(truth))
    return objects


def scores(metrics: dict) -> dict[str, float]:
    semantic = metrics["semantic"]
    return {"iou": metrics["iou"], "msiou": metrics["msiou"], "accuracy": metrics["accuracy"],
            "accuracy_improved": metrics["accuracy_improved"], "iou_input": metrics["input"]["iou"],
            "segments": metrics["input"]["segments"], "rooms": metrics["improved"]["gt_rooms"],
            "correct": semantic["input"]["correct"], "judged": semantic["input"]["judged"],
            "correct_improved": semantic["improved"]["correct"], "judged_improved": semantic["improved"]["judged"]}


def label_noise(scenes: list) -> dict[str, float]:
    """What 20 % misses and 20 % false positives do to the labels seen from each true room's viewpoint."""
    clean = VisibilityDetector()
    noisy = VisibilityDetector(VisibilityDetector.Params(miss_rate=0.2, false_positive_rate=0.2))
    headings = load_recipe(RECIPE).viewpoint.headings
    false_share, lost_share = [], []
    for scene in scenes:
        for room_id in scene.ground_truth.types:
            row, col = choose_viewpoint(scene.ground_truth.labels == room_id, "inside")
            x, y = scene.map.pixel_to_world(row, col)
            views = [View(x=x, y=y, heading=h) for h in headings]
            truth = {d.label for per_view in clean.detect(scene, views) for d in per_view}
            seen = {d.label for per_view in noisy.detect(scene, views) for d in per_view}
            false_share.append(len(seen - truth) / max(1, len(seen)))
            lost_share.append(len(truth - seen) / max(1, len(truth)))
    return {"false_share": float(np.mean(false_share)), "lost_share": float(np.mean(lost_share))}


def run(scenes: list, segmenter: str, extra: list[str]) -> dict[str, dict[str, dict[str, float]]]:
    pipelines = {name: Pipeline.from_recipe(load_recipe(RECIPE, overrides(settings, segmenter, extra)))
                 for name, settings in (CONDITIONS | SENSITIVITY).items()}
    first = next(iter(pipelines.values()))
    results: dict[str, dict[str, dict[str, float]]] = {name: {} for name in (*CONDITIONS, *SENSITIVITY, *ORACLES)}
    for scene in scenes:
        start = time.perf_counter()
        labels = first.segment(scene)
        segmented = scene.model_copy(update={"segmentation": labels})
        for name, pipeline in pipelines.items():
            results[name][scene.id] = scores(pipeline.run(segmented).metrics)
        for name, noisy in ORACLES.items():
            given = segmented.model_copy(update={"objects": room_objects(scene, labels, noisy)})
            results[name][scene.id] = scores(first.run(given).metrics)
        clean = results["clean, inside"][scene.id]
        print(f"{scene.id:14s} {time.perf_counter() - start:5.1f} s  IoU {clean['iou']:.3f}  "
              f"acc {clean['accuracy']:.3f}  segments {clean['segments']}  rooms {clean['rooms']}", flush=True)
    return results


def mean(values: dict[str, dict[str, float]], key: str) -> float:
    """Mean over homes; for accuracies, the share of all segments of the dataset (SPEC.md section 3)."""
    if key in ("accuracy", "accuracy_improved"):
        suffix = key.removeprefix("accuracy")
        judged = sum(v["judged" + suffix] for v in values.values())
        return sum(v["correct" + suffix] for v in values.values()) / judged if judged else 0.0
    return float(np.mean([v[key] for v in values.values()]))


def part(values: dict[str, dict[str, float]], prefix: str) -> dict[str, dict[str, float]]:
    """The houses of one file (ids ``<file stem>-<line>``)."""
    return {house: value for house, value in values.items() if house.rsplit("-", 1)[0] == prefix}


def report(results, houses: dict, simulator: dict, detector: dict, segmenter: str, extra: list[str],
           seconds: float) -> str:
    settings = "".join(f" --set {item}" for item in extra)
    houses_run = len(results["clean, inside"])
    lines = [
        "# Environments: ProcTHOR houses, the home simulator, visibility observations",
        "",
        f"Regenerate with `nice .venv/bin/python benchmarks/procthor_pipeline.py{settings} --write-docs`",
        f"(segmenter `{segmenter}`, recipe `examples/procthor.yaml`; {seconds / 60:.1f} min on the shared machine).",
        "",
        "## The environments",
        "",
        f"- ProcTHOR reader: {houses['houses']} houses of `../shared/data/procthor/tiny-{{train,val}}.jsonl.gz`, "
        f"{houses['read_cpu_ms']:.0f} ms of CPU time per house at 0.02 m/px, {houses['skipped']} items skipped.",
        f"- Home simulator: {simulator['homes_per_cpu_s']:.0f} homes per second of CPU time "
        f"({simulator['homes_per_s']:.0f} per wall-clock second on the shared machine); 200 seeds, "
        f"{simulator['mean_rooms']:.1f} rooms on average, 0.02 m/px, furnished.",
        f"- Visibility detector: {detector['cpu_ms_per_view']:.1f} ms of CPU time per view (default parameters: "
        "90 deg field of view, 8 m range; objects spanning less than 3 deg, or with less than 60 % of their "
        "sample points in sight, are not recognised).",
        "",
        "## Full offline pipeline on the ProcTHOR houses",
        "",
        "VRF segmentation S, visibility observations from each segment's viewpoint in the recipe's eight "
        "directions (45 deg apart, 90 deg field of view), each located detection counted for the segment it "
        "stands in (an object map), hierarchical query to the offline reasoner with the ProcTHOR room areas, "
        "adjacency merge S'. IoU / MSIoU of S' against the "
        "ground-truth rooms, mean over houses; semantic accuracy of the labels of S (the paper's Table II "
        f"measure) and of S', as the share of all segments of the {houses_run} houses. "
        "Noise: 20 % of the visible objects missed and 0.2 false positives per visible object (labels drawn "
        "uniformly from the detector's household vocabulary, so most of them point at some room type). "
        f"Seen from each true room's viewpoint, this makes {100 * detector['false_share']:.0f} % of the "
        f"labels of a room's object list false and loses {100 * detector['lost_share']:.0f} % of its true labels.",
        "",
        "| condition | IoU | MSIoU | accuracy (S) | accuracy (S') | IoU of S |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for name, values in results.items():
        if name in SENSITIVITY:
            continue
        lines.append(f"| {name} | {100 * mean(values, 'iou'):.1f} | {100 * mean(values, 'msiou'):.1f} | "
                     f"{100 * mean(values, 'accuracy'):.1f} | {100 * mean(values, 'accuracy_improved'):.1f} | "
                     f"{100 * mean(values, 'iou_input'):.1f} |")
    clean, noisy = results["clean, inside"], results["noisy, inside"]
    lines += [
        "",
        f"Noise costs {round(100 * (mean(clean, 'iou') - mean(noisy, 'iou')), 1) + 0.0:+.1f} points of IoU and "
        f"{round(100 * (mean(clean, 'accuracy') - mean(noisy, 'accuracy')), 1) + 0.0:+.1f} points of accuracy of the "
        "labels of S "
        "(viewpoint inside; a negative cost is a gain).",
        "",
        "### What the recipe's choices give",
        "",
        "Accuracy of the labels of S (viewpoint inside), clean -> noisy, and what the noise costs; each row "
        "changes one thing back from the recipe. Four views are the paper's (0/90/180/270 deg, no overlap: most "
        "objects are seen in one view, so a label reported once is doubted only as much as the default "
        "`false_label_share: 0.1`); 'objects counted where seen from' is the paper's O_s, everything seen from "
        "a segment's viewpoint, with no object map; 'everyday room areas' uses the packaged `rooms.yaml`.",
        "",
        "| chain | accuracy (S), clean | accuracy (S), noisy | noise cost | IoU, clean | IoU, noisy |",
        "|---|---:|---:|---:|---:|---:|",
        *[f"| {name} | {100 * mean(results[c], 'accuracy'):.1f} | {100 * mean(results[n], 'accuracy'):.1f} | "
          f"{100 * (mean(results[c], 'accuracy') - mean(results[n], 'accuracy')):.1f} | "
          f"{100 * mean(results[c], 'iou'):.1f} | {100 * mean(results[n], 'iou'):.1f} |"
          for name, c, n in [("recipe (eight views, object map, ProcTHOR areas)", "clean, inside", "noisy, inside")]
          + [(name, f"clean, {name}", f"noisy, {name}") for name in VARIANTS]],
        "",
        "The two last rows of the first table are diagnostics, not observations: each segment is given the objects of the "
        "ground-truth room it overlaps most (with the same noise model in the last row). The gap between "
        "'clean, inside' and 'room contents as objects' is what the observations cost (objects seen through "
        "doorways, objects hidden from the viewpoint); the gap between the two diagnostic rows is what the "
        "noise costs the reasoner when observations are otherwise perfect.",
        "",
        "By house file (viewpoint inside), IoU / accuracy (S), clean -> noisy:",
        "",
        *[f"- `{prefix}`: {100 * mean(part(clean, prefix), 'iou'):.1f} / "
          f"{100 * mean(part(clean, prefix), 'accuracy'):.1f} -> {100 * mean(part(noisy, prefix), 'iou'):.1f} / "
          f"{100 * mean(part(noisy, prefix), 'accuracy'):.1f}"
          for prefix in sorted({house.rsplit('-', 1)[0] for house in clean})],
        "",
        "### Viewpoint: inside the segment or at its pixel mean",
        "",
        f"Accuracy of the labels of S: inside {100 * mean(clean, 'accuracy'):.1f} %, "
        f"mean {100 * mean(results['clean, mean'], 'accuracy'):.1f} % without noise; "
        f"inside {100 * mean(noisy, 'accuracy'):.1f} %, mean {100 * mean(results['noisy, mean'], 'accuracy'):.1f} % "
        "with noise.",
        "",
        "### Sensitivity to the detector's recognition limits",
        "",
        "The clean chain (viewpoint inside) with one detector parameter changed from the recipe's "
        "(`min_angular_size_deg: 3`, `min_visible_share: 0.6`, `range_m: 8`); 0 switches a limit off.",
        "",
        "| detector parameter | IoU | accuracy (S) | accuracy (S') |",
        "|---|---:|---:|---:|",
        f"| recipe values | {100 * mean(clean, 'iou'):.1f} | {100 * mean(clean, 'accuracy'):.1f} | "
        f"{100 * mean(clean, 'accuracy_improved'):.1f} |",
        *[f"| {name.removeprefix('clean, inside, ')} | {100 * mean(results[name], 'iou'):.1f} | "
          f"{100 * mean(results[name], 'accuracy'):.1f} | {100 * mean(results[name], 'accuracy_improved'):.1f} |"
          for name in SENSITIVITY],
        "",
        "### Per house (viewpoint inside)",
        "",
        "| house | rooms | segments | IoU | MSIoU | accuracy (S) | IoU, noisy | accuracy (S), noisy |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for house_id, value in clean.items():
        other = noisy[house_id]
        lines.append(f"| {house_id} | {value['rooms']} | {value['segments']} | {100 * value['iou']:.1f} | "
                     f"{100 * value['msiou']:.1f} | {100 * value['accuracy']:.1f} | {100 * other['iou']:.1f} | "
                     f"{100 * other['accuracy']:.1f} |")
    return "\n".join(lines) + "\n"


def print_room_areas(data: Path) -> None:
    assets = load_asset_database()
    for path in sorted(data.glob("*.jsonl.gz")):
        areas: dict[str, list[float]] = {}
        for house_id, house in iter_houses(path):
            scene = house_to_scene(house, house_id=house_id, assets=assets)
            for room_id, room_type in scene.ground_truth.types.items():
                pixels = int((scene.ground_truth.labels == room_id).sum())
                areas.setdefault(room_type, []).append(pixels * scene.map.resolution ** 2)
        for room_type, values in sorted(areas.items()):
            logs = np.log(values)
            print(f"{path.name}: {room_type:10s} {len(values):3d} rooms, median {np.median(values):5.1f} m2, "
                  f"spread of log area about the median {np.sqrt(np.mean((logs - np.log(np.median(values))) ** 2)):.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=ROOT.parent / "shared" / "data" / "procthor")
    parser.add_argument("--segmenter", default="vrf", help="segmenter plugin (default: vrf, as in the recipe)")
    parser.add_argument("--limit", type=int, default=0, help="only the first N houses (0 = all)")
    parser.add_argument("--set", action="append", default=[], metavar="DOTTED.KEY=VALUE",
                        help="recipe override for every condition, e.g. segmenter.params.weights=FILE")
    parser.add_argument("--write-docs", action="store_true", help="write the figures to docs/environments.md")
    parser.add_argument("--room-areas", action="store_true",
                        help="only print the median area and log-area spread of the ground-truth rooms by type and "
                             "house file (the figures of knowledge/rooms-procthor.yaml)")
    args = parser.parse_args()
    if args.room_areas:
        print_room_areas(args.data)
        return
    start = time.perf_counter()
    scenes, houses = read_houses(args.data)
    if args.limit:
        scenes = scenes[: args.limit]
    simulator = simulator_speed()
    detector = detector_speed(scenes) | label_noise(scenes)
    print(f"ProcTHOR: {houses}\nsimulator: {simulator}\ndetector: {detector}", flush=True)
    results = run(scenes, args.segmenter, args.set)
    text = report(results, houses, simulator, detector, args.segmenter, args.set, time.perf_counter() - start)
    print(text)
    if args.write_docs:
        (ROOT / "docs" / "environments.md").write_text(text)


if __name__ == "__main__":
    main()
