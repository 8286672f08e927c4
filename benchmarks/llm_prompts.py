"""Record and score a real LLM's answers to the hierarchical query on the release homes.

    # score a cassette: S and S' IoU / MSIoU, type accuracy, and how the labels grouped the segments
    .venv/bin/python benchmarks/llm_prompts.py score --cassette ../shared/data/llm/selros30-dev-v1.cassette.json \
        --prompt-version v1

    # record new answers through an OpenAI-compatible endpoint (e.g. ../shared/tools/llm_relay.py QUEUE PORT)
    .venv/bin/python benchmarks/llm_prompts.py record --prompt-version v2 --api-base http://127.0.0.1:8765/v1 \
        --cassette out/llm/selros30-dev-v2.cassette.json

Grouping is judged on every pair of neighbouring segments: both in the ground-truth room they overlap
most and given the same label (merged, right), in one room with different labels (a missed merge), or in
different rooms with one label (a wrong merge). Both commands run `selros eval` on the dataset, so the
figures are those of the reference metrics.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml
from selros_environments.fit_detector import release_kind

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "selros30-dev"
LLM_RECIPE = ROOT / "examples" / "selros_release_litellm.yaml"


def shipped_merger(plain: bool) -> dict:
    """The merger of ``examples/selros_release_litellm.yaml``; ``plain``: the paper's rule (equal labels) instead."""
    merger = yaml.safe_load(LLM_RECIPE.read_text())["merger"]
    if plain:
        merger = {"name": merger["name"], "params": {"evidence": False}}
    return merger


def recipe(prompt_version: str, backend: dict, merger: dict | None = None) -> dict:
    return {"name": f"llm-{prompt_version}", "segmenter": None, "detector": None,
            "interpreter": {"name": "room-info"},
            "labeler": {"name": "hierarchical", "params": {"mode": "selros", "prompt_version": prompt_version,
                                                             "max_retries": 2}},
            "backend": backend, "merger": merger or {"name": "adjacency"}}


def run_eval(spec: dict, out: Path, dataset: str, workers: int) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    path = out / "recipe.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    subprocess.run([sys.executable, "-m", "selros_core.cli", "eval", str(path), "--dataset", dataset, "--out", str(out / "eval"),
                    "--workers", str(workers)], check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "eval" / "metrics.json").read_text())


def grouping(eval_dir: Path, data: Path) -> dict[str, dict[str, int]]:
    """Per home: pairs of neighbouring segments merged right, merges missed, wrong merges."""
    import cv2
    from selros_datasets.release import read_release_home

    result = {}
    for home_dir in sorted(p for p in eval_dir.iterdir() if (p / "semantic.json").is_file()):
        truth = read_release_home(data, home_dir.name).ground_truth.labels
        segmentation = cv2.imread(str(home_dir / "segmentation.png"), cv2.IMREAD_UNCHANGED).astype(np.int64)
        segments = json.loads((home_dir / "semantic.json").read_text())["segments"]
        room_of = {}
        for segment in segments:
            values, counts = np.unique(truth[(segmentation == segment["id"]) & (truth > 0)], return_counts=True)
            room_of[segment["id"]] = int(values[np.argmax(counts)]) if len(values) else 0
        label = {s["id"]: s["label"] for s in segments}
        counts = {"right": 0, "missed": 0, "wrong": 0, "kept_apart": 0}
        for segment in segments:
            for neighbour in segment["adjacent"]:
                if neighbour <= segment["id"] or neighbour not in label:
                    continue
                one_room, one_label = room_of[segment["id"]] == room_of[neighbour], label[segment["id"]] == label[neighbour]
                counts[{(True, True): "right", (True, False): "missed", (False, True): "wrong",
                        (False, False): "kept_apart"}[(one_room, one_label)]] += 1
        result[home_dir.name] = counts
    return result


def subset_mean(metrics: dict, homes: list[str]) -> str:
    """Mean S' IoU / MSIoU and the share of right types over some homes (segments pooled)."""
    rows = [metrics["homes"][h] for h in homes if "iou" in metrics["homes"].get(h, {})]
    right, total = (sum(m["accuracy_counts"][i] for m in rows) for i in (0, 1))
    return (f"{100 * np.mean([m['iou'] for m in rows]):.1f} / {100 * np.mean([m['msiou'] for m in rows]):.1f}, "
            f"{100 * right / max(total, 1):.1f} %")


def report(metrics: dict, groups: dict[str, dict[str, int]]) -> str:
    rows = ["| home | S IoU / MSIoU | S' IoU / MSIoU | accuracy S | merges right / missed / wrong |",
            "|---|---:|---:|---:|---:|"]
    for home, m in sorted(metrics["homes"].items()):
        if "iou" not in m:
            rows.append(f"| {home} | failed: {m.get('error', '?')} | | | |")
            continue
        g = groups.get(home, {})
        rows.append(f"| {home} | {100 * m['input_iou']:.1f} / {100 * m['input_msiou']:.1f} | {100 * m['iou']:.1f} / "
                    f"{100 * m['msiou']:.1f} | {100 * m['accuracy']:.1f} % | {g.get('right', 0)} / {g.get('missed', 0)} / "
                    f"{g.get('wrong', 0)} |")
    mean = metrics["mean"]
    total = {k: sum(g[k] for g in groups.values()) for k in ("right", "missed", "wrong")}
    rows.append(f"| mean | {100 * mean['input_iou']:.1f} / {100 * mean['input_msiou']:.1f} | {100 * mean['iou']:.1f} / "
                f"{100 * mean['msiou']:.1f} | {100 * mean['accuracy']:.1f} % | {total['right']} / {total['missed']} / "
                f"{total['wrong']} |")
    homes = sorted(metrics["homes"])
    for name, kind in (("homes 01-10", "02m"), ("homes 21-30", "025m")):
        subset = [h for h in homes if release_kind(h) == kind]
        if subset:
            rows.append(f"\n{name}: S' IoU / MSIoU, accuracy {subset_mean(metrics, subset)}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", choices=["score", "record"])
    parser.add_argument("--cassette", required=True, type=Path)
    parser.add_argument("--prompt-version", default="v2")
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--api-base", default="http://127.0.0.1:8765/v1", help="record: the OpenAI-compatible endpoint")
    parser.add_argument("--model", default="hosted_vllm/relay", help="record: litellm model name")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--plain-merge", action="store_true",
                        help="join every pair of neighbours with one label (the paper's rule), not only those "
                             "whose border, size or objects show they are one room (the merger of "
                             "examples/selros_release_litellm.yaml)")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "llm_prompts")
    args = parser.parse_args(argv)
    dataset = f"selros-release:{args.data}"
    if args.command == "record":
        backend = {"name": "replay", "params": {"path": str(args.cassette.resolve()), "mode": "record", "inner": {
            "name": "litellm", "params": {"model": args.model, "api_base": args.api_base, "timeout_s": 3600,
                                          "retries": 0, "concurrency": 8, "structured_output": "off",
                                          "temperature": 0.0}}}}
    else:
        backend = {"name": "replay", "params": {"path": str(args.cassette.resolve())}}
    spec = recipe(args.prompt_version, backend, shipped_merger(args.plain_merge))
    out = args.out / f"{args.command}-{args.prompt_version}{'-plain' if args.plain_merge else ''}"
    metrics = run_eval(spec, out, dataset, args.workers)
    print(report(metrics, grouping(out / "eval", args.data)))


if __name__ == "__main__":
    sys.exit(main())
