"""Semantic stage on the authors' release (homes of ../shared/data/selros30-dev), cross-validated.

For every home: the VRF input S, the offline reasoner with the hierarchical
query (S' and the labels of S and S'), the oracle merge (exactly the segments of
each true room joined) and the authors' own SeLRoS output; IoU / MSIoU and
semantic accuracy (SPEC.md section 3). The knobs chosen while looking at these
homes (the grid ``KNOBS``: reasoner settings and the merger's evidence rule) are
chosen by leave-one-home-out cross-validation (``selros_semantic.crossval``): each
home is scored with the knobs that score best on the other homes. Beside it the
in-sample figure (the knobs that score best on all homes), the knobs that score best
on ``--corpus N`` homes of the release-like synthetic corpus (which hold every dev
home out; ``examples/selros_release.yaml`` ships them) and the recipe as it is. With
``--cassette`` a recorded LLM's answers (prompts v1) are run through the merger
too. Writes the tables into docs/semantic.md between its results markers.

    nice .venv/bin/python benchmarks/semantic_release.py [--data DIR] [--doc docs/semantic.md]
        [--cassette ../shared/data/llm/selros30-dev-v1.cassette.json]
"""

from __future__ import annotations

import argparse
import json
import itertools
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from selros_core import SemanticInfo, Transcript
from selros_core.mapio import read_label_image
from selros_core.merge import AdjacencyMerger
from selros_core.metrics import segmentation_metrics, semantic_accuracy
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe
from selros_core.registry import default_registry
from selros_datasets.release import read_release_home, release_home_ids
from selros_environments.fit_detector import release_kind
from selros_semantic import fit_joins
from selros_semantic.crossval import best_candidate, cross_validate, stratified_folds
from selros_semantic.fit_joins import Home, load_homes, true_rooms
from selros_semantic.labeler import HierarchicalLabeler

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "selros30-dev"
HOUSES = ROOT.parent / "shared" / "data" / "procthor"
RECIPE = ROOT / "examples" / "selros_release.yaml"
START, END = "<!-- results:start -->", "<!-- results:end -->"

# The knobs fitted by cross-validation: stage -> param -> values tried. Every
# combination is one candidate. The recipe's own values need not be in the grid.
KNOBS: dict[str, dict[str, list[Any]]] = {
    "backend": {"area_scale_power": [0.0, 0.5, 1.0], "own_labels_per_room": [0.0, 10.0, 14.0, 20.0]},
    "merger": {"fragment_m2": [0.5, 1.0, 2.5], "wide_border_share": [0.75, 1.0], "first_guesses": [True, False],
               "shared_objects": [0.0, 0.2, 0.3, 0.4]},
}
ALLOWED_DROP = 0.05


def home_kind(home_id: str) -> str:
    """The release's layout variant of a home: homes 21-30 write their centres' colours in double brackets."""
    return {"02m": "single-bracket centres", "025m": "double-bracket centres"}[release_kind(home_id)]


def release_homes(data: Path, pipeline: Pipeline) -> list[Home]:
    return load_homes((read_release_home(data, h) for h in release_home_ids(data)), pipeline, home_kind)


def corpus_homes(count: int, pipeline: Pipeline) -> list[Home]:
    """The first ``count`` homes of the release-like synthetic corpus (``release-like:COUNT``, seed 0, 0.02 m), drawn
    from the simulator and the ProcTHOR houses beside the dev data, as its detector model was fitted."""
    return fit_joins.corpus_homes(count, str(HOUSES), pipeline, resolution=0.02)


def authors_output(home: Home) -> np.ndarray | None:
    """The authors' own SeLRoS output of a release home, when the release has one."""
    path = home.meta.get("selros_output")
    return read_label_image(path, 50) if path else None


def oracle_merge(labels: np.ndarray, gt: np.ndarray) -> np.ndarray:
    """Join exactly the segments whose largest overlap is the same ground-truth room."""
    lookup = np.arange(int(labels.max()) + 1)
    for seg, room in true_rooms(labels, gt).items():
        if room:
            lookup[seg] = labels.max() + 1 + room
    return lookup[labels]


def candidates(recipe: dict) -> list[dict[str, dict[str, Any]]]:
    """Every combination of ``KNOBS``, each laid over the recipe's backend and merger params."""
    names = [(stage, name) for stage, knobs in KNOBS.items() for name in knobs]
    grid = itertools.product(*(KNOBS[stage][name] for stage, name in names))
    result = []
    for values in grid:
        params = {stage: dict((recipe.get(stage) or {}).get("params", {})) for stage in KNOBS}
        for (stage, name), value in zip(names, values):
            params[stage][name] = value
        result.append(params)
    return result


@dataclass
class Labelled:
    """One home's labels, the seconds they took and their accuracy on the segments of S."""

    semantic: SemanticInfo
    seconds: float
    accuracy: dict


def label_home(home: Home, labeler: HierarchicalLabeler, backend) -> Labelled:
    """The labels of one home's segments (the merger does not change them, so candidates that differ only in the
    merger share them)."""
    start = time.perf_counter()
    semantic = labeler.label(home.facts, backend, Transcript()).with_object_lists(home.facts)
    seconds = time.perf_counter() - start
    return Labelled(semantic, seconds, semantic_accuracy(home.gt.labels, home.gt.types, home.labels, semantic.labels))


def run_home(home: Home, merger: AdjacencyMerger, labelled: Labelled) -> dict:
    """S' of one home and its scores (IoU, MSIoU, accuracy of the S and S' labels, seconds)."""
    semantic = labelled.semantic
    start = time.perf_counter()
    merged, mapping = merger.merge(home.labels, semantic, home.rooms)
    seconds = labelled.seconds + time.perf_counter() - start
    room_labels: dict[int, str] = {}
    for seg, room in sorted(mapping.items()):
        room_labels.setdefault(room, semantic.labels[seg])
    return segmentation_metrics(home.gt.labels, merged) | {
        "acc_s": labelled.accuracy,
        "acc_s2": semantic_accuracy(home.gt.labels, home.gt.types, merged, room_labels),
        "seconds": seconds}


def objective(row: dict, base: dict) -> float:
    """What a candidate is fitted to on a home: gain of IoU and MSIoU over S plus the accuracy of the S labels,
    less what the IoU falls more than ``ALLOWED_DROP`` below that of S."""
    gain = row["iou"] - base["iou"]
    return gain + (row["msiou"] - base["msiou"]) + row["acc_s"]["accuracy"] - max(0.0, -gain - ALLOWED_DROP)


def score_table(homes: list[Home], grid: list[dict], recipe, labeler) -> dict[int, dict[str, dict]]:
    """Scores of every candidate on every home."""
    registry = default_registry()
    table: dict[int, dict[str, dict]] = {}
    labelled: dict[str, dict[str, Labelled]] = {}  # backend params -> home -> labels
    for index, params in enumerate(grid):
        key = json.dumps(params["backend"], sort_keys=True)
        if key not in labelled:
            backend = registry.create("backend", recipe.backend.name, params["backend"])
            labelled[key] = {home.id: label_home(home, labeler, backend) for home in homes}
        merger = registry.create("merger", recipe.merger.name, params["merger"])
        table[index] = {home.id: run_home(home, merger, labelled[key][home.id]) for home in homes}
    return table


def evaluate(data: Path, recipe_path: Path, cassette: Path | None, corpus: int = 0) -> dict:
    recipe = load_recipe(recipe_path)
    recipe_dict = recipe.model_dump(mode="json")
    pipeline = Pipeline.from_recipe(recipe)
    homes = release_homes(data, pipeline)
    registry = default_registry()
    labeler = pipeline.labeler
    rows: dict[str, dict[str, dict]] = {h.id: {} for h in homes}
    for home in homes:
        rows[home.id]["input"] = segmentation_metrics(home.gt.labels, home.labels)
        rows[home.id]["oracle"] = segmentation_metrics(home.gt.labels, oracle_merge(home.labels, home.gt.labels))
        authors = authors_output(home)
        if authors is not None:
            rows[home.id]["authors"] = segmentation_metrics(home.gt.labels, authors)
        rows[home.id]["recipe"] = run_home(home, pipeline.merger, label_home(home, labeler, pipeline.backend))

    grid = candidates(recipe_dict)
    table = score_table(homes, grid, recipe, labeler)
    ids = [h.id for h in homes]
    folds = stratified_folds({h.id: h.kind for h in homes})
    cv = cross_validate(ids, len(grid), lambda c, h: objective(table[c][h], rows[h]["input"]), folds)
    for home_id, row in cv.held_out(table).items():
        rows[home_id]["cv"] = row
        rows[home_id]["in_sample"] = table[cv.in_sample][home_id]

    corpus_fit = None
    if corpus:
        synthetic = corpus_homes(corpus, pipeline)
        corpus_table = score_table(synthetic, grid, recipe, labeler)
        corpus_base = {h.id: segmentation_metrics(h.gt.labels, h.labels) for h in synthetic}
        corpus_scores = np.array([[objective(corpus_table[c][h.id], corpus_base[h.id]) for h in synthetic]
                                  for c in range(len(grid))])
        pick = best_candidate(corpus_scores, range(len(synthetic)))
        corpus_fit = {"pick": pick, "homes": len(synthetic),
                      "kinds": sorted({h.kind for h in synthetic}),
                      "corpus_rows": {h.id: {"input": corpus_base[h.id], "fit": corpus_table[pick][h.id],
                                             "in_sample": corpus_table[cv.in_sample][h.id]} for h in synthetic}}
        for home_id in rows:
            rows[home_id]["corpus"] = table[pick][home_id]

    if cassette is not None:
        replay = registry.create("backend", "replay", {"path": str(cassette)})
        v1 = HierarchicalLabeler(HierarchicalLabeler.Params(mode="selros", prompt_version="v1", max_retries=2))
        paper_merge = registry.create("merger", recipe.merger.name, {"evidence": False})
        for home in homes:
            labelled = label_home(home, v1, replay)
            rows[home.id]["llm_paper_merge"] = run_home(home, paper_merge, labelled)
            fitted = registry.create("merger", recipe.merger.name, grid[cv.chosen[home.id]]["merger"])
            rows[home.id]["llm"] = run_home(home, fitted, labelled)
    return {"rows": rows, "grid": grid, "cv": cv, "kinds": {h.id: h.kind for h in homes}, "folds": folds,
            "corpus": corpus_fit}


def summarise(rows: dict[str, dict], homes: list[str]) -> dict:
    summary = {}
    methods = sorted({m for h in homes for m in rows[h]})
    for method in methods:
        present = [h for h in homes if method in rows[h]]
        entry = {"iou": statistics.mean(rows[h][method]["iou"] for h in present),
                 "msiou": statistics.mean(rows[h][method]["msiou"] for h in present)}
        if "acc_s" in rows[present[0]][method]:
            for key in ("acc_s", "acc_s2"):
                entry[key] = (sum(rows[h][method][key]["correct"] for h in present)
                              / sum(rows[h][method][key]["judged"] for h in present))
            entry["ms"] = 1000 * statistics.mean(rows[h][method]["seconds"] for h in present)
            entry["worst_drop"] = max(rows[h]["input"]["iou"] - rows[h][method]["iou"] for h in present)
            entry["worse_homes"] = [h for h in present if rows[h][method]["iou"] < rows[h]["input"]["iou"] - 1e-9]
        summary[method] = entry
    return summary


def pct(value: float) -> str:
    return f"{100 * value:.1f}"


def signed(value: float) -> str:
    return f"{100 * value:+.1f}"


NAMES = {"input": "VRF input S (authors' segmentation)", "authors": "authors' SeLRoS output (their LLM)",
         "cv": "offline reasoner, knobs fitted leave-one-home-out",
         "in_sample": "offline reasoner, knobs fitted on all these homes (in-sample)",
         "corpus": "**offline reasoner, knobs fitted on the synthetic corpus (every dev home held out; shipped)**",
         "recipe": "offline reasoner, `examples/selros_release.yaml` as it is",
         "llm_paper_merge": "recorded LLM, prompts v1, paper's merge (equal labels)",
         "llm": "recorded LLM, prompts v1, evidence merge (merger knobs fitted leave-one-home-out)",
         "oracle": "oracle merge of S (upper bound of merging)"}


def knob_text(params: dict[str, dict[str, Any]], reference: dict[str, dict[str, Any]] | None = None) -> str:
    """The knobs of a candidate, or only those that differ from ``reference``."""
    shown = [f"{stage}.{name}={params[stage][name]}" for stage, knobs in KNOBS.items() for name in knobs
             if reference is None or params[stage][name] != reference[stage][name]]
    return ", ".join(shown) if shown or reference is None else "as in-sample"


def tables(result: dict, data: Path) -> str:
    rows, grid, cv = result["rows"], result["grid"], result["cv"]
    out = [f"Measured on `{data.name}` ({len(rows)} homes) by `benchmarks/semantic_release.py`; "
           f"{len(grid)} candidate knob settings, leave-one-home-out.", ""]
    groups = {"all homes": sorted(rows)}
    for kind in sorted(set(result["kinds"].values())):
        groups[f"{kind} ({', '.join(h for h in sorted(rows) if result['kinds'][h] == kind)})"] = \
            [h for h in sorted(rows) if result["kinds"][h] == kind]
    for title, homes in groups.items():
        summary = summarise(rows, homes)
        out += [f"{title}:", "",
                "| method | IoU | MSIoU | accuracy of S labels | accuracy of S' labels | ms per home "
                "| largest IoU drop below S | homes below S |", "|---|---:|---:|---:|---:|---:|---:|---|"]
        for method in ["input", "authors", "cv", "in_sample", "corpus", "recipe", "llm_paper_merge", "llm", "oracle"]:
            if method not in summary:
                continue
            s = summary[method]
            if "acc_s" in s:
                out.append(f"| {NAMES[method]} | {pct(s['iou'])} | {pct(s['msiou'])} | {pct(s['acc_s'])} "
                           f"| {pct(s['acc_s2'])} | {s['ms']:.1f} | {pct(max(s['worst_drop'], 0))} "
                           f"| {', '.join(s['worse_homes']) or 'none'} |")
            else:
                out.append(f"| {NAMES[method]} | {pct(s['iou'])} | {pct(s['msiou'])} | — | — | — | — | — |")
        out.append("")
    out += [f"In-sample knobs: {knob_text(grid[cv.in_sample])}.", ""]
    corpus = result["corpus"]
    if corpus:
        summary = summarise(corpus["corpus_rows"], sorted(corpus["corpus_rows"]))
        out += [f"Knobs fitted on {corpus['homes']} homes of the synthetic corpus (`release-like:{corpus['homes']}`, "
                f"kinds {', '.join(corpus['kinds'])}): {knob_text(grid[corpus['pick']])}. On the corpus: S "
                f"{pct(summary['input']['iou'])} / {pct(summary['input']['msiou'])}, S' with those knobs "
                f"{pct(summary['fit']['iou'])} / {pct(summary['fit']['msiou'])} ({pct(summary['fit']['acc_s'])} %), "
                f"S' with the dev homes' in-sample knobs {pct(summary['in_sample']['iou'])} / "
                f"{pct(summary['in_sample']['msiou'])} ({pct(summary['in_sample']['acc_s'])} %).", ""]
    out += [
            "Per home: IoU / MSIoU (%) of S, the change of IoU from S to S' (cross-validated, in-sample, "
            "recorded LLM with each merge), accuracy of the S labels (correct / judged segments, "
            "cross-validated) and the knobs the home was scored with (fitted without it; only those that differ "
            "from the in-sample ones):", "",
            "| home | S | S' (cross-validated) | ΔIoU cv | ΔIoU in-sample | ΔIoU LLM, paper merge "
            "| ΔIoU LLM, evidence merge | oracle | authors | accuracy S (cv) | knobs fitted without the home |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for home_id, row in sorted(rows.items()):
        base = row["input"]["iou"]
        delta = [signed(row[m]["iou"] - base) if m in row else "—"
                 for m in ("cv", "in_sample", "llm_paper_merge", "llm")]
        cells = [f"{pct(row[m]['iou'])} / {pct(row[m]['msiou'])}" if m in row else "—"
                 for m in ("input", "cv")]
        extra = [f"{pct(row[m]['iou'])} / {pct(row[m]['msiou'])}" if m in row else "—" for m in ("oracle", "authors")]
        acc = row["cv"]["acc_s"]
        out.append(f"| {home_id} | {' | '.join(cells)} | {' | '.join(delta)} | {' | '.join(extra)} "
                   f"| {acc['correct']}/{acc['judged']} | {knob_text(grid[cv.chosen[home_id]], grid[cv.in_sample])} |")
    return "\n".join(out)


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
    parser.add_argument("--recipe", type=Path, default=RECIPE, help="recipe whose stages are run (default: %(default)s)")
    parser.add_argument("--cassette", type=Path, default=None, help="replay cassette of an LLM's answers to prompts v1")
    parser.add_argument("--corpus", type=int, default=0, help="also fit the knobs on this many homes of the "
                        "release-like synthetic corpus and score the dev homes with them")
    parser.add_argument("--doc", type=Path, default=None, help="Markdown file to update (e.g. docs/semantic.md)")
    args = parser.parse_args(argv)
    if not args.data.is_dir():
        print(f"release directory {args.data} does not exist; pass --data DIR", file=sys.stderr)
        return 2
    result = evaluate(args.data, args.recipe, args.cassette, args.corpus)
    text = tables(result, args.data)
    print(text)
    if args.doc:
        write_doc(args.doc, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
