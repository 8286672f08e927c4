"""Semantic stage on the authors' release (homes of ../shared/data/selros30-dev).

For every home: the VRF input S, the offline reasoner with the hierarchical
query and its two single-query ablations (S' and the labels of S and S'), the
oracle merge (exactly the segments of each true room joined), and the authors'
own SeLRoS output; IoU / MSIoU and semantic accuracy (SPEC.md section 3), and
the time of the semantic stage (labeler + offline reasoner + merger) per home.
Writes the tables into docs/semantic.md between its results markers.

    nice .venv/bin/python benchmarks/semantic_release.py [--data DIR] [--doc docs/semantic.md]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from selros_core import SegmentFacts, Transcript
from selros_core.interpret import interpret_rooms
from selros_core.mapio import read_label_image
from selros_core.merge import merge_segments
from selros_core.metrics import segmentation_metrics, semantic_accuracy
from selros_datasets.release import read_release_home, release_home_ids
from selros_semantic.labeler import HierarchicalLabeler
from selros_semantic.offline import OfflineReasoner

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "selros30-dev"
MODES = {"selros": "SeLRoS (hierarchical)", "obj_room_info": "Obj & Room Info", "obj_info": "Obj Info"}
START, END = "<!-- results:start -->", "<!-- results:end -->"


def oracle_merge(labels: np.ndarray, gt: np.ndarray) -> np.ndarray:
    """Join exactly the segments whose largest overlap is the same ground-truth room."""
    merged = labels.copy()
    for seg in np.unique(labels[labels > 0]):
        owners = gt[(labels == seg) & (gt > 0)]
        if owners.size:
            merged[labels == seg] = labels.max() + 1 + int(np.bincount(owners).argmax())
    return merged


def run_mode(mode: str, labels: np.ndarray, facts: list[SegmentFacts], backend: OfflineReasoner,
             repeats: int) -> tuple[np.ndarray, dict[int, str], dict[int, str], float]:
    """Label and merge one home; returns S', labels of S, labels of S' and the best time in seconds."""
    labeler = HierarchicalLabeler(HierarchicalLabeler.Params(mode=mode))
    adjacency = {f.info.id: f.info.adjacent for f in facts}
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        semantic = labeler.label(facts, backend, Transcript())
        merged, mapping = merge_segments(labels, semantic.labels, adjacency)
        times.append(time.perf_counter() - start)
    room_labels: dict[int, str] = {}
    for seg, room in sorted(mapping.items()):
        room_labels.setdefault(room, semantic.labels[seg])
    return merged, semantic.labels, room_labels, min(times)


def evaluate(data: Path, repeats: int) -> tuple[dict, dict]:
    backend = OfflineReasoner()
    homes: dict[str, dict] = {}
    for home_id in release_home_ids(data):
        scene = read_release_home(data, home_id)
        gt = scene.ground_truth
        labels = scene.segmentation
        rooms = interpret_rooms(labels, scene.map.resolution)
        facts = [SegmentFacts(info=rooms[i], objects=(scene.objects or {}).get(i, [])) for i in sorted(rooms)]
        row = {"input": segmentation_metrics(gt.labels, labels),
               "oracle": segmentation_metrics(gt.labels, oracle_merge(labels, gt.labels))}
        if "selros_output" in scene.meta:
            row["authors"] = segmentation_metrics(gt.labels, read_label_image(scene.meta["selros_output"], 50))
        for mode in MODES:
            merged, seg_labels, room_labels, seconds = run_mode(mode, labels, facts, backend, repeats)
            row[mode] = segmentation_metrics(gt.labels, merged) | {
                "acc_s": semantic_accuracy(gt.labels, gt.types, labels, seg_labels),
                "acc_s2": semantic_accuracy(gt.labels, gt.types, merged, room_labels),
                "seconds": seconds}
        homes[home_id] = row
    return homes, summarise(homes)


def summarise(homes: dict) -> dict:
    summary = {}
    for method in ["input", "oracle", "authors", *MODES]:
        rows = [h[method] for h in homes.values() if method in h]
        entry = {"iou": statistics.mean(r["iou"] for r in rows), "msiou": statistics.mean(r["msiou"] for r in rows)}
        if method in MODES:
            for key in ("acc_s", "acc_s2"):
                entry[key] = sum(r[key]["correct"] for r in rows) / sum(r[key]["judged"] for r in rows)
            entry["ms"] = 1000 * statistics.mean(r["seconds"] for r in rows)
            entry["ms_max"] = 1000 * max(r["seconds"] for r in rows)
            entry["worse_homes"] = [h for h, r in homes.items() if r[method]["iou"] < r["input"]["iou"] - 1e-9]
        summary[method] = entry
    return summary


def pct(value: float) -> str:
    return f"{100 * value:.1f}"


def tables(homes: dict, summary: dict, data: Path) -> str:
    lines = [f"Measured on `{data.name}` ({len(homes)} homes) by `benchmarks/semantic_release.py`.", "",
             "| method | IoU | MSIoU | accuracy of S labels | accuracy of S' labels | ms per home (mean / max) "
             "| homes with lower IoU than the input |", "|---|---:|---:|---:|---:|---:|---|"]
    names = {"input": "VRF input S (authors' segmentation)", "authors": "authors' SeLRoS output (their LLM)",
             "oracle": "oracle merge of S (upper bound of merging)"}
    for method in ["input", "authors", *MODES, "oracle"]:
        if method not in summary:
            continue
        s = summary[method]
        name = names.get(method, f"offline reasoner, {MODES.get(method)}")
        if method in MODES:
            lines.append(f"| {name} | {pct(s['iou'])} | {pct(s['msiou'])} | {pct(s['acc_s'])} | {pct(s['acc_s2'])} "
                         f"| {s['ms']:.1f} / {s['ms_max']:.1f} | {', '.join(s['worse_homes']) or 'none'} |")
        else:
            lines.append(f"| {name} | {pct(s['iou'])} | {pct(s['msiou'])} | — | — | — | — |")
    lines += ["", "Per home, IoU / MSIoU (%) and semantic accuracy (correct / judged segments) of the offline "
              "reasoner with the hierarchical query:", "",
              "| home | input S | S' | oracle | authors | accuracy S | accuracy S' | ms |",
              "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for home_id, row in homes.items():
        r = row["selros"]
        cells = [f"{pct(row[m]['iou'])} / {pct(row[m]['msiou'])}" if m in row else "—"
                 for m in ("input", "selros", "oracle", "authors")]
        lines.append(f"| {home_id} | {' | '.join(cells)} | {r['acc_s']['correct']}/{r['acc_s']['judged']} "
                     f"| {r['acc_s2']['correct']}/{r['acc_s2']['judged']} | {1000 * r['seconds']:.1f} |")
    return "\n".join(lines)


def write_doc(doc: Path, text: str) -> None:
    content = doc.read_text(encoding="utf-8") if doc.is_file() else f"# Semantic stage\n\n{START}\n{END}\n"
    if START not in content or END not in content:
        content += f"\n{START}\n{END}\n"
    head, rest = content.split(START, 1)
    _, tail = rest.split(END, 1)
    doc.write_text(f"{head}{START}\n{text}\n{END}{tail}", encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="release directory (default: %(default)s)")
    parser.add_argument("--doc", type=Path, default=ROOT / "docs" / "semantic.md", help="Markdown file to update")
    parser.add_argument("--repeats", type=int, default=3, help="timing repeats per home (the best is kept)")
    args = parser.parse_args(argv)
    if not args.data.is_dir():
        print(f"release directory {args.data} does not exist; pass --data DIR", file=sys.stderr)
        return 2
    homes, summary = evaluate(args.data, args.repeats)
    text = tables(homes, summary, args.data)
    print(text)
    write_doc(args.doc, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
