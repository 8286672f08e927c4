"""The release-like corpus from one command: generate it, write it, compare it with the dev homes.

    nice .venv/bin/python benchmarks/release_corpus.py --count 2000 --out DIR [--seed 0] [--kind mixed]
        [--resolution 0.02] [--source simulator|procthor|mixed --houses ../shared/data/procthor]
        [--dev ../shared/data/selros30-dev]
        [--recipe examples/selros_release.yaml] [--variant "NAME: dotted.key=value ..."] [--eval-count 300]

Generates ``--count`` homes of ``release-like:COUNT`` (``selros_environments.corpus``)
and, with ``--out``, writes them in the SeLRoS release layout (``vrf/ID_segmented.png``
and ``ID_bgr_centers.txt``, ``object_information/``, ``ground_truth/``,
``room_types.json``; no centre dots), so ``selros eval RECIPE --dataset
selros-release:DIR`` reads them like the release. Prints, per kind of home, the
corpus's statistics beside the dev homes': rooms, free area, segments of S and their
IoU / MSIoU, and the object-list statistics the detector model was fitted to (per room
type too: the share of its segments naming one of its signature objects, or another
type's that its own objects do not explain, and the share of its labels naming objects
of other rooms only); then the same for both kinds together.

With ``--recipe`` (and any ``--variant``: the recipe with some overrides) it also
runs each recipe on the dev homes and on the first ``--eval-count`` corpus homes and
prints S and S' IoU / MSIoU, the gain S -> S' and the accuracy of the labels of S
and S' side by side: whether figures on the corpus predict those on the dev homes.
Timings are wall-clock on whatever else the machine runs.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from selros_core import Scene
from selros_core.evaluate import home_summary
from selros_core.interpret import interpret_rooms
from selros_core.mapio import write_image
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe
from selros_core.metrics import segmentation_metrics
from selros_datasets.release import read_release_home, release_home_ids
from selros_datasets.release_like import home_kind
from selros_environments.corpus import corpus_home
from selros_environments.fit_detector import release_kind
from selros_environments.list_statistics import SIGNATURES, home_statistics, segment_contexts, summarise

RESERVED_BGR = {(0, 0, 0), (255, 255, 255), (255, 0, 0)}


def distinct_colours(count: int, seed: int) -> list[tuple[int, int, int]]:
    """``count`` different BGR colours, none black, white or the release's centre-dot blue."""
    rng = np.random.default_rng(seed)
    colours: list[tuple[int, int, int]] = []
    while len(colours) < count:
        colour = tuple(int(v) for v in rng.integers(30, 240, 3))
        if colour not in colours and colour not in RESERVED_BGR:
            colours.append(colour)
    return colours


def colour_image(labels: np.ndarray, colours: dict[int, tuple[int, int, int]]) -> np.ndarray:
    image = np.zeros(labels.shape + (3,), np.uint8)
    for label, colour in colours.items():
        image[labels == label] = colour
    return image


def write_release_home(scene: Scene, directory: Path, room_types: dict[str, list]) -> None:
    """One home in the release layout (segments numbered as the centres file lists them)."""
    segments = sorted(set(np.unique(scene.segmentation).tolist()) - {0})
    colours = dict(zip(segments, distinct_colours(len(segments), len(segments) * 7919 + 1)))
    vrf = colour_image(scene.segmentation, colours)
    vrf[(scene.segmentation == 0) & scene.map.free] = (255, 255, 255)
    write_image(directory / "vrf" / f"{scene.id}_segmented.png", vrf)
    rooms = interpret_rooms(scene.segmentation, scene.map.resolution)
    centres, lines = [], []
    height, width = scene.segmentation.shape
    lines.append(f"Entire Map's size is ({width * scene.map.resolution:.1f}, {height * scene.map.resolution:.1f})")
    for number, segment in enumerate(segments, start=1):
        info = rooms[segment]
        x, y = scene.map.pixel_to_world(*info.centroid)
        b, g, r = colours[segment]
        centres.append(f"Room #{number}, center [{x:.2f}, {y:.2f}], color [B: {b}, G: {g}, R: {r}]")
        adjacent = ", ".join(f"Room {segments.index(n) + 1:03d}" for n in info.adjacent) or "No adjacent rooms"
        lines.append(f"Room {number:03d} - Area: {info.area_pct:.2f} % in entire map, Approximate length and width: "
                     f"({info.length_m:.2f}, {info.width_m:.2f}), Adjacent to: {adjacent}, Observed Object = "
                     f"{{{', '.join(scene.objects.get(segment, []))}}}")
    (directory / "vrf" / f"{scene.id}_bgr_centers.txt").write_text("\n".join(centres) + "\n")
    (directory / "object_information" / f"{scene.id}_segmented_with_object_list.txt").write_text("\n".join(lines) + "\n")
    gt = scene.ground_truth
    gt_colours = dict(zip(sorted(gt.types), distinct_colours(len(gt.types), 104729 + len(gt.types))))
    write_image(directory / "ground_truth" / f"{scene.id}_ground_truth.png", colour_image(gt.labels, gt_colours))
    room_types[scene.id] = [{"rgb": [r, g, b], "type": gt.types[room]} for room, (b, g, r) in gt_colours.items()]


def home_figures(scene: Scene) -> dict[str, Any]:
    """Statistics of one home (corpus or dev) that the comparison prints."""
    gt = scene.ground_truth
    metrics = segmentation_metrics(gt.labels, scene.segmentation)
    contexts = segment_contexts(scene.segmentation, gt.labels, gt.types, scene.map.resolution)
    return {"rooms": len(gt.types), "free_m2": float(scene.map.free.sum()) * scene.map.resolution ** 2,
            "segments": metrics["segments"], "s_iou": metrics["iou"], "s_msiou": metrics["msiou"],
            "lists": home_statistics(scene.objects or {}, contexts)}


def summary_row(figures: list[dict[str, Any]]) -> dict[str, float]:
    lists = summarise([f["lists"] for f in figures])
    rooms = sum(f["rooms"] for f in figures)
    return {"homes": len(figures), "rooms per home": rooms / len(figures),
            "free m² per home": float(np.mean([f["free_m2"] for f in figures])),
            "segments per room": sum(f["segments"] for f in figures) / max(rooms, 1),
            "S IoU %": 100 * float(np.mean([f["s_iou"] for f in figures])),
            "S MSIoU %": 100 * float(np.mean([f["s_msiou"] for f in figures])),
            "labels per segment": lists["labels_per_segment"],
            **{f"{name} %": 100 * lists[f"{name}_share"] for name in
               ("own", "neighbour", "elsewhere", "anywhere", "nowhere", "home_wide")},
            **{key: value for room in SIGNATURES for key, value in (
                (f"{room} segments", lists[f"{room}_segments"]),
                (f"{room}: own signature %", 100 * lists[f"{room}_own_signature"]),
                (f"{room}: other's signature %", 100 * lists[f"{room}_other_signature"]),
                (f"{room}: labels of other rooms %", 100 * lists[f"{room}_away_share"]))}}


def print_comparison(title: str, columns: dict[str, dict[str, float]]) -> None:
    names = list(columns)
    print(f"\n{title}\n")
    print("| | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * len(names))
    for key in next(iter(columns.values())):
        print(f"| {key} | " + " | ".join(f"{columns[n][key]:.0f}" if key == "homes" or key.endswith(" segments")
                                        else f"{columns[n][key]:.1f}" for n in names) + " |")


def parse_variant(text: str, recipe: Path) -> tuple[str, Path, list[str]]:
    name, _, overrides = text.partition(":")
    return name.strip(), recipe, overrides.split()


def run_recipe(name: str, recipe: Path, overrides: list[str], scenes: dict[str, list[Scene]]) -> dict[str, dict]:
    """Mean S / S' figures of a recipe per group of scenes."""
    pipeline = Pipeline.from_recipe(load_recipe(recipe, overrides))
    by_group = {group: [home_summary(pipeline.run(scene)) for scene in members]
                for group, members in scenes.items()}
    for prefix in ("dev", "corpus"):
        members = [home for group, homes in by_group.items() if group.startswith(prefix) for home in homes]
        if members:
            by_group[f"{prefix} all"] = members
    results = {}
    for group, homes in by_group.items():
        judged = [sum(h[f"{k}_counts"][1] for h in homes) for k in ("accuracy", "accuracy_improved")]
        correct = [sum(h[f"{k}_counts"][0] for h in homes) for k in ("accuracy", "accuracy_improved")]
        s_iou = float(np.mean([h["input_iou"] for h in homes]))
        iou = float(np.mean([h["iou"] for h in homes]))
        results[group] = {"S IoU": 100 * s_iou, "S' IoU": 100 * iou, "gain": 100 * (iou - s_iou),
                          "S MSIoU": 100 * float(np.mean([h["input_msiou"] for h in homes])),
                          "S' MSIoU": 100 * float(np.mean([h["msiou"] for h in homes])),
                          "acc S %": 100 * correct[0] / max(judged[0], 1),
                          "acc S' %": 100 * correct[1] / max(judged[1], 1),
                          "homes below S-5": float(sum(h["iou"] < h["input_iou"] - 0.05 for h in homes))}
    print(f"\n{name} ({recipe} {' '.join(overrides)})\n")
    groups = list(results)
    print("| | " + " | ".join(groups) + " |")
    print("|---|" + "---:|" * len(groups))
    for key in next(iter(results.values())):
        print(f"| {key} | " + " | ".join(f"{results[g][key]:.1f}" for g in groups) + " |")
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=300, help="homes of the corpus (default 300)")
    parser.add_argument("--out", type=Path, help="write the corpus here in the release layout")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--kind", default="mixed", choices=("mixed", "02m", "025m"))
    parser.add_argument("--resolution", type=float, default=0.02)
    parser.add_argument("--source", default="simulator", choices=("simulator", "procthor", "mixed"))
    parser.add_argument("--houses", default="", help="ProcTHOR houses for --source procthor / mixed "
                        "(e.g. ../shared/data/procthor)")
    parser.add_argument("--dev", type=Path, default=Path("../shared/data/selros30-dev"))
    parser.add_argument("--recipe", type=Path, help="also run this recipe on dev and corpus homes")
    parser.add_argument("--variant", action="append", default=[], help="'NAME: dotted.key=value ...' the recipe "
                        "with these overrides, compared too")
    parser.add_argument("--eval-count", type=int, default=300, help="corpus homes the recipes run on")
    parser.add_argument("--json", type=Path, help="write every printed figure to this JSON file")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")

    if args.out:
        for sub in ("vrf", "object_information", "ground_truth"):
            (args.out / sub).mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    corpus: dict[str, list[dict]] = {"02m": [], "025m": []}
    kept: dict[str, list[Scene]] = {"corpus 02m": [], "corpus 025m": []}
    room_types: dict[str, list] = {}
    for index in range(args.count):
        kind = home_kind(args.kind, index)
        scene = corpus_home(index, kind, seed=args.seed, resolution=args.resolution, source=args.source,
                            houses=args.houses)
        corpus[kind].append(home_figures(scene))
        if args.out:
            write_release_home(scene, args.out, room_types)
        if args.recipe and index < args.eval_count:
            kept[f"corpus {kind}"].append(scene)
    seconds = time.perf_counter() - started
    if args.out:
        (args.out / "room_types.json").write_text(json.dumps(room_types, indent=1))
    print(f"{args.count} release-like homes (seed {args.seed}, kind {args.kind}, source {args.source}, "
          f"{args.resolution} m/px) in "
          f"{seconds:.0f} s ({seconds / args.count:.2f} s per home, one core)" + (f" -> {args.out}" if args.out else ""))

    dev: dict[str, list[dict]] = {"02m": [], "025m": []}
    dev_scenes: dict[str, list[Scene]] = {"dev 02m": [], "dev 025m": []}
    if args.dev.is_dir():
        for home_id in release_home_ids(args.dev):
            scene = read_release_home(args.dev, home_id)
            kind = release_kind(home_id)
            dev[kind].append(home_figures(scene))
            dev_scenes[f"dev {kind}"].append(scene)
    printed: dict[str, Any] = {}
    dev["all"], corpus["all"] = dev["02m"] + dev["025m"], corpus["02m"] + corpus["025m"]
    for kind in ("02m", "025m", "all"):
        columns = {}
        if dev[kind]:
            columns[f"dev {kind}"] = summary_row(dev[kind])
        if corpus[kind]:
            columns[f"corpus {kind}"] = summary_row(corpus[kind])
        if columns:
            print_comparison(f"Homes of kind {kind}" if kind != "all" else "Homes of both kinds", columns)
            printed[kind] = columns
    if args.recipe:
        groups = {**{k: v for k, v in dev_scenes.items() if v}, **{k: v for k, v in kept.items() if v}}
        variants = [("recipe", args.recipe, [])] + [parse_variant(v, args.recipe) for v in args.variant]
        printed["recipes"] = {name: run_recipe(name, recipe, overrides, groups) for name, recipe, overrides in variants}
    if args.json:
        args.json.write_text(json.dumps(printed, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
