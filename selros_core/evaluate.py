"""``selros eval``: run recipes over every home of a dataset, in parallel, and score them.

Work is one job per (recipe, home). A job is a small dict naming the recipe, the
dataset reader and the home id; the worker loads the home itself, runs the
pipeline, writes the run's files into the home's folder and returns a small
summary, so memory stays flat however many homes there are. Jobs run in-process
(``workers=1``), on a local process pool (default) or on a Ray cluster
(``executor="ray"``).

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
from typing import Any, Callable, Generator, Iterable, Iterator

from .errors import SelrosError
from .progress import Progress
from .recipe import Recipe, apply_overrides, load_recipe
from .registry import default_registry

log = logging.getLogger("selros.eval")

SCORE_FILE = "score.json"
RUN_FILES = ("segmentation.png", "improved.png", "semantic.json")
DATASET_PREFIX = "dataset."
SUMMARY_METRICS = ("iou", "msiou", "precision", "recall", "input_iou", "input_msiou")
WORKER_DIED = "the worker process died while running this home (out of memory or a crash in native code)"


# ----------------------------------------------------------------------------- jobs and workers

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


def home_summary(result, labelled: bool) -> dict[str, Any]:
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
        correct, judged = (counted["correct"], counted["judged"]) if labelled else (0, 0)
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
    from .pipeline import write_outputs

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
        summary = home_summary(result, labelled=job["recipe"].get("labeler") is not None)
        summary["seconds"] = round(time.perf_counter() - started, 4)
        out = Path(job["out"])
        write_outputs(result, out)
        _write_json_atomic(out / SCORE_FILE, {"fingerprint": job["fingerprint"], "summary": summary})
        return {"key": job["key"], "home": home, "summary": summary}
    except SelrosError as error:
        return {"key": job["key"], "home": home, "error": str(error)}
    except Exception as error:  # one broken home must not stop the others
        log.debug("home %s failed:\n%s", home, traceback.format_exc())
        origin = traceback.extract_tb(error.__traceback__)[-1]
        where = f" (at {Path(origin.filename).name}:{origin.lineno})"
        return {"key": job["key"], "home": home, "error": f"{type(error).__name__}: {error}{where}"}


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


# ----------------------------------------------------------------------------- executors

def _run_in_process(jobs: list[dict[str, Any]], workers: int, address: str | None) -> Iterator[dict[str, Any]]:
    for job in jobs:
        yield evaluate_home(job)


def _plugin_modules(recipes: list[dict[str, Any]], dataset_kind: str) -> list[str]:
    """Modules of the pipeline, of every plugin the recipes use and of the dataset reader."""
    registry = default_registry()
    modules = {"selros_core.pipeline", registry.spec("dataset", dataset_kind).target.partition(":")[0]}
    for recipe in recipes:
        for kind in ("segmenter", "detector", "interpreter", "labeler", "backend", "merger"):
            config = recipe.get(kind)
            if config is not None and (kind != "backend" or recipe.get("labeler") is not None):
                modules.add(registry.spec(kind, config["name"]).target.partition(":")[0])
    return sorted(modules)


def _start_fork_server(modules: list[str]) -> None:
    """Start the fork server now, importing these modules once for all workers, while this process goes on."""
    import multiprocessing
    from multiprocessing import forkserver

    if "forkserver" in multiprocessing.get_all_start_methods():
        multiprocessing.get_context("forkserver").set_forkserver_preload(modules)
        forkserver.ensure_running()


def _worker_context():
    """Workers fork from the fork server (spawned where there is no fork)."""
    import multiprocessing

    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    return multiprocessing.get_context(method)


def _init_worker() -> None:
    """Homes run in parallel processes: keep OpenCV to one thread per worker."""
    import cv2

    cv2.setNumThreads(1)


def _run_process_pool(jobs: list[dict[str, Any]], workers: int, address: str | None,
                      task: Callable[[dict[str, Any]], dict[str, Any]] = evaluate_home) -> Iterator[dict[str, Any]]:
    """Jobs on a pool of spawned processes, at most two in flight per worker; ``task`` runs one job.

    When a worker process dies, every home in flight then is a suspect: the other homes go
    on on a new pool, then each suspect runs again alone, so that only a home that kills
    its worker on its own is reported failed.
    """
    queue = list(reversed(jobs))
    suspects: list[dict[str, Any]] = []
    while queue:
        suspects += yield from _pool_pass(queue, workers, task)
    for job in suspects:
        if (yield from _pool_pass([job], 1, task)):
            yield {"key": job["key"], "home": job["home"], "error": WORKER_DIED}


def _pool_pass(queue: list[dict[str, Any]], workers: int,
               task: Callable[[dict[str, Any]], dict[str, Any]]) -> Generator[dict[str, Any], None, list]:
    """Run jobs popped from ``queue`` on a new pool until it is empty or a worker dies.

    Yields the results; returns the jobs that were in flight when a worker died (none if none did).
    """
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    pool = ProcessPoolExecutor(max_workers=workers, mp_context=_worker_context(), initializer=_init_worker)
    in_flight: dict[Any, dict[str, Any]] = {}
    died: list[dict[str, Any]] = []
    try:
        while queue or in_flight:
            while queue and len(in_flight) < 2 * workers and not died:
                job = queue.pop()
                in_flight[pool.submit(task, job)] = job
            if not in_flight:
                break
            done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
            for future in done:
                job = in_flight.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    died.append(job)
    finally:
        pool.shutdown(wait=not died, cancel_futures=True)
    return died


def _check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fail fast when nothing listens at a ``host:port`` or ``ray://host:port`` address (Ray would retry for minutes)."""
    import socket

    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return  # "auto", "local" and other forms Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as error:
        raise SelrosError(f"no Ray cluster answers at {address} ({error.strerror or error}); start one with "
                          "`ray start --head` and pass the address it prints, or leave out --address for a "
                          "local Ray instance") from None


def _run_ray(jobs: list[dict[str, Any]], workers: int | None, address: str | None) -> Iterator[dict[str, Any]]:
    """Jobs as Ray tasks (one CPU each) on the cluster at ``address``, or on a local Ray instance."""
    try:
        import ray
    except ImportError:
        raise SelrosError("--executor ray needs the ray package; install it with "
                          "pip install 'selros-core[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        if address:
            _check_reachable(address)
        try:
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        except Exception as error:
            where = f"the Ray cluster at {address}" if address else "a local Ray instance"
            raise SelrosError(f"could not connect to {where}: {type(error).__name__}: {error}") from None
    try:
        remote = ray.remote(num_cpus=1, max_retries=1)(evaluate_home)
        capacity = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        queue = list(reversed(jobs))
        in_flight: dict[Any, dict[str, Any]] = {}
        while queue or in_flight:
            while queue and len(in_flight) < 2 * capacity:
                job = queue.pop()
                in_flight[remote.remote(job)] = job
            ready, _ = ray.wait(list(in_flight), num_returns=1)
            for ref in ready:
                job = in_flight.pop(ref)
                try:
                    yield ray.get(ref)
                except Exception as error:  # a worker crash surfaces here as a Ray error
                    yield {"key": job["key"], "home": job["home"], "error": f"Ray task failed: {type(error).__name__}"}
    finally:
        if started_here:
            ray.shutdown()


EXECUTORS: dict[str, Callable[..., Iterator[dict[str, Any]]]] = {"process": _run_process_pool, "ray": _run_ray}


# ----------------------------------------------------------------------------- aggregation and reports

def mean_scores(homes: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Means over scored homes; semantic accuracy over all judged segments of the dataset.

    ``accuracy`` is total correct / total judged segments (None when no segment
    could be judged), not a mean of per-home shares.
    """
    mean: dict[str, Any] = {}
    for name in SUMMARY_METRICS:
        values = [home[name] for home in homes.values()]
        mean[name] = sum(values) / len(values) if values else None
    for key in ("accuracy", "accuracy_improved"):
        correct = sum(home[f"{key}_counts"][0] for home in homes.values())
        judged = sum(home[f"{key}_counts"][1] for home in homes.values())
        mean[key] = correct / judged if judged else None
        mean[f"{key}_counts"] = [correct, judged]
    for name in ("segments", "rooms", "gt_rooms"):
        values = [home[name] for home in homes.values()]
        mean[name] = sum(values) / len(values) if values else None
    mean["homes"] = len(homes)
    return mean


def _percent(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.2f}"


TABLE_ROWS = (
    ("IoU", "iou", _percent), ("MSIoU", "msiou", _percent),
    ("semantic accuracy (S)", "accuracy", _percent), ("semantic accuracy (S')", "accuracy_improved", _percent),
    ("precision (Bormann)", "precision", _percent), ("recall (Bormann)", "recall", _percent),
    ("IoU of S (before merge)", "input_iou", _percent), ("MSIoU of S (before merge)", "input_msiou", _percent),
    ("segments per home (S)", "segments", lambda v: "–" if v is None else f"{v:.1f}"),
    ("rooms per home (S')", "rooms", lambda v: "–" if v is None else f"{v:.1f}"),
    ("ground-truth rooms per home", "gt_rooms", lambda v: "–" if v is None else f"{v:.1f}"),
)


SAME_WITHOUT_MERGE = {"input_iou": "iou", "input_msiou": "msiou", "rooms": "segments"}


def markdown_table(methods: dict[str, dict[str, Any]], dataset: str) -> str:
    """The comparison table (methods as columns, like the paper's Tables I and II) and per-home scores.

    Rows no method has a value for, and the before-merge rows when no method merged
    anything, are left out.
    """
    names = list(methods)
    header = "| | " + " | ".join(names) + " |\n|---|" + "---:|" * len(names) + "\n"
    lines = [f"Dataset `{dataset}`; scores in %.\n", header.rstrip("\n")]
    for title, key, show in TABLE_ROWS:
        values = [methods[n]["mean"].get(key) for n in names]
        if all(value is None for value in values):
            continue  # e.g. accuracy when no method labels segments
        if key in SAME_WITHOUT_MERGE and all(methods[n]["mean"][key] == methods[n]["mean"][SAME_WITHOUT_MERGE[key]]
                                             for n in names):
            continue  # no method merged anything: S = S'
        lines.append(f"| {title} | " + " | ".join(show(value) for value in values) + " |")
    lines.append("| homes scored / failed | " + " | ".join(
        f"{len(methods[n]['homes'])} / {len(methods[n]['failed'])}" for n in names) + " |")
    homes = sorted({home for n in names for home in (*methods[n]["homes"], *methods[n]["failed"])})
    lines += ["", "Per home, IoU / MSIoU of S' (%):", "", header.rstrip("\n")]
    for home in homes:
        cells = []
        for n in names:
            entry = methods[n]["homes"].get(home)
            cells.append(f"{_percent(entry['iou'])} / {_percent(entry['msiou'])}" if entry else "failed")
        lines.append(f"| {home} | " + " | ".join(cells) + " |")
    failures = [(n, home, error) for n in names for home, error in methods[n]["failed"].items()]
    if failures:
        lines += ["", "Failed homes:", ""]
        lines += [f"- {n} / {home}: {error}" for n, home, error in failures]
    return "\n".join(lines) + "\n"


def _import_plotting() -> None:
    import matplotlib.backends.backend_agg  # noqa: F401  (what Figure.savefig uses for PNG)
    import matplotlib.figure  # noqa: F401


def write_plots(methods: dict[str, dict[str, Any]], out_dir: Path) -> list[Path]:
    """``per_home.png`` (IoU and MSIoU bars per home and method) and ``iou_vs_segments.png``."""
    from matplotlib.figure import Figure

    names = list(methods)
    homes = sorted({home for n in names for home in methods[n]["homes"]})
    if not homes:
        return []
    width = 0.8 / len(names)
    figure = Figure(figsize=(min(16, 3 + 0.35 * len(homes) * len(names)), 6))
    axes = figure.subplots(2, 1, sharex=True)
    for axis, key, title in zip(axes, ("iou", "msiou"), ("IoU", "MSIoU")):
        for index, name in enumerate(names):
            values = [methods[name]["homes"].get(home, {}).get(key, 0.0) for home in homes]
            axis.bar([h + index * width for h in range(len(homes))], values, width, label=name)
        axis.set_ylabel(title)
        axis.set_ylim(0, 1)
    axes[0].legend(fontsize="small", ncol=min(4, len(names)))
    if len(homes) <= 60:
        axes[1].set_xticks([h + 0.4 - width / 2 for h in range(len(homes))], homes, rotation=90, fontsize="small")
    else:
        axes[1].set_xlabel(f"{len(homes)} homes")
        axes[1].set_xticks([])
    figure.tight_layout()
    per_home = out_dir / "per_home.png"
    figure.savefig(per_home, dpi=100)

    figure = Figure(figsize=(6, 4.5))
    axis = figure.subplots()
    for name in names:
        entries = list(methods[name]["homes"].values())
        axis.scatter([e["rooms"] for e in entries], [e["iou"] for e in entries], label=name, alpha=0.7, s=18)
    axis.set_xlabel("segments of the scored segmentation S'")
    axis.set_ylabel("IoU")
    axis.set_ylim(0, 1)
    axis.legend(fontsize="small")
    figure.tight_layout()
    scatter = out_dir / "iou_vs_segments.png"
    figure.savefig(scatter, dpi=100)
    return [per_home, scatter]


def _write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON through a temporary file, so a reader never sees half a file."""
    partial = path.with_name(f".{path.name}.partial")
    partial.write_text(json.dumps(data, indent=2, default=_plain) + "\n")
    partial.replace(path)


def _plain(value: Any) -> Any:
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


# ----------------------------------------------------------------------------- entry point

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
    from .pipeline import Pipeline, check_writable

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
    unsafe = [name for name in names if not name or name in (".", "..") or "/" in name or "\\" in name]
    if unsafe and len(loaded) > 1:
        raise SelrosError(f"recipe name {unsafe[0]!r} cannot name an output folder; use letters, digits, '-', '_' "
                          "or '.' (set name: in the recipe)")
    duplicates = sorted({name for name in names if names.count(name) > 1})
    if duplicates:
        raise SelrosError(f"several recipes are named {', '.join(duplicates)}; give each recipe a distinct "
                          "name: (or file name) so their results do not overwrite each other")
    recipe_data = [recipe.model_dump(mode="json") for recipe in loaded]
    if executor == "process" and workers != 1:
        _start_fork_server(_plugin_modules(recipe_data, kind))
    _pipelines.clear()
    _readers.clear()
    for recipe, data in zip(loaded, recipe_data):  # every plugin and parameter checked before any home runs
        _pipelines[_pipeline_key(data)] = Pipeline.from_recipe(recipe)
    reader = _cached_reader({"kind": kind, "params": dataset_params})
    home_ids = reader.home_ids(location)
    if not home_ids:
        raise SelrosError(f"dataset {dataset} holds no homes")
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
    run = _run_in_process if count == 1 and executor == "process" else EXECUTORS[executor]
    if executor == "ray":
        count = workers  # None: as many as the cluster has CPUs
    plotting = threading.Thread(target=_import_plotting, daemon=True)  # while the homes run
    plotting.start()
    started = time.perf_counter()
    bar = Progress(len(jobs), label=f"eval {len(loaded)}x{len(home_ids)}", enabled=None if progress else False)
    outcomes: dict[str, dict[str, Any]] = {outcome["key"]: outcome for outcome in reused}
    for outcome in run(jobs, count, address) if jobs else ():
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
    if len(loaded) == 1:
        document = next(iter(methods.values()))
    else:
        for name, method in methods.items():
            _write_json_atomic(out_dir / name / "metrics.json", method)
        document = {"dataset": dataset, "methods": methods}
    document["elapsed_s"] = round(elapsed, 3)
    document["reused_homes"] = len(reused)
    out_dir.mkdir(parents=True, exist_ok=True)
    _write_json_atomic(out_dir / "metrics.json", document)
    table = markdown_table(methods, dataset)
    (out_dir / "results.md").write_text(table)
    plotting.join()
    write_plots(methods, out_dir)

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
