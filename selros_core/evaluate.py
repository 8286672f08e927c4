"""``selros eval``: run recipes over every home of a dataset, in parallel, and score them.

Work is one job per (recipe, home). A job is a small dict naming the recipe, the
dataset reader and the home id; the worker loads the home itself, runs the
pipeline, writes the run's files into the home's folder and returns a small
summary, so memory stays flat however many homes there are. Jobs run in-process
(``workers=1``), on a local process pool (default) or on a Ray cluster
(``executor="ray"``, see :mod:`selros_core.executors`); the tables and plots are
:mod:`selros_core.report`.

Layout of the output directory (one recipe)::

    DIR/metrics.json          {"mean": {...}, "homes": {id: {...}}, "failed": {id: error}}
    DIR/results.md            Markdown table (methods as columns) and per-home scores
    DIR/per_home.png          per-home IoU / MSIoU bars per method
    DIR/iou_vs_segments.png   IoU against number of segments
    DIR/<home id>/            the files of ``selros run`` plus score.json

With several recipes every recipe gets ``DIR/<recipe name>/`` holding its own
``metrics.json`` and home folders; ``DIR/metrics.json`` then holds every method.

A home folder is finished when its ``score.json`` exists (written last, after the
run's files); ``resume`` keeps finished homes of the same recipe and dataset. On a
Ray cluster every node needs the same packages and must see the dataset path and
the output directory at the same place (a shared file system).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import sys
import threading
import time
import traceback
from collections import Counter
from pathlib import Path
from typing import Any, Iterable

from .errors import SelrosError
from .executors import EXECUTORS, plugin_modules, run_in_process, start_fork_server
from .limits import limit, over_limit
from .outputs import check_writable, write_json
from .progress import Progress
from .recipe import Recipe, apply_overrides, load_recipe
from .registry import default_registry
from .report import import_plotting, markdown_table, mean_scores, write_plots

log = logging.getLogger("selros.eval")

SCORE_FILE = "score.json"
RUN_FILES = ("segmentation.png", "improved.png", "semantic.json")
DATASET_PREFIX = "dataset."


def _fingerprint(recipe: dict[str, Any], dataset: dict[str, Any]) -> str:
    text = json.dumps({"recipe": recipe, "dataset": dataset}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


_pipelines: dict[str, Any] = {}
_readers: dict[str, Any] = {}


def _pipeline_key(recipe: dict[str, Any]) -> str:
    return json.dumps(recipe, sort_keys=True)


def _cached_pipeline(recipe: dict[str, Any]):
    from .pipeline import Pipeline

    key = _pipeline_key(recipe)
    if key not in _pipelines:
        _pipelines[key] = Pipeline.from_recipe(Recipe.model_validate(recipe))
    return _pipelines[key]


def _cached_reader(dataset: dict[str, Any]):
    key = json.dumps([dataset["kind"], dataset["params"]], sort_keys=True)
    if key not in _readers:
        _readers[key] = default_registry().create("dataset", dataset["kind"], dataset["params"], where="dataset")
    return _readers[key]


def home_summary(result) -> dict[str, Any]:
    """The per-home entry of metrics.json from a run with ground truth.

    IoU / MSIoU / precision / recall and counts are those of the final
    segmentation S'; ``input_iou`` / ``input_msiou`` those of the input
    segmentation S. Semantic accuracy is scored only when the recipe labels
    segments and the ground truth has room types; segments whose ground-truth room
    has no type are not judged. ``accuracy`` scores the labels of S,
    ``accuracy_improved`` those of S'.
    """
    metrics = result.metrics
    before, after = metrics["input"], metrics["improved"]
    summary: dict[str, Any] = {
        "iou": after["iou"], "msiou": after["msiou"], "precision": after["precision"], "recall": after["recall"],
        "input_iou": before["iou"], "input_msiou": before["msiou"],
        "gt_rooms": after["gt_rooms"], "segments": before["segments"], "rooms": after["segments"],
        "over_segmented": after["over_segmented"], "under_segmented": after["under_segmented"],
    }
    for name, key in (("input", "accuracy"), ("improved", "accuracy_improved")):
        counted = metrics["semantic"][name]
        correct, judged = counted["correct"], counted["judged"]
        summary[key] = correct / judged if judged else None
        summary[f"{key}_counts"] = [correct, judged]
    summary["segmentation"] = "given" if result.scene.segmentation is not None else "segmenter"
    if result.scene.skipped:
        summary["skipped"] = list(result.scene.skipped)
    if result.semantic.warnings:
        summary["warnings"] = list(result.semantic.warnings)
    return summary


def evaluate_home(job: dict[str, Any]) -> dict[str, Any]:
    """Load one home, run one recipe on it, write its files; never raises.

    Returns ``{"key", "home", "summary"}`` on success, ``{"key", "home", "error"}``
    when the home could not be evaluated.
    """
    from .outputs import write_outputs

    started = time.perf_counter()
    home = job["home"]
    try:
        reader = _cached_reader(job["dataset"])
        scene = reader.load(job["dataset"]["location"], home)
        if scene.ground_truth is None:
            reason = "; ".join(scene.skipped) or "the dataset reader gave no ground truth"
            raise SelrosError(f"home {home} has no ground truth to score against: {reason}")
        pipeline = _cached_pipeline(job["recipe"])
        result = pipeline.run(scene)
        summary = home_summary(result)
        summary["seconds"] = round(time.perf_counter() - started, 4)
        out = Path(job["out"])
        write_outputs(result, out)
        write_json(out / SCORE_FILE, {"fingerprint": job["fingerprint"], "summary": summary})
        return {"key": job["key"], "home": home, "summary": summary}
    except SelrosError as error:
        return {"key": job["key"], "home": home, "error": str(error)}
    except Exception as error:  # one broken home must not stop the others
        log.debug("home %s failed:\n%s", home, traceback.format_exc())
        origin = traceback.extract_tb(error.__traceback__)[-1]
        where = f" (at {Path(origin.filename).name}:{origin.lineno})"
        source = f"{error.selros_source} raised " if hasattr(error, "selros_source") else ""
        return {"key": job["key"], "home": home, "error": f"{source}{type(error).__name__}: {error}{where}"}


def finished_summary(out: Path, fingerprint: str) -> dict[str, Any] | None:
    """The stored summary of a home folder finished by the same recipe and dataset, else None."""
    try:
        stored = json.loads((out / SCORE_FILE).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(stored, dict) or stored.get("fingerprint") != fingerprint:
        return None
    if not all((out / name).is_file() for name in RUN_FILES):
        return None
    return stored.get("summary")


def parse_dataset(dataset: str) -> tuple[str, str]:
    """Split ``KIND:PATH`` (``generated:100``, ``selros-release:DIR``, ...) into kind and location."""
    kind, sep, location = dataset.partition(":")
    if not sep or not kind or not location:
        known = ", ".join(default_registry().names("dataset")) or "none installed"
        raise SelrosError(f"--dataset {dataset!r} is not of the form KIND:PATH (e.g. selros-release:DIR, "
                          f"generated:100); known dataset kinds: {known}")
    if Path(location).exists():
        location = str(Path(location).resolve())
    return kind, location


def split_overrides(overrides: Iterable[str]) -> tuple[dict[str, Any], list[str]]:
    """``dataset.KEY=VALUE`` overrides are the dataset reader's params; the others go to every recipe."""
    dataset_items, recipe_items = [], []
    for item in overrides:
        if item.startswith(DATASET_PREFIX):
            dataset_items.append(item[len(DATASET_PREFIX):])
        else:
            recipe_items.append(item)
    return apply_overrides({}, dataset_items), recipe_items


def _worker_count(workers: int | None, jobs: int) -> int:
    if workers is None:
        available = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
        return max(1, min(available, jobs))
    if workers < 1:
        raise SelrosError(f"--workers must be at least 1 (1 runs the homes in this process), got {workers}")
    return min(workers, jobs)


def run_eval(recipes: list[Path], dataset: str, out_dir: Path, overrides: list[str], executor: str = "process",
             workers: int | None = None, address: str | None = None, resume: bool = False,
             progress: bool = True) -> dict[str, Any]:
    """Run every recipe on every home of a dataset and score them.

    Parameters
    ----------
    recipes : recipe files; several produce one comparison table (methods as columns)
    dataset : ``KIND:PATH``; ``KIND`` is a dataset plugin (``selros plugins``)
    out_dir : output directory (see the module docstring for its layout)
    overrides : ``dotted.key=value``; keys starting with ``dataset.`` set the reader's
        params (``dataset.seed=3``), the others apply to every recipe
    executor : ``process`` (local process pool) or ``ray``
    workers : parallel homes (default: the number of cores); 1 runs in this process,
        which also sees plugins registered in-process
    address : Ray cluster address (``executor="ray"``; default: start a local instance)
    resume : keep homes whose folder holds a finished score of the same recipe and dataset
    progress : draw a progress bar with throughput on a terminal (never when piped)

    Returns
    -------
    The content of ``out_dir/metrics.json``.

    Raises
    ------
    SelrosError
        Before any work for a bad recipe, dataset or output directory; after
        writing metrics.json when every home failed.
    """
    from .pipeline import Pipeline

    if not recipes:
        raise SelrosError("give at least one recipe to evaluate")
    if executor not in EXECUTORS:
        raise SelrosError(f"unknown executor {executor!r}; valid executors: {', '.join(EXECUTORS)}")
    if address and executor != "ray":
        raise SelrosError("--address is the address of a Ray cluster; use it with --executor ray")
    out_dir = Path(out_dir)
    kind, location = parse_dataset(dataset)
    dataset_params, recipe_overrides = split_overrides(overrides)
    loaded = [load_recipe(path, recipe_overrides) for path in recipes]
    names = [recipe.name for recipe in loaded]
    duplicates = sorted({name for name in names if names.count(name) > 1})
    if duplicates:
        raise SelrosError(f"several recipes are named {', '.join(duplicates)}; give each recipe a distinct "
                          "name: (or file name) so their results do not overwrite each other")
    recipe_data = [recipe.model_dump(mode="json") for recipe in loaded]
    if executor == "process" and workers != 1:
        start_fork_server(plugin_modules(recipe_data, kind))
    _pipelines.clear()
    _readers.clear()
    for path, recipe, data in zip(recipes, loaded, recipe_data):  # every plugin and parameter checked first
        try:
            _pipelines[_pipeline_key(data)] = Pipeline.from_recipe(recipe)
        except SelrosError as error:
            raise SelrosError(f"recipe {path}: {error}") from None
    reader = _cached_reader({"kind": kind, "params": dataset_params})
    home_ids = reader.home_ids(location)
    if not home_ids:
        raise SelrosError(f"dataset {dataset} holds no homes")
    if len(home_ids) > limit("homes"):
        raise over_limit("homes", f"dataset {dataset} holds {len(home_ids):,} homes")
    repeated = sorted(home for home, times in Counter(home_ids).items() if times > 1)
    if repeated:
        raise SelrosError(f"dataset {dataset} lists the home ids {', '.join(repeated[:5])} more than once; "
                          "every home needs its own id (it names the home's output folder)")
    check_writable(out_dir)
    dataset_job = {"kind": kind, "location": location, "params": dataset_params}

    jobs, reused = [], []
    for recipe, data in zip(loaded, recipe_data):
        fingerprint = _fingerprint(data, dataset_job)
        base = out_dir if len(loaded) == 1 else out_dir / recipe.name
        for home in home_ids:
            job = {"key": f"{recipe.name}/{home}", "recipe": data,
                   "dataset": dataset_job, "home": home, "out": str(base / home), "fingerprint": fingerprint}
            summary = finished_summary(base / home, fingerprint) if resume else None
            if summary is not None:
                reused.append({"key": job["key"], "home": home, "summary": summary})
            else:
                jobs.append(job)

    count = 1 if not jobs else _worker_count(workers, len(jobs))
    run = run_in_process if count == 1 and executor == "process" else EXECUTORS[executor]
    if executor == "ray":
        count = workers  # None: as many as the cluster has CPUs
    plotting = threading.Thread(target=import_plotting, daemon=True)  # while the homes run
    plotting.start()
    started = time.perf_counter()
    bar = Progress(len(jobs), label=f"eval {len(loaded)}x{len(home_ids)}", enabled=None if progress else False)
    outcomes: dict[str, dict[str, Any]] = {outcome["key"]: outcome for outcome in reused}
    for outcome in run(jobs, count, address, evaluate_home) if jobs else ():
        outcomes[outcome["key"]] = outcome
        bar.advance(outcome["home"], failed="error" in outcome)
        if "error" in outcome:
            which = outcome["key"] if len(loaded) > 1 else outcome["home"]
            print(f"selros: home {which} failed: {outcome['error']}", file=sys.stderr)
    elapsed = time.perf_counter() - started

    methods: dict[str, dict[str, Any]] = {}
    for recipe in loaded:
        homes, failed = {}, {}
        for home in home_ids:
            outcome = outcomes[f"{recipe.name}/{home}"]
            if "error" in outcome:
                failed[home] = outcome["error"]
            else:
                homes[home] = outcome["summary"]
        methods[recipe.name] = {"recipe": recipe.name, "description": recipe.description, "dataset": dataset,
                                "mean": mean_scores(homes), "homes": homes, "failed": failed}
    document = next(iter(methods.values())) if len(loaded) == 1 else {"dataset": dataset, "methods": methods}
    document["elapsed_s"] = round(elapsed, 3)
    document["reused_homes"] = len(reused)
    table = markdown_table(methods, dataset)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        for name, method in methods.items() if len(loaded) > 1 else ():
            write_json(out_dir / name / "metrics.json", method)
        write_json(out_dir / "metrics.json", document)
        (out_dir / "results.md").write_text(table)
        plotting.join()
        write_plots(methods, out_dir)
    except OSError as error:  # a full disk: the homes written so far are complete and kept
        raise SelrosError(f"could not write the evaluation report to {out_dir}: {error.strerror or error}; "
                          "the homes' folders written before are complete (rerun with --resume)") from None

    print(table)
    scored = sum(len(m["homes"]) for m in methods.values())
    failed = sum(len(m["failed"]) for m in methods.values())
    rate = len(jobs) / elapsed if elapsed > 0 and jobs else 0.0
    print(f"{scored} home runs scored ({len(reused)} reused, {failed} failed) in {elapsed:.1f} s "
          f"({rate:.2f} homes/s) -> {out_dir}")
    if scored == 0:
        first = next(error for m in methods.values() for error in m["failed"].values())
        raise SelrosError(f"every home failed, so nothing was scored (see {out_dir / 'metrics.json'}); "
                          f"first error: {first}")
    return document
