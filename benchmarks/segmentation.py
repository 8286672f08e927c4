"""Benchmark of the geometric segmenters (issue 4) against the IPA C++ reference figures.

Runs every installed segmenter of ``selros-segmenters`` on

* the five Bormann et al. floor plans in ``../shared/data/ipa-maps`` (empty
  ``NAME.png`` and furnished ``NAME_furnitures.png``; free space = grey > 250;
  ground truth = the white regions of ``NAME_gt_segmentation.png`` between its
  black lines), 0.05 m/px;
* the free space of the SeLRoS release homes in ``../shared/data/selros30-dev``
  (non-black pixels of ``vrf/NN_segmented.png``; ground truth
  ``ground_truth/NN_ground_truth.png``), 0.02 m/px;

prints mean IoU / MSIoU over free pixels (SPEC.md section 3) and the median time
of the segmentation call alone, measures the peak memory of each segmenter on a
2000 x 2000 pixel map in a fresh process, and writes ``docs/segmentation.md``.

Regenerate the document (from the repository root)::

    nice .venv/bin/python benchmarks/segmentation.py

Issue 12: the thresholds of ``CV_GRIDS`` are cross-validated over the dev maps, generated
Bormann-like plans (``selros_segmenters.floorplans``) and homes (release and simulated);
the cross-validated figures are printed beside the in-sample ones.

Options: ``--only NAME`` (repeatable) runs a subset; ``--no-docs`` only prints;
``--no-cv`` skips the cross-validation; ``--set NAME.KEY=VALUE`` (repeatable) tries a
non-default parameter (and only prints).
"""

from __future__ import annotations

import argparse
import gc
import itertools
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import yaml
from selros_core.errors import SelrosError
from selros_core.mapio import read_label_image
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import OccupancyMap
from selros_segmenters.floorplans import CELLS, floorplan_corpus, generate_floorplan
from selros_segmenters.furniture import STATISTICS, furniture_statistics

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
IPA_MAPS = ("lab_a_scan", "lab_b_scan", "lab_ipa", "office_a", "office_b")
IPA_RESOLUTION = 0.05
HOME_RESOLUTION = 0.02
SEGMENTERS = ("morphological", "distance", "voronoi", "vrf")
# The IPA C++ ipa_room_segmentation figures quoted in issue 4 (same maps, IoU over
# free pixels, time of the segmentation call alone): empty IoU, furnished IoU, time.
IPA_REFERENCE = {
    "morphological": (58.7, 53.2, "~0.1 s"),
    "distance": (76.2, 63.0, "~0.15 s"),
    "voronoi": (82.6, 80.1, "~2.5-3 s"),
    "vrf": (78.5, 71.4, "33 s / 112 s median"),
}
HOME_REFERENCE = {"distance": "- / 59.8", "voronoi": "- / 61.3", "vrf": "60.2 / 64.8 (authors' VRF output)"}
# Issue 4's targets besides IoU at least the reference's on empty and furnished plans:
# median time below the reference's (VRF: ten times faster) and absolute limits.
TARGETS = {
    "morphological": {"median_s": (0.1, 0.1), "max_median_s": 0.2},
    "distance": {"median_s": (0.15, 0.15), "max_median_s": 0.2},
    "voronoi": {"median_s": (2.5, 2.5)},
    "vrf": {"median_s": (3.3, 11.2), "max_wall_s": 5.0, "homes_iou": 60.2},
}
MEMORY_LIMIT_MIB = 1024
MAX_FURNISHED_LOSS = 3.0
MEMORY_MAP_SIZE = 2000
GT_MIN_PIXELS = 50
TIMING_REPEATS = 3  # the fastest of three calls per map: the least disturbed by other work on shared cores
REPEAT_BELOW_S = 1.0  # slower calls are timed once
# Issue 12: the thresholds that furniture and room sizes act on are chosen by cross-validation over the
# dev maps, generated Bormann-like plans (selros_segmenters.floorplans), plain and furnished, and homes.
# Each fold holds out a fifth of the maps of every part (dev maps, generated plans, homes); a candidate's
# score is the mean over the parts of its mean IoU on the training folds.
CV_GRIDS = {
    # max_cell_opening_m 2.6 and jamb_tip_radius_m 0.35 were chosen in every fold before the corridor ridges
    "morphological": {"max_room_area_m2": [4.0, 6.0, 10.0], "free_standing_area_m2": [0.0, 2.0, 4.0],
                      "corridor_elongation": [0.0, 3.0], "corridor_min_width_m": [0.0, 0.8]},
    "distance": {"clutter_area_m2": [0.1, 0.25], "max_cell_opening_m": [0.0, 2.6],
                 "free_standing_area_m2": [0.0, 2.0, 4.0], "jamb_tip_radius_m": [0.0, 0.35]},
    # max_cell_opening_m 2.6, jamb_tip_radius_m 0.35 and free_standing_area_m2 4.0 were chosen in every fold of the
    # grids before minimum_stop_ratio (the last with all three: 36 candidates, 2300 s)
    "voronoi": {"straight_face_m": [0.0, 0.3, 0.5], "minimum_stop_ratio": [0.0, 1.5, 2.0]},
    # vrf's doorway and merge thresholds are cross-validated on homes by benchmarks/segmentation_homes.py
    "vrf": {"max_cell_opening_m": [0.0, 2.6], "jamb_tip_radius_m": [0.0, 0.35]},
}
# A parameter that has no effect while another is 0: such candidates are scored once, at its first grid value.
INERT_WHILE_OFF = {"jamb_tip_radius_m": "max_cell_opening_m", "corridor_min_width_m": "corridor_elongation"}
CV_FOLDS = 5
CORPUS_PLANS = 120
CELL_PLANS = 24  # plans of the floorplans generator's "cells" kind (rows of small cells open to aisles)
CORPUS_SEED = 1
SIMULATED_HOMES = 20
VRF_OFFICES = 10


@dataclass
class Case:
    group: str  # "empty", "furnished" or "homes"
    name: str
    free: np.ndarray
    gt: np.ndarray
    resolution: float
    unfiltered_gt: np.ndarray | None = None  # Bormann maps: every white region, specks included


def ipa_ground_truth(path: Path, min_pixels: int = GT_MIN_PIXELS) -> np.ndarray:
    """Rooms of a Bormann ground-truth image: 4-connected white regions between the black lines.

    Regions of fewer than ``min_pixels`` pixels are specks between anti-aliased line
    pixels (``lab_ipa`` has 268 of 1-20 pixels beside its 11 rooms), not rooms.
    """
    grey = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    count, labels, stats, _ = cv2.connectedComponentsWithStats((grey > 250).astype(np.uint8), connectivity=4,
                                                               ltype=cv2.CV_32S)
    is_room = stats[:, cv2.CC_STAT_AREA] >= min_pixels
    is_room[0] = False
    new_id = np.zeros(count, dtype=np.int32)
    new_id[is_room] = np.arange(1, int(is_room.sum()) + 1)
    return new_id[labels]


def ipa_cases(root: Path) -> list[Case]:
    cases = []
    for name in IPA_MAPS:
        gt = ipa_ground_truth(root / f"{name}_gt_segmentation.png")
        unfiltered = ipa_ground_truth(root / f"{name}_gt_segmentation.png", min_pixels=1)
        for group, suffix in (("empty", ""), ("furnished", "_furnitures")):
            free = cv2.imread(str(root / f"{name}{suffix}.png"), cv2.IMREAD_GRAYSCALE) > 250
            cases.append(Case(group, name, free, gt, IPA_RESOLUTION, unfiltered))
    return cases


def corpus_cases(count: int = CORPUS_PLANS, seed: int = CORPUS_SEED) -> list[Case]:
    """Generated Bormann-like plans (``selros_segmenters.floorplans``), each plain and furnished."""
    cases = []
    for plan in floorplan_corpus(count, seed):
        cases.append(Case("generated plain", plan.name, plan.free, plan.rooms, plan.resolution))
        cases.append(Case("generated furnished", plan.name, plan.furnished, plan.rooms, plan.resolution))
    return cases


def cell_cases(count: int = CELL_PLANS, seed: int = CORPUS_SEED) -> list[Case]:
    """Generated plans of rows of small cells open to their aisles (``floorplans.CELLS``), each plain and furnished."""
    cases = []
    for index in range(count):
        plan = generate_floorplan(seed * 10_000 + 5_000 + index, CELLS)
        cases.append(Case("cell rows plain", plan.name, plan.free, plan.rooms, plan.resolution))
        cases.append(Case("cell rows furnished", plan.name, plan.furnished, plan.rooms, plan.resolution))
    return cases


def office_cases(count: int = VRF_OFFICES, seed: int = CORPUS_SEED) -> list[Case]:
    """The office plans of ``selros_segmenters.vrf_train`` (solid tables and round chairs), every second furnished."""
    from selros_segmenters.vrf_train import generate_office

    offices = [generate_office(seed * 1000 + index, furnished=index % 2 == 1) for index in range(count)]
    return [Case("vrf_train offices", office.name, office.free, office.rooms, office.resolution) for office in offices]


def home_cases(root: Path) -> list[Case]:
    cases = []
    for image in sorted((root / "vrf").glob("*_segmented.png")):
        home = image.name.split("_")[0]
        free = cv2.imread(str(image), cv2.IMREAD_COLOR).max(axis=2) > 0
        gt = read_label_image(root / "ground_truth" / f"{home}_ground_truth.png", min_pixels=300)
        cases.append(Case("homes", home, free, gt, HOME_RESOLUTION))
    return cases


def run_segmenter(name: str, cases: list[Case], params: dict | None = None) -> dict[str, dict]:
    """Scores and timings of one segmenter (with non-default ``params``) per group of cases."""
    segmenter = default_registry().create("segmenter", name, params)
    warm_up = cases[0]
    segmenter.segment(OccupancyMap.from_free(warm_up.free, warm_up.resolution))
    results: dict[str, dict] = {}
    for case in cases:
        occupancy = OccupancyMap.from_free(case.free, case.resolution)
        seconds = cpu_seconds = float("inf")
        for _ in range(TIMING_REPEATS):
            start, start_cpu = time.perf_counter(), time.process_time()
            labels = segmenter.segment(occupancy)
            seconds = min(seconds, time.perf_counter() - start)
            cpu_seconds = min(cpu_seconds, time.process_time() - start_cpu)
            if seconds > REPEAT_BELOW_S:
                break
        scores = segmentation_metrics(case.gt, labels, mask=case.free)
        group = results.setdefault(case.group, {"iou": [], "msiou": [], "seconds": [], "cpu_seconds": [],
                                                "per_map": [], "unfiltered_iou": []})
        if case.unfiltered_gt is not None:
            group["unfiltered_iou"].append(segmentation_metrics(case.unfiltered_gt, labels, mask=case.free)["iou"])
        group["iou"].append(scores["iou"])
        group["msiou"].append(scores["msiou"])
        group["seconds"].append(seconds)
        group["cpu_seconds"].append(cpu_seconds)
        group["per_map"].append((case.name, scores["iou"], scores["msiou"], scores["segments"],
                                 scores["gt_rooms"], cpu_seconds, seconds))
    return results


def memory_map() -> tuple[np.ndarray, float]:
    """A 2000 x 2000 pixel free mask: the furnished office_a floor plan tiled, 0.05 m/px."""
    free = cv2.imread(str(DATA / "ipa-maps" / "office_a_furnitures.png"), cv2.IMREAD_GRAYSCALE) > 250
    reps = (-(-MEMORY_MAP_SIZE // free.shape[0]), -(-MEMORY_MAP_SIZE // free.shape[1]))
    return np.tile(free, reps)[:MEMORY_MAP_SIZE, :MEMORY_MAP_SIZE].copy(), IPA_RESOLUTION


def _memory_status_mib(key: str) -> float:
    """A VmRSS / VmHWM figure of this process from /proc/self/status, in MiB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1]) / 1024
    raise SelrosError(f"/proc/self/status has no {key}; peak memory is measured on Linux only")


def measure_memory_here(name: str) -> None:
    """Child-process entry: print resident MiB before the call, peak MiB during it, and CPU seconds.

    The kernel's peak-RSS mark is reset just before the call (``/proc/self/clear_refs``),
    so the peak is the segmentation's own, on top of Python, the libraries and the map.
    """
    segmenter = default_registry().create("segmenter", name)
    free, resolution = memory_map()
    occupancy = OccupancyMap.from_free(free, resolution)
    del free
    gc.collect()
    Path("/proc/self/clear_refs").write_text("5")
    before = _memory_status_mib("VmRSS")
    start = time.process_time()
    segmenter.segment(occupancy)
    seconds = time.process_time() - start
    after = _memory_status_mib("VmHWM")
    print(f"{before:.1f} {after:.1f} {seconds:.3f}")


def measure_memory(name: str) -> tuple[float, float, float]:
    """(peak RSS MiB of the whole process, increase during the call, CPU seconds) in a fresh process."""
    output = subprocess.run([sys.executable, __file__, "--memory-child", name], check=True,
                            capture_output=True, text=True).stdout.split()
    before, after, seconds = (float(value) for value in output[-3:])
    return after, after - before, seconds


def candidate_scores(name: str, candidates: list[dict], cases: list[Case]) -> np.ndarray:
    """(candidates, cases) IoU of one segmenter with each candidate's params.

    A segmenter split into ``doorways`` and ``cut`` (``vrf``) builds its graph once per case, as
    ``segmentation_homes.run_grid`` does: its grid in ``CV_GRIDS`` holds cut parameters only.
    """
    segmenters = [default_registry().create("segmenter", name, params) for params in candidates]
    scores = np.zeros((len(candidates), len(cases)))
    for j, case in enumerate(cases):
        occupancy = OccupancyMap.from_free(case.free, case.resolution)
        doorways = segmenters[0].doorways(occupancy) if hasattr(segmenters[0], "doorways") else None
        for i, segmenter in enumerate(segmenters):
            labels = segmenter.segment(occupancy) if doorways is None else segmenter.cut(doorways)
            scores[i, j] = segmentation_metrics(case.gt, labels, mask=case.free)["iou"]
    return scores


@dataclass
class CrossValidation:
    """Scores of every candidate on every case, the candidates chosen per fold and the held-out scores."""

    name: str
    candidates: list[dict]
    cases: list[Case]
    scores: np.ndarray  # (candidates, cases) IoU
    chosen: list[int]  # candidate chosen on the training part of each fold
    held_out: np.ndarray  # (cases,) IoU of the candidate chosen without the case's fold
    default: int  # index of the shipped defaults among the candidates
    chosen_on_all: int


def objective(scores: np.ndarray, parts: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Per candidate: the mean over the parts of the corpus of its mean IoU on the part's cases in ``mask``."""
    return np.mean([scores[:, mask & (parts == part)].mean(axis=1) for part in np.unique(parts[mask])], axis=0)


def grid_candidates(grid: dict[str, list]) -> list[dict]:
    """Every combination of a grid of parameter values that differs in effect (see ``INERT_WHILE_OFF``)."""
    candidates = [dict(zip(grid, values)) for values in itertools.product(*grid.values())]
    return [candidate for candidate in candidates
            if not any(key in grid and switch in grid and candidate[switch] == 0 and candidate[key] != grid[key][0]
                       for key, switch in INERT_WHILE_OFF.items())]


def fold_choices(scores: np.ndarray, parts: np.ndarray, folds: np.ndarray) -> tuple[np.ndarray, dict]:
    """Cross-validation over folds of cases.

    Parameters
    ----------
    scores : (candidates, cases) IoU
    parts : (cases,) the part of the corpus of each case (:func:`objective` averages over parts)
    folds : (cases,) the fold of each case

    Returns
    -------
    held_out : (cases,) each case's IoU under the candidate chosen without its fold
    chosen : fold -> index of the candidate chosen on the other folds
    """
    held_out, chosen = np.zeros(scores.shape[1]), {}
    for fold in np.unique(folds).tolist():
        test = folds == fold
        chosen[fold] = int(np.argmax(objective(scores, parts, ~test)))
        held_out[test] = scores[chosen[fold], test]
    return held_out, chosen


def cross_validate(name: str, parts: dict[str, list[Case]]) -> CrossValidation:
    """Choose the thresholds of ``CV_GRIDS[name]`` by ``CV_FOLDS``-fold cross-validation over the parts.

    Every map of a part (both versions of a plan) falls into one fold, in turn by name.
    """
    grid = CV_GRIDS[name]
    candidates = grid_candidates(grid)
    defaults = default_registry().load_class("segmenter", name).Params().model_dump()
    current = {key: defaults[key] for key in grid}
    if current not in candidates:
        candidates.append(current)
    cases, part_of, fold_of = [], [], []
    for part, members in parts.items():
        names = sorted({case.name for case in members})
        cases += members
        part_of += [part] * len(members)
        fold_of += [names.index(case.name) % CV_FOLDS for case in members]
    part_of, fold_of = np.array(part_of), np.array(fold_of)
    scores = candidate_scores(name, candidates, cases)
    held_out, chosen = fold_choices(scores, part_of, fold_of)
    every = np.ones(len(cases), dtype=bool)
    return CrossValidation(name, candidates, cases, scores, list(chosen.values()), held_out,
                           candidates.index(current), int(np.argmax(objective(scores, part_of, every))))


def simulated_home_cases(count: int = SIMULATED_HOMES, seed: int = CORPUS_SEED) -> list[Case]:
    """Homes of the home simulator (``selros-environments``): fine maps and 0.25 m reachable-position maps,
    with and without furniture in the map, at the release's 0.02 m/px; none without the simulator."""
    try:
        from selros_environments.reachable import ReachableGrid
        from selros_environments.simulator import generate_home
    except ImportError:
        return []
    cases = []
    for index in range(count):
        scene = generate_home(seed * 1000 + index, furniture_in_map=index % 2 == 1,
                              reachable=ReachableGrid(0.25, 0.2) if index % 4 >= 2 else None)
        free = scene.map.free
        cases.append(Case("simulated homes", f"home-{seed * 1000 + index}", free,
                          np.where(free, scene.ground_truth.labels, 0), scene.map.resolution))
    return cases


CV_GROUPS = ("empty", "furnished", "generated plain", "generated furnished", "cell rows plain",
             "cell rows furnished", "vrf_train offices", "homes", "simulated homes")
FURNISHED_LOSS_GROUPS = (("empty", "furnished"), ("generated plain", "generated furnished"),
                         ("cell rows plain", "cell rows furnished"))


def cv_lines(validations: list[CrossValidation]) -> list[str]:
    """Markdown: cross-validated beside in-sample IoU per group, furnished loss, and the choices per fold."""
    lines = ["", "## Cross-validated thresholds (issue 12)", "",
             f"Thresholds that furniture and room sizes act on are chosen by {CV_FOLDS}-fold cross-validation",
             "over three parts: the five Bormann dev maps (empty and furnished); "
             f"{CORPUS_PLANS} generated Bormann-like plans",
             f"(`selros_segmenters.floorplans.floorplan_corpus({CORPUS_PLANS}, seed={CORPUS_SEED})`: offices, labs, "
             f"scan-like labs) and {CELL_PLANS} plans of rows of small cells open to their aisles",
             f"(`generate_floorplan(seed, \"{CELLS}\")`, the *cell rows* columns),",
             f"each plain and furnished, with {VRF_OFFICES} office plans of `selros_segmenters.vrf_train` "
             "(solid tables, every second furnished); homes: the release homes of `selros30-dev` and "
             f"{SIMULATED_HOMES} homes of the home",
             "simulator (fine and 0.25 m reachable-position maps, with and without furniture in the map). A fold",
             "holds out a fifth of the maps of every part (both versions of a map together); a candidate's score",
             "is the mean over the parts of its mean IoU on the other folds. *Cross-validated*: the IoU of the",
             "candidate chosen without the map's fold; *in-sample*: the IoU of the shipped defaults (the choice",
             "on all folds). Furnished loss: plain minus furnished IoU of the same maps (defaults).", "",
             "| segmenter | IoU cross-validated / in-sample: dev empty | dev furnished | generated plain "
             "| generated furnished | cell rows plain | cell rows furnished | vrf_train offices | dev homes "
             "| simulated homes | furnished loss dev / generated / cell rows | candidates | defaults | chosen per fold |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for cv in validations:
        groups = np.array([case.group for case in cv.cases])
        cells = []
        for group in CV_GROUPS:
            mask = groups == group
            if not mask.any():
                cells.append("-")
                continue
            cells.append(f"{100 * cv.held_out[mask].mean():.1f} / {100 * cv.scores[cv.default, mask].mean():.1f}")
        default_scores = cv.scores[cv.default]
        loss = [100 * (default_scores[groups == plain].mean() - default_scores[groups == furnished].mean())
                for plain, furnished in FURNISHED_LOSS_GROUPS]
        grid = ", ".join(f"`{key}` {values}" for key, values in CV_GRIDS[cv.name].items())
        default = ", ".join(f"{key}={value}" for key, value in cv.candidates[cv.default].items())
        folds = "; ".join(", ".join(f"{value}" for value in cv.candidates[index].values()) for index in cv.chosen)
        lines.append(f"| `{cv.name}` | " + " | ".join(cells) + " | " + " / ".join(f"{value:.1f}" for value in loss)
                     + f" | {grid} "
                     f"| {default} | {folds} |")
        if cv.chosen_on_all != cv.default:
            lines.append(f"| | all folds would choose {cv.candidates[cv.chosen_on_all]} |" + " |" * 12)
    return lines


FURNITURE_PAIRS = {"dev": ("empty", "furnished"), "generated": ("generated plain", "generated furnished"),
                   "cell rows": ("cell rows plain", "cell rows furnished")}


def furniture_lines(cases: list[Case]) -> list[str]:
    """Markdown: the furniture statistics (``selros_segmenters.furniture``) of the dev maps beside the generated plans'.

    Each map's plain and furnished versions give one set of statistics; the table gives the mean over the maps
    of each source and, for single figures, the range.
    """
    measured: dict[str, list[dict]] = {}
    for source, (plain_group, furnished_group) in FURNITURE_PAIRS.items():
        furnished = {case.name: case for case in cases if case.group == furnished_group}
        measured[source] = [furniture_statistics(case.free, furnished[case.name].free, case.gt, case.resolution)
                            for case in cases if case.group == plain_group and case.name in furnished]

    def cell(rows: list[dict], key: str) -> str:
        values = np.array([row[key] for row in rows], dtype=float)
        if values.ndim == 2:
            return " / ".join(f"{value:.0f}" for value in values.mean(axis=0))
        return f"{values.mean():.2f} ({values.min():.2f}-{values.max():.2f})"

    counts = {source: len(rows) for source, rows in measured.items()}
    lines = ["", "### Furniture of the dev maps and of the generated plans", "",
             "Measured by the same function, `selros_segmenters.furniture.furniture_statistics(free, furnished, "
             "rooms, resolution)`,", "on each map's plain and furnished versions: mean over the maps (range). "
             f"Dev: the {counts['dev']} Bormann maps; generated: the {counts['generated']} plans of the corpus above; "
             f"cell rows: its {counts['cell rows']} cell-row plans.",
             "", "| statistic | " + " | ".join(f"{source} ({count})" for source, count in counts.items()) + " |",
             "|---" * (len(counts) + 1) + "|"]
    for key, meaning in STATISTICS.items():
        lines.append(f"| {meaning} | " + " | ".join(cell(rows, key) for rows in measured.values()) + " |")
    return lines


def home_tables() -> list[str]:
    """The dev-home tables of ``benchmarks/segmentation_homes.py`` (the vrf part of issue 12), when it is there."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    try:
        from segmentation_homes import home_tables as tables
    except ImportError:
        return []
    return tables()


def available(names: tuple[str, ...]) -> tuple[list[str], list[str]]:
    registry = default_registry()
    found, missing = [], []
    for name in names:
        try:
            registry.load_class("segmenter", name)
            found.append(name)
        except SelrosError as error:
            missing.append(f"`{name}`: not benchmarked ({error})")
    return found, missing


def mean_pct(values: list[float]) -> str:
    return f"{100 * statistics.fmean(values):.1f}"


def median_s(values: list[float]) -> str:
    return f"{statistics.median(values):.3f} s"


def target_lines(results: dict[str, dict], memory: dict[str, tuple]) -> list[str]:
    """The issue's targets, each marked met or not met from the measured figures."""
    lines = ["", "## Targets of issues 4 and 12 (dev maps)", "", "| segmenter | target | measured | met |", "|---|---|---|---|"]

    def row(name: str, target: str, measured: str, met: bool) -> None:
        lines.append(f"| `{name}` | {target} | {measured} | {'yes' if met else '**no**'} |")

    for name, groups in results.items():
        target = TARGETS[name]
        for index, group in enumerate(("empty", "furnished")):
            iou = 100 * statistics.fmean(groups[group]["iou"])
            reference = IPA_REFERENCE[name][index]
            row(name, f"IoU {group} >= {reference}", f"{iou:.1f}", iou >= reference)
            cpu = statistics.median(groups[group]["cpu_seconds"])
            row(name, f"median CPU time {group} < {target['median_s'][index]} s", f"{cpu:.3f} s",
                cpu < target["median_s"][index])
            if "max_median_s" in target:
                row(name, f"median CPU time {group} < {target['max_median_s']} s", f"{cpu:.3f} s",
                    cpu < target["max_median_s"])
            if "max_wall_s" in target:
                slowest = max(groups[group]["seconds"])
                row(name, f"wall time < {target['max_wall_s']} s on every {group} plan", f"{slowest:.2f} s",
                    slowest < target["max_wall_s"])
        if "homes_iou" in target and "homes" in groups:
            iou = 100 * statistics.fmean(groups["homes"]["iou"])
            row(name, f"homes 01-10 IoU >= {target['homes_iou']} (authors' VRF)", f"{iou:.1f}",
                iou >= target["homes_iou"])
        loss = 100 * (statistics.fmean(groups["empty"]["iou"]) - statistics.fmean(groups["furnished"]["iou"]))
        row(name, f"furnished loses at most {MAX_FURNISHED_LOSS} IoU points (issue 12, dev maps)", f"{loss:.1f}",
            loss <= MAX_FURNISHED_LOSS)
        if name in memory:
            row(name, f"peak memory on a {MEMORY_MAP_SIZE}² map < {MEMORY_LIMIT_MIB} MiB",
                f"{memory[name][0]:.0f} MiB", memory[name][0] < MEMORY_LIMIT_MIB)
    if results:
        best = max(results, key=lambda name: statistics.fmean(results[name]["furnished"]["iou"]))
        best_iou = 100 * statistics.fmean(results[best]["furnished"]["iou"])
        reference_best = max(reference[1] for reference in IPA_REFERENCE.values())
        row(best, f"our best furnished IoU > IPA's best ({reference_best})", f"{best_iou:.1f}",
            best_iou > reference_best)
    return lines


FURNITURE_NOTES = [
    "",
    "## Many small rooms: open cells (issue 12)",
    "",
    "The weakest dev map of every segmenter was `lab_a_scan` (`voronoi` 56.8, 35 segments for 46 rooms):",
    "rows of cubicle-like rooms open to an aisle or hall across their whole width, their side walls",
    "drawn as `[`, `|` and `]` shapes with short jambs or none. Measured on the dev maps' ground truth:",
    "26 of `lab_a_scan`'s 43 rooms under 30 m² are 4.6-5.1 m² with an opening as wide as their short",
    "side, in back-to-back rows along aisles of about 1.2 m that belong to the hall's room; `lab_b_scan`",
    "has 14 of 20 such rooms (4.3-28 m²), the other three maps 2 of 27. The clearance never narrows at",
    "such an opening (the cell is as wide as its opening), so no critical point cuts it, and the",
    "distance and erosion thresholds that separate a cell also separate the aisle. `floorplans` gained",
    "the kind `cells` (`generate_floorplan(seed, \"cells\")`: blocks of two back-to-back rows of",
    "2.1-2.7 m cells, openings 0.7-1.0 of the wall between the side walls, 1.0-1.8 m aisles, some blocks",
    "labs with doors or open halls of the corridor network); its 24 plans are the *cell rows* part of",
    "the generated plans above.",
    "",
    "`voronoi`, `distance` and `morphological` now split off open cells (`max_cell_opening_m`, 2.6 m;",
    "0 turns it off; in the three grids above): wall tips are found as free ends of thin walls",
    "(`voronoi.wall_tips`: obstacle pixels beside free space with at most 22 % obstacle in the 0.5 m disc",
    "around them and the obstacle's centroid off to one side; and, farther than 0.5 m from those, with at most",
    "25 % in a 0.35 m disc, `jamb_tip_radius_m`: see *Furniture on the cell rows* below); every straight line through free space",
    "between two tips up to 2.6 m apart, where neither wall runs along the line towards the other tip",
    "(cosine above 0.45), is drawn; a part that these lines bound becomes a segment of its own when it",
    "has 1.5-12 m², the lines make at most 35 % of its perimeter, they touch it in one run (one",
    "opening, not a stretch of corridor between two lines), its area is at most 3 times the square of",
    "its widest passage (not a narrow corridor's dead end) and the rest of its segment keeps 1.5 m²",
    "(`voronoi.open_cells`; after the merge of pieces in `voronoi`, on the finished segmentation in the",
    "other two, `voronoi.split_open_cells`). What is left of a segment that lost a cell joins the",
    "neighbour it shares a fifth of its border with. The constants were set looking at `lab_a_scan`,",
    "the `vrf_train` offices and generated cell plans; only switching the rule on or off is",
    "cross-validated (table above). One-off in-sample runs before the cross-validation (off -> on; dev",
    "maps, 8 cell-row plans, the 10 `vrf_train` offices, 12 corpus plans, dev homes):",
    "",
    "- `voronoi`: dev 87.6 / 84.6 -> 93.9 / 90.9 (`lab_a_scan` 56.8 -> 88.2), cell rows 64.2 / 60.3 -> 88.0 / 82.1,",
    "  offices 92.3 -> 91.0, corpus plans 98.4 / 96.7 -> 98.3 / 97.2, homes 66.3 either way;",
    "- `distance`: dev 81.8 / 80.6 -> 88.1 / 86.9, cell rows 46.9 / 46.4 -> 86.0 / 80.3, offices 94.2 -> 92.9,",
    "  corpus plans +0.2 / 0.0, homes 62.0 either way;",
    "- `morphological`: dev 72.2 / 72.7 -> 78.9 / 79.3, cell rows 55.8 / 52.5 -> 85.0 / 79.4, offices",
    "  90.9 -> 89.8, corpus plans +0.1 / +0.1, homes 60.3 -> 60.5.",
    "",
    "The offices lose where a corridor's dead end between two door jambs looks like a cell. Median CPU",
    "time on the dev maps (shared machine): `voronoi` 0.20 -> 0.23 s, `distance` and `morphological`",
    "0.047 -> 0.085 s.",
    "",
    "Tried and not kept (same one-off runs): lines between any two tips without the direction, one-run",
    "and depth tests (offices 92.3 -> 89.5: corridors cut between the jambs of doors on both walls);",
    "a direction cosine of 0.3 (`lab_a_scan` 4.5 points lower: scanned wall ends are ragged); both walls",
    "required on the same side of the line (cell rows 87.7 -> 79.0 plain, offices +0.6); tips in square",
    "windows by box filters, which would be faster (cell rows 88.1 -> 71.7-82.0 plain at shares 0.17-0.23);",
    "an obstacle share of 0.27 / 0.32 at a tip (dev empty 95.0 / 94.2, but cell rows 85.2 / 84.2 against",
    "87.7); merging what is left of a segment that lost a cell by `merge_pieces` at a border fraction",
    "of 0.2 / 0.1 / 0.05 (no change / dev empty 89.0 / 86.8, cell rows 67.2 / 59.2).",
    "",
    "Furniture on the cell rows: the 24 generated cell plans lost 4.6-5.2 points to furniture (one-off, defaults,",
    "plain / furnished: `voronoi` 89.2 / 84.5, `distance` 87.2 / 82.0, `morphological` 86.8 / 82.1), the real cell",
    "map `lab_a_scan` none (`voronoi` 88.2 / 88.3, `distance` 86.8 / 86.7, `morphological` 75.2 / 74.9). Per-map",
    "pictures (segments over the ground-truth edges) show two causes: furniture in the 1.0-1.8 m aisles and at their",
    "crossings cuts the corridor network (hall, aisles and corridors are one true room) into pieces, and a cabinet or",
    "pillar against a cell's side wall at its opening makes the wall's end thick, so it has no tip and the cell stays",
    "with the aisle. Cells get fewer pillars and cabinets than offices (`floorplans.CELL_PILLAR_SHARE`: free-standing",
    "blobs of 0.25 m² or more per 100 m² 0.69 -> 0.26, `lab_a_scan` none, dev mean 0.18), which took `voronoi`'s",
    "cell-row loss from 6.7 to 5.9 points when it was made (before later changes of the segmenters).",
    "Drawing the plans without one source of furniture at a time (`voronoi`'s loss on the 24 plans):",
    "no cabinet or pillar beside any door 0.9 points, no corridor cabinets 4.0, no room cabinets 3.4, no tables 3.7,",
    "no discs of 0.1 m radius or more 2.7; aisles as clear as the dev maps' corridors (no corridor furniture, and the",
    "furniture beside a cell's opening inside the cell: the largest room's pruned skeleton narrowed by furniture",
    "7.9 % -> 0.7 % of its length, dev maps 0-0.8 %) 5.1. The aisles were not the cause; the furniture at the",
    "openings was, and there the generator was harsher than the real maps: solid furniture (blobs of 0.1 m² or",
    "more, with the wall they stand against) within 0.3 m of 9.2 % of the cell plans' 1473 doorways, against 3 of",
    "the dev maps' 151 (2.0 %; none of `lab_a_scan`'s 45 and `lab_b_scan`'s 24; `furnished_openings` in the table",
    "above, a mean over maps there: `lab_ipa`'s 3 of 11 make the dev mean 5.5 %). An open cell's opening now gets",
    "a cabinet or pillar beside it at 0.15 times the rate of a door (`floorplans.CELL_BESIDE_DOOR_SHARE`, set so",
    "that the pooled rate matches the dev maps': 2.1 %; 0 and 0.3 were measured too, `voronoi` losing 0.9 / 1.8",
    "points); ordinary doors keep theirs, and the plain plans and the corpus of offices and labs are unchanged draw",
    "for draw. With the segmenters as they were, the 24 cell plans then lost `voronoi` 89.2 / 87.9 (1.2 points),",
    "`distance` 87.2 / 86.3 (0.9), `morphological` 86.8 / 86.1 (0.7) (one-off). That changes the measurement,",
    "not what the segmenters do on maps with furniture at cell openings, so the plans drawn at the old rate",
    "(`generate_floorplan(seed, \"cells\", cell_beside_door_share=1.0)`, the cell rows' seeds) were kept as a",
    "stress set for a rule: a wall's end that a cabinet or pillar",
    "hides from the 0.5 m disc is often still a thin end in a smaller disc. Wall tips are now also looked for",
    "in 0.35 m discs with at most 25 % obstacle, farther than 0.5 m from every tip of the 0.5 m discs",
    "(`voronoi.cell_wall_tips`, `jamb_tip_radius_m` 0.35 m, 0 turns it off; in the three grids above, where",
    "`rise_window_m` left `voronoi`'s and `max_room_area_m2` 20 and 30 and `clutter_area_m2` 0.5, never chosen,",
    "left the other two). The radius and share were set on the stress set and checked on the others (one-off,",
    "off -> on; cell rows plain / furnished, the same at the old rate, dev maps, 12 corpus plans, the 10",
    "`vrf_train` offices, dev homes):",
    "",
    "- `voronoi`: cell rows 89.2 / 87.9 -> 90.2 / 89.1, old rate 89.2 / 84.5 -> 90.2 / 86.8; dev 93.9 / 90.9,",
    "  corpus 98.3 / 97.2, offices 96.0 and homes 69.5 unchanged;",
    "- `distance`: cell rows 87.2 / 86.3 -> 88.4 / 87.4, old rate 87.2 / 82.0 -> 88.4 / 84.4; homes 62.0 -> 62.6;",
    "  dev 88.1 / 86.9, corpus 96.1 / 95.4 and offices 92.9 unchanged;",
    "- `morphological`: cell rows 86.8 / 86.1 -> 87.8 / 87.0, old rate 86.8 / 82.1 -> 87.8 / 83.9; corpus",
    "  95.0 / 93.9 -> 95.0 / 94.0; dev 78.9 / 79.3, offices 89.8 and homes 60.5 unchanged.",
    "",
    "Median CPU time on the dev maps (shared machine): `voronoi` 0.198 / 0.226 -> 0.205 / 0.232 s; `distance`",
    "and `morphological` 0.081-0.084 s before, 0.077-0.080 s after (`split_open_cells` now works on the free",
    "space's bounding box, which saves more than the second disc costs). Tried on the stress set and not kept:",
    "a share of 0.3 in the 0.35 m disc (91.0 / 89.3, but dev homes 69.5 -> 64.0; at 0.45 m 63.9), 0.22",
    "(90.0 / 85.4); discs of 0.25 / 0.3 / 0.4 m (89.8 / 85.6, 90.9 / 88.1 at a share of 0.3, 90.1 / 86.7);",
    "the smaller disc only where obstacles fill more than 22 % of the 0.5 m disc (89.3 / 85.8).",
    "",
    "## Open cells in `vrf` (issue 12)",
    "",
    "`vrf` splits off open cells too, on its finished segments (`split_open_cells` after its merge; obstacle",
    "blobs under 0.25 m² and compact free-standing ones under 4 m² count as free there, the defaults of",
    "`distance` and `morphological`): no doorway node closes a cell that is as wide as its opening, and `vrf` had",
    "left `lab_a_scan` at 38 segments for 46 rooms. `max_cell_opening_m` and `jamb_tip_radius_m` are its",
    "cross-validated grid above (its doorway and merge thresholds are cross-validated on homes, section *vrf",
    "on release homes*). One-off runs, off -> on (the rule's constants were set looking at `lab_a_scan`, so the",
    "dev maps are in-sample): dev 88.8 / 89.1 -> 92.3 / 92.2 (`lab_a_scan` 70.8 / 72.6 -> 88.2 / 88.1, the",
    "other four unchanged), 24 cell-row plans 78.4 / 77.6 -> 90.9 / 90.1, 40 generated plans 93.9 / 92.5 either",
    "way, `vrf_train` offices 97.1 -> 95.8, dev homes 70.1 -> 70.0 (home 01 59.5 -> 58.4), 20 simulated homes",
    "89.7 -> 89.4; +0.045 s CPU per dev plan. The release-like corpus keeps it off (its `vrf` imitates the",
    "authors' VRF), and so does `examples/procthor.yaml`: on tiny-train it raised S' IoU / MSIoU 89.7 / 83.1",
    "-> 90.2 / 83.9 but lowered label accuracy 94.8 -> 93.0 % (tiny-val, held out: 86.0 / 78.7 / 89.7 % -> 88.0 /",
    "81.7 / 87.6 %). Cross-validated: on in every fold (table above). At 0.02 m/px the split runs at full",
    "resolution: on a large release home it costs up to about 0.9 s CPU (on the dev homes the median vrf time",
    "went 0.045 -> 0.053 s).",
    "",
    "## Corridor networks in `morphological` (issue 12)",
    "",
    "On `office_b` every office had its erosion core, but the 286 m² corridor ring round the inner block had",
    "only a 2.4 m² core in its widest stretch: its 1.6 m wide parts vanished at 0.8 m of erosion while that",
    "stretch and the big rooms still belonged to one component, so `keep_large_cores` never fired and the",
    "offices grew over the corridor through their doors (best segment of the corridor IoU 0.30; `office_a`'s",
    "corridor 0.23, `lab_a_scan`'s network likewise). Now the line such a stretch leaves last (a flat run of",
    "local maxima of the distance map, `morphological.corridor_ridges`) becomes a core when it lies outside",
    "every room core, covers at least `min_room_area_m2`, its bounding box's longer side is at least",
    "`corridor_elongation` (3) times the corridor's width and the corridor is at least `corridor_min_width_m`",
    "(0.8 m) wide (narrower: the gap between a long table and a wall, which cost the `vrf_train` offices and",
    "simulated homes without the limit). Ridges joined by free space at least as deep as the shallower of",
    "them share one core (`corridor_networks`: one corridor network). Both are in the grid above in place of",
    "`max_cell_opening_m` / `jamb_tip_radius_m` (2.6 / 0.35 in every fold before). One-off in-sample runs, before",
    "-> after (dev maps; 30 generated plans; 12 cell plans; offices; dev homes; 10 simulated homes): 78.9 / 79.3",
    "-> 87.4 / 88.2; 93.6 / 92.5 -> 96.0 / 94.3; 87.2 / 86.6 -> 89.7 / 88.6; 89.8, 60.5 and 87.5 unchanged. Per",
    "dev map: `lab_a_scan` 75.2 / 74.9 -> 87.8 / 87.7, `lab_b_scan` 75.2 / 73.6 -> 78.5 / 77.0, `lab_ipa`",
    "unchanged, `office_a` 83.0 / 83.7 -> 94.1 / 95.5, `office_b` 79.0 / 78.1 -> 94.2 / 94.5. Corridor networks",
    "are still split where a room-sized core sits in a wide stretch of them (regular cores are not joined to",
    "ridges: joining them risks giving rooms to corridors). Cross-validated (table above): `corridor_elongation`",
    "3 in every fold, `corridor_min_width_m` 0.8 in four of five; dev 78.9 / 78.8 -> 87.2 / 87.0, generated",
    "91.5 / 91.3 -> 94.4 / 92.9, cell rows 87.7 / 86.9 -> 90.2 / 88.5, `vrf_train` offices 86.2 -> 86.9, dev homes",
    "67.0 either way, simulated homes 88.8 -> 88.0 (one fold chose width 0; in-sample 86.4 either way). Known",
    "and left: the width is read as twice the chessboard depth, so a stretch an odd number of cells wide counts",
    "one cell wider and a 0.7 m gap between a long table and a wall can still get a core at the 0.8 m limit.",
    "",
    "## Furniture beyond a door: `minimum_stop_ratio` (issue 12)",
    "",
    "`voronoi` lost its cuts on two dev maps to furniture (defaults, IoU plain / furnished: `lab_b_scan`",
    "91.1 / 86.0, `lab_ipa` 95.5 / 86.5; the other three within 0.6). Per critical point, three causes:",
    "",
    "- a cabinet along a narrow office's far wall leaves a 0.3-0.45 m gap to the side wall; the office's",
    "  skeleton (one chain from the door) runs into it, and within the 3.5 m rise window its 0.2 m clearance",
    "  is below the door's 0.7 m, so the door is no minimum and the office joins the",
    "  corridor (`lab_b_scan`'s top-row offices; `furniture_statistics` now counts such gaps,",
    "  `slit_ends_per_100m2`: dev 1.92 (0.26-6.89), the 120 generated plans 3.28 (0.34-9.00), cell rows 2.96,",
    "  so the generator has more of them than the dev maps and was not refitted);",
    "- cabinets along `lab_ipa`'s corridor narrow it and add a skeleton junction 1.4 m from the 2 m opening",
    "  of the 6.5 m² room beside it; the rise window ends at the junction, where the clearance has grown",
    "  1.25 times instead of the plain map's 1.75, so the opening is not cut;",
    "- a 0.9 m x 2.3 m block standing free below a cabinet that juts from `lab_ipa`'s big room's wall: cuts",
    "  from the block to the cabinet's corners and to a wall piece cut off the room's far part (51.8 m² room,",
    "  IoU 0.98 -> 0.58); `straight_face_m` drops only the cuts whose wall end is straight.",
    "",
    "`minimum_stop_ratio` addresses the first: a critical point must be the narrowest only up to where the",
    "clearance has grown by this factor on each side (the room the passage opens into); 0 checks the whole",
    "window as before. In the grid above [0, 1.5, 2.0] (`max_cell_opening_m`, 2.6 in every fold of two",
    "rounds, left `voronoi`'s grid); every fold chose 2.0, which does not reach `lab_b_scan`'s doors (the office",
    "is only 1.57 times as wide as its door). One-off in-sample runs, 0 / 1.5 / 2.0 (dev empty / furnished,",
    "120 generated plans plain / furnished, 24 cell plans plain / furnished, 10 `vrf_train` offices, 15 dev",
    "homes, 20 simulated homes):",
    "",
    "- 0: 93.86 / 90.92, 97.53 / 96.28, 90.23 / 89.10, 95.96, 69.52, 89.50;",
    "- 1.5: 93.86 / 91.69 (`lab_b_scan` furnished 89.8), 97.95 / 96.55, 91.07 / 90.11, 97.77, 67.03, 90.57;",
    "- 2.0: 93.86 / 90.92, 97.94 / 96.49, 90.24 / 89.18, 97.77, 71.07, 90.06.",
    "",
    "At 1.5 the dev homes lose 2.5 points: a home corridor that bulges to 1.6 times its width before the real",
    "door is cut at the narrower stretch. Tried and not kept (one-off, dev empty / furnished 93.86 / 90.92",
    "before): rise windows that cross junctions (the largest clearance of the other chains at each end",
    "junction within the window; restores the `lab_ipa` opening) 92.04 / 89.48; no cut whose clearance without",
    "free-standing furniture is 1.5 times larger 92.10 / 90.92, and a cut touching such furniture kept only",
    "where the map without it has a critical point within 0.5 / 1.0 m 92.10 / 89.84 (`lab_ipa` empty",
    "95.5 -> 86.7 in both: its isolated wall pieces between doors are as long and thick as desks); the",
    "stop at 1.5 only towards a chain's free end 93.86 / 91.69 but dev homes 69.29 (room ends narrow into",
    "corners), and only where the narrower place beyond is under 0.5 m wide 69.29 too.",
    "",
    "## Furniture (issue 12)",
    "",
    "Bormann's furnished maps draw furniture as small dark blobs: legs of tables and chairs (1-40 pixels),",
    "round pillars and plants (about 0.6 m across), cabinets against walls, in corridors and beside doors.",
    "`voronoi` computes its skeleton on free space with every obstacle blob under `clutter_area_m2` counted",
    "as free (as `morphological` and `distance` do); segments still cover only free pixels. Without it each",
    "chair leg puts a loop into the skeleton, and every loop adds clearance minima that cut rooms apart.",
    "Critical points are kept down to 0.3 m apart (`min_critical_spacing_m`) with a 3.5 m rise window",
    "(`rise_window_m`): a cabinet beside a door does not hide the door's own minimum, and two doors side",
    "by side both cut. `rise_window_m` (3.5 in every fold of the run before `jamb_tip_radius_m` took its",
    "place in the grid), `clutter_area_m2` (0.25",
    "in every fold of three rounds), `min_critical_spacing_m` and `spur_length_m` (side branches of the",
    "skeleton pruned: furniture adds short ones; 0.3 m for both in every fold of two rounds) left the grid.",
    "",
    "Compact obstacle blobs that touch nothing (`free_standing_area_m2`, in the grids above: smaller than",
    "that area and at least half the square of their longer side: round pillars, plants, solid tables)",
    "also count as free for `voronoi`'s skeleton and for the seed search of `morphological` and",
    "`distance`; a wall piece standing free between two doors is as isolated but long and thin, and stays.",
    "A solid table in a narrow office no longer cuts it, nor a pillar in a hall. One-off runs before the",
    "cross-validation (dev maps, 40 plans of the corpus as generated before this round's refit, the 10",
    "`vrf_train` offices, the 15 dev homes; `voronoi` / `distance` / `morphological`, 0 -> 4 m²): dev maps",
    "and generated plans within 0.1 points, `vrf_train` offices 86.8 -> 92.3 / 91.5 -> 94.2 / 88.4 -> 90.9,",
    "dev homes 62.7 -> 66.3 / 61.2 -> 62.0 / 60.4 -> 60.3.",
    "",
    "`morphological` now keeps a component larger than `max_room_area_m2` that erodes away without",
    "splitting into room-sized parts as one room core (`keep_large_cores`; every fold chose True in the round",
    "before, so it left the grid): a long",
    "corridor network of even width used to vanish with no core, and the offices around it grew over it",
    "(30 generated plans, one-off run: plain 87.5 -> 93.4, furnished 91.6 either way; dev maps and homes",
    "unchanged). Its furnished plans scored above the plain ones because corridor furniture happened to",
    "split such a network into room-sized stretches.",
    "",
    "`morphological`'s `max_room_area_m2` is 6.0, the choice of every fold. Until this round it",
    "shipped 10.0, kept by hand against the folds because IPA's reference is on floor plans. In the run before",
    "the switch (cross-validated, all folds at 6.0, against in-sample at 10.0), 6.0 won on the homes (dev homes",
    "60.5 -> 67.0, simulated homes 86.4 -> 88.0) and lost on the floor plans (dev maps 87.4 / 88.2 -> 87.2 / 87.0,",
    "generated plans 95.6 / 93.9 -> 94.4 / 92.9, cell rows 90.3 / 88.6 -> 90.2 / 88.5, `vrf_train` offices 89.8",
    "-> 86.9). The objective is the mean over the parts, and a default chosen against every fold is fitted by",
    "hand. For floor plans alone, `max_room_area_m2: 10` scores higher in-sample. With 6.0 at the edge of the",
    "grid [6, 10, 15], its grid became [4, 6, 10] (15 was never chosen): every fold still chooses 6.0.",
    "",
    "The generated corpus was too easy for furniture (before this round `voronoi` lost 1.1 IoU points to",
    "furniture on it, 3.0 on the dev maps): `selros_segmenters.floorplans` now also draws cabinets and",
    "pillars just beside doors, cabinets and plants along corridor walls (clear of the doors), shelves",
    "standing out from a wall, pillars mostly in corners, and legs as single pixels in some plans, fitted",
    "to the statistics of the dev maps' furniture in the table above. That corpus kept 2.5 times the",
    "dev maps' share of narrowed passages (12.7 % against 5.4 %), 8 times their standing shelves and 1.6",
    "times their furnished doorways; this round's refit (`CORRIDOR_CABINET_SPACING_M` 20 -> 40,",
    "`PARTITION_PROBABILITY` 0.03 -> 0.005, `BESIDE_DOOR_PROBABILITY` 0.15 -> 0.1, room cabinets",
    "0.3-0.6 m deep (was 0.35-0.8) and 0.8-3.5 m long (0.7-2.5), up to four tables a room (three), legs",
    "0.01-0.06 m (0.01-0.08)) brings these nearer, with the share of furniture area in blocks of 1 m² and",
    "more unchanged (table above). On 40 plans the furnished loss fell from 2.5 to 1.4 points (`voronoi`),",
    "2.0 to 1.5 (`distance`), 1.4 to 1.3 (`morphological`): the corpus was harder than the dev maps.",
    "",
    "Tried and not kept (worse across the data; the code is not kept; one-off runs of the same scoring on",
    "the dev maps and 12-30 generated plans of the new corpus; defaults then: dev empty / furnished",
    "87.6 / 84.6, generated plain / furnished 97.6 / 95.1):",
    "",
    "- thick, compact obstacle parts (the obstacles opened with a disc 0.3-0.5 m across, parts under",
    "  2 m²: cabinets and pillars, also against a wall) counted as free for the skeleton: the wall behind",
    "  a cabinet opens with it; generated furnished (12 plans) 94.3 -> 85.6-91.4;",
    "- not cutting where a critical line ends on such a part: doors beside a cabinet or pillar lose their",
    "  cut; dev furnished 84.6 -> 80.8-82.3, generated furnished 94.3 -> 88.4-89.6; with every thick part",
    "  (the outside included) dev empty 87.6 -> 78.1-84.9;",
    "- a doorway plausibility test by the free space around the line's ends (a jamb is a wall end, open",
    "  on three sides; 0.3 m disc, 45-62 % free): dev empty 87.6 -> 72.0-85.6;",
    "- requiring a door's line to continue into the wall 0.3-0.5 m beyond both ends: dev empty",
    "  87.6 -> 65.9-73.4 (scanned door frames are ragged);",
    "- not cutting where the narrowing runs 0.6-1.5 m along the skeleton (a cabinet, not a door frame):",
    "  dev empty 87.6 -> 8.7-74.0;",
    "- joining elongated pieces (corridor stretches, area at least 3-5 times the squared width) that open",
    "  onto each other across 0.6-0.8 of their width: width from the largest clearance (isolated blobs up",
    "  to 10 m² filled) dev furnished 84.6 -> 82.9 at 3, unchanged at 5, generated furnished +0.1; width",
    "  from the median clearance along the skeleton dev empty 87.6 -> 80.5-83.1;",
    "- `merge_border_fraction` 0.15 / 0.25, `max_merge_area_m2` 8 / 20, `min_room_area_m2` 2.5: generated",
    "  within 0.1 points, dev empty 85.6 at 0.15; `rise_ratio` 1.8: dev 83.7 / 80.2, generated loss 4.0;",
    "  `clutter_area_m2` 1.0: generated plain 90.4; `spur_length_m` 0.9-1.2: dev furnished 79.4-83.5.",
    "",
    "Earlier rounds tried (figures of the corpus of then): dropping critical lines that end on an isolated",
    "obstacle of up to 1-3 m² (generated plain 86.9 -> 60-76: wall pieces between two doors are isolated",
    "too), or only on such obstacles at least 0.4 m thick (dev empty 86.7 -> 83.6-84.9); isolated blobs",
    "of 0.5-2 m² at least 0.4 m thick as clutter (dev empty 86.7 -> 84.9 at 1 m²); merging a piece into",
    "the neighbour it opens onto across its whole width (dev empty 87.1 -> 72-78, homes 62.6 -> 50-62);",
    "a 3x3 median filter of free space (opens the one-pixel walls of `lab_ipa`: 91 -> 42); one critical",
    "point per run of critical pixels along a chain (dev empty 87.6 -> 86.7); `clutter_area_m2` 0 (no",
    "fold chose it).",
    "",
    "This round also tried, and did not keep (one-off runs on the dev maps, 40 plans of the corpus before",
    "its refit and the 10 `vrf_train` offices; defaults then: dev empty / furnished 87.6 / 84.6, generated",
    "plain / furnished 97.4 / 94.9, offices 86.8):",
    "",
    "- a rise on both sides of a critical point (the narrower side's largest clearance at least 1.05 /",
    "  1.15 times the point's; a cabinet narrowing a corridor has the corridor on both sides): dev",
    "  86.2 / 82.3 and 81.7 / 79.0, generated furnished 93.8 / 91.6;",
    "- no cut where both sides widen alike (largest clearances within 25 % of each other) by less than",
    "  2.0 / 2.5 times: dev 85.0 / 79.1 and 79.1 / 72.3;",
    "- the clearance of the junction at a chain's end counted at 0.85 / 0.71 of its value in the rise",
    "  (a corridor crossing is wider than its corridors, so a slight narrowing near it cuts): dev",
    "  81.3 / 77.8 and 78.9 / 76.2, generated plain 96.3 / 85.6;",
    "- `max_passage_width_m` 1.6 / 2.0 (the `lab_ipa` cabinet leaves a 2 m gap that cuts its room):",
    "  dev empty 82.7 / 86.3;",
    "- no cut where the narrowing (clearance within 1.2 times the point's) runs more than 2 / 3 m along",
    "  the skeleton: dev 80.2 / 77.1 and 81.9 / 80.2, generated furnished +0.5 / +0.2;",
    "- merging a piece of up to `max_merge_area_m2` into the neighbour it shares a border longer than",
    "  0.6 / 0.75 times the square root of its area with (besides a fifth of its perimeter): dev",
    "  84.9 / 83.5 and 86.9 / 83.5, generated furnished +0.2, offices +3.5 / +2.2;",
    "- free-standing blobs up to 3 m² at half the compactness (a third of the square of the longer side):",
    "  dev 85.8 / 83.4.",
    "",
    "**Tables between walls (`straight_face_m`).** `voronoi` does not cut where a critical line runs from a",
    "wall whose face runs straight along the passage for `straight_face_m` (0.3 m) on both sides of the",
    "line's end to free-standing furniture: an obstacle blob touching nothing, at most 4 m across and at",
    "least 0.4 m thick somewhere (a table with its chairs, a desk). A doorway lies between jambs, and a thin",
    "wall piece standing free between two doors is not furniture; tables with chairs are not compact, so",
    "`free_standing_area_m2` keeps them. `straight_face_m` is in the CV grid [0, 0.3, 0.5] (with",
    "`rise_window_m` [3.5, 5.0], since left, and `free_standing_area_m2` [0, 4]: 2.5 and 2.0 were never chosen). One-off",
    "runs, off -> on: `vrf_train` offices 90.8 -> 98.3 (10 plans, seed 3) and 91.0 -> 96.0 (the CV's 10);",
    "dev homes 66.3 -> 69.5; dev maps, 120 corpus plans, 24 cell plans and 20 simulated homes within 0.1.",
    "The 4 m and 0.4 m limits were set on generated cell plans and offices; without them the small",
    "isolated wall pieces at cell fronts counted as furniture (cell rows -0.6 plain). Tried with it and not",
    "kept (seed-3 subsets; dev 93.9 / 90.9, corpus 97.2 / 96.1, cells 85.6 / 82.5, offices 90.8, homes 66.3):",
    "",
    "- no cut when either end is on a straight wall, whatever the other end (face 0.4-1.0 m): offices",
    "  97.6-97.8, homes 67-69.5, but dev 90.0-91.2 / 86.8-87.8 and cells 82.8 / 79.5 (wide doors onto a",
    "  corridor lose their cut); the same with the other end away from wall tips: dev 92.4-92.6 / 88.9-89.2;",
    "- both ends on straight faces (0.3 / 0.5 m): dev furnished -0.3 to -0.5, nothing else;",
    "- the other end on a part standing at most 0.7 / 1.0 m out of a wall (a cabinet): corpus furnished",
    "  +0.2 / +0.3, dev -0.4 / -0.45, homes +1.1 / +0.2;",
    "- vetoing runs of critical points along a cabinet straight on both sides: dev plain 90.6, homes 62.9-68;",
    "- any critical line ending on free-standing furniture, no wall test: corpus furnished 92.0;",
    "- wall tips also found at a 1.0 m radius (to restore tips that cabinets at cell side walls hide):",
    "  cells 79.6 / 75.3 and 79.6 / 72.8; again beside the 0.5 m tips at 0.8 m (obstacle share 0.25 / 0.3) and",
    "  1.0 m (0.3), on the 24 cell plans drawn with furniture beside every opening at the door rate:",
    "  89.2 / 84.5 -> 87.5 / 83.5, 87.2 / 81.5 and 84.9 / 76.6 (dev furnished 90.9 -> 91.1, 90.4, 88.6);",
    "- wall tips found with the thick parts of walls (obstacles opened with a 0.4 / 0.5 m disc, parts up to",
    "  2 m²: cabinets and pillars against a wall end) counted as free, beside or instead of the plain tips:",
    "  the same 24 plans furnished 84.5 -> 80.0-80.2, dev furnished 90.9 -> 91.8 / 90.9 (the opening takes",
    "  the wall beside a cabinet with it, and the wall ends it leaves draw lines across cells); a 0.3 m disc",
    "  and parts up to 0.3 m² (pillars at a jamb): 89.2 / 84.5 -> 87.8 / 84.1 (wall junctions open too);",
    "- lines from a single wall tip, square to its wall, to the first obstacle within 2.6 m (at least 0.6 m",
    "  long; a jamb hidden by a pillar is such an obstacle): the same plans 89.2 / 84.5 -> 73.5 / 68.8, dev",
    "  93.9 / 90.9 -> 89.9 / 85.3 (the lines also cross aisles and rooms);",
    "- `distance` / `morphological`: free-standing furniture counted as free for the seed search: offices",
    "  96.4 / 92.4 and homes +1.5 / +0.9, but dev furnished 83.5 (distance, from 86.9) and corpus furnished",
    "  89.6 / 88.9 (from 93.0 / 92.1).",
    "",
    "Left: cabinets that narrow a corridor near a crossing or stand out like a partition still cut,",
    "pillars drawn against a door's jamb can hide the door (`lab_ipa` and `lab_b_scan` lose most of the dev",
    "furniture points), and cabinets against a cell's side wall hide the wall tip that open cells need (cell",
    "rows with furniture beside every opening at the door rate lose 3.4-4.0 points, from 4.6-5.2 without",
    "`jamb_tip_radius_m`).",
    "",
    "Tests: `plugins/selros-segmenters/tests/test_segmenters_floorplans.py` checks the furniture",
    "statistics on a drawn plan, that generated furniture narrows doorways and passages but never closes",
    "a door (and that `furnished_openings` counts a box against a wall beside a door, not a leg there), that",
    "open cells rarely have a cabinet or pillar at their opening (at most 3 % of doorways over four cell",
    "plans), and that `voronoi`, `morphological` and `distance` lose at most 3 IoU points to furniture on",
    "five generated plans (and segment a furnished office nearly as its plain version), that generated",
    "cell plans have rows of small cells open across their width and that all three segmenters split",
    "them into their cells (at least 15 points above `max_cell_opening_m: 0`);",
    "`test_segmenters_voronoi.py` that open cells along a hall are split off while the jambs of doors",
    "on both walls of a corridor do not cut it, and that a table across an office does not cut it while",
    "its door still does, and (with `distance` and `morphological`) that a pillar against a cell's side",
    "wall behind its opening does not hide the wall's end from `jamb_tip_radius_m`;",
    "`test_segmenters_common.py` that compact free-standing blobs count as free and thin wall pieces do",
    "not, and that two round pillars in a narrow room split it only when they count as walls.",
    "",
    "`vrf` on furnished reachable-position maps (the `## vrf on release homes` section below) loses",
    "about 11 IoU points against the same maps empty. Its cuts are good: merged perfectly, its",
    "segments would lose 4.2 (ProcTHOR) and 6.6 (simulator). The points are lost in its learned merge",
    "of pieces. On furnished ProcTHOR maps it merges 64 of the 123 first-round pairs that lie in one",
    "room, 15 of them wrongly. The pairs it misses are large pieces whose border carries a doorway",
    "score of about 0.54 (pairs it merges: 0.32; true doorways: 0.90): the node model half-believes",
    "that narrowings between furniture are doorways. This round, retraining the merge model was not",
    "kept. Tried: about ten times more generated pairs, balanced or weighted classes,",
    "depth-2 trees, and features of the obstacles around the border. CV objective 81.5-83.1 against",
    "82.2 for the shipped model; the furnished ProcTHOR loss was -9.6 to -15.0 against -11.1, and the",
    "one model at -9.6 cost Bormann 3 points. A generated validation set, the place to choose a model",
    "without the benchmark, ranked them otherwise (all 0.6-1.4 above the shipped model, its best the",
    "benchmark's worst). The next lever is evidence of what bounds a narrowing (furniture depth,",
    "obstacle shape on both sides) in the node model, not more pairs of the same features.",
]


def render(results: dict[str, dict], memory: dict[str, tuple], missing: list[str],
           extra: list[str] | None = None) -> str:
    lines = [
        "# Geometric segmentation benchmark",
        "",
        "Generated by `nice .venv/bin/python benchmarks/segmentation.py` (issues 4 and 12). Scores are",
        "mean IoU / MSIoU in % over free pixels (`selros_core.metrics.segmentation_metrics`",
        "with `mask=free`); times are the median over maps of the `segment()` call alone",
        "(one warm-up call first; per map the fastest of three calls, or one call when it takes",
        "over a second). The machine's 2 cores",
        "are shared with other work, so wall-clock times vary with its load; the CPU time of",
        "the call (`time.process_time`, OpenCV limited to one thread) does not and is the",
        "figure compared with the reference. Default parameters throughout: nothing is",
        "tuned per map.",
        "",
        "Data: the five Bormann et al. (ICRA 2016) floor plans of `../shared/data/ipa-maps`",
        "at 0.05 m/px (free = grey > 250, ground truth = white regions of",
        "`NAME_gt_segmentation.png`), empty and furnished; the SeLRoS release homes of",
        "`../shared/data/selros30-dev` at 0.02 m/px (free = non-black pixels of",
        "`vrf/NN_segmented.png`, ground truth `ground_truth/NN_ground_truth.png` read with",
        "`read_label_image(min_pixels=300)`).",
        "",
        f"Bormann ground truth: white regions of fewer than {GT_MIN_PIXELS} pixels are specks between",
        "anti-aliased line pixels, not rooms (`lab_ipa` has 268 of 1-20 pixels beside its 11 rooms);",
        "they are left out. The last column of the first table gives our IoU with them counted as",
        "rooms. The reference figures cannot have counted them: `lab_ipa` would then score at most",
        "11/279 = 4 %, capping a five-map mean at 81 %, below the reference Voronoi's 82.6.",
        "",
        "## Bormann floor plans",
        "",
        "| segmenter | empty IoU / MSIoU | furnished IoU / MSIoU | median CPU time empty / furnished "
        "| median wall time empty / furnished | IPA C++ IoU empty / furnished | IPA C++ time "
        "| IoU empty / furnished, specks counted |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, groups in results.items():
        empty, furnished = groups["empty"], groups["furnished"]
        ref = IPA_REFERENCE[name]
        lines.append(
            f"| `{name}` | {mean_pct(empty['iou'])} / {mean_pct(empty['msiou'])} "
            f"| {mean_pct(furnished['iou'])} / {mean_pct(furnished['msiou'])} "
            f"| {median_s(empty['cpu_seconds'])} / {median_s(furnished['cpu_seconds'])} "
            f"| {median_s(empty['seconds'])} / {median_s(furnished['seconds'])} | {ref[0]} / {ref[1]} | {ref[2]} "
            f"| {mean_pct(empty['unfiltered_iou'])} / {mean_pct(furnished['unfiltered_iou'])} |")
    lines += extra or []
    if any("homes" in groups for groups in results.values()):
        lines += ["", "## SeLRoS release homes", "",
                  "| segmenter | IoU / MSIoU | median CPU time | median wall time "
                  "| reference IoU, homes 01-10 / all 30 homes |",
                  "|---|---|---|---|---|"]
        for name, groups in results.items():
            if "homes" in groups:
                homes = groups["homes"]
                lines.append(f"| `{name}` | {mean_pct(homes['iou'])} / {mean_pct(homes['msiou'])} "
                             f"| {median_s(homes['cpu_seconds'])} | {median_s(homes['seconds'])} "
                             f"| {HOME_REFERENCE.get(name, '-')} |")
    lines += target_lines(results, memory)
    if memory:
        lines += ["", f"## Peak memory on a {MEMORY_MAP_SIZE} x {MEMORY_MAP_SIZE} pixel map", "",
                  "The furnished `office_a` plan tiled to 2000 x 2000 pixels at 0.05 m/px, segmented once",
                  "in a fresh process; peak resident set size of the whole process during the call",
                  "(Python, numpy, OpenCV and the map included; the kernel's peak mark is reset just",
                  "before the call) and its increase over the resident size before the call.",
                  "", "| segmenter | peak RSS during the call | increase during the call | CPU time |", "|---|---|---|---|"]
        for name, (peak, increase, seconds) in memory.items():
            lines.append(f"| `{name}` | {peak:.0f} MiB | {increase:.0f} MiB | {seconds:.2f} s |")
    lines += ["", "## Per map", ""]
    for name, groups in results.items():
        lines += [f"### `{name}`", "", "| group | map | IoU | MSIoU | segments / rooms | CPU time | wall time |",
                  "|---|---|---|---|---|---|---|"]
        for group, values in groups.items():
            for map_name, iou, msiou, segments, rooms, cpu_seconds, seconds in values["per_map"]:
                lines.append(f"| {group} | {map_name} | {100 * iou:.1f} | {100 * msiou:.1f} "
                             f"| {segments} / {rooms} | {cpu_seconds:.3f} s | {seconds:.3f} s |")
        lines.append("")
    if missing:
        lines += ["## Not benchmarked", ""] + [f"- {note}" for note in missing] + [""]
    return "\n".join(lines + kept_sections(REPO / "docs" / "segmentation.md", lines))


KEPT_SECTIONS = ("## vrf on release homes",)  # benchmarks/segmentation_homes.py's, kept when it is not rerun


def kept_sections(path: Path, new_lines: list[str]) -> list[str]:
    """The lines of the ``KEPT_SECTIONS`` of the current document that ``new_lines`` lack, each up to the next
    ``## `` heading."""
    if not path.exists():
        return []
    kept, keeping = [], False
    for line in path.read_text().splitlines():
        if line.startswith("## "):
            keeping = line.strip() in KEPT_SECTIONS and line not in new_lines
        if keeping:
            kept.append(line)
    return [""] + kept if kept else []


def parse_overrides(settings: list[str]) -> dict[str, dict]:
    """``["distance.threshold_choice=global"]`` -> ``{"distance": {"threshold_choice": "global"}}``."""
    overrides: dict[str, dict] = {}
    for setting in settings:
        target, _, value = setting.partition("=")
        name, _, key = target.partition(".")
        if not (value and key and name in SEGMENTERS):
            sys.exit(f"--set {setting}: expected NAME.KEY=VALUE with NAME one of {', '.join(SEGMENTERS)}")
        overrides.setdefault(name, {})[key] = yaml.safe_load(value)
    return overrides


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", action="append", choices=SEGMENTERS, help="benchmark only this segmenter")
    parser.add_argument("--no-docs", action="store_true", help="print only, do not write docs/segmentation.md")
    parser.add_argument("--set", action="append", default=[], metavar="NAME.KEY=VALUE",
                        help="a non-default parameter, e.g. distance.threshold_choice=global "
                             "(implies --no-docs: the document shows the defaults)")
    parser.add_argument("--no-cv", action="store_true", help="skip the cross-validation of thresholds")
    parser.add_argument("--memory-child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    if args.memory_child:
        measure_memory_here(args.memory_child)
        return
    if not (DATA / "ipa-maps").is_dir():
        sys.exit(f"benchmark data not found in {DATA}; see ../shared/data/README.md")
    overrides = parse_overrides(args.set)
    names, missing = available(tuple(args.only or SEGMENTERS))
    for note in missing:
        print("skipping", note)
    cases = ipa_cases(DATA / "ipa-maps") + home_cases(DATA / "selros30-dev")
    results, memory = {}, {}
    for name in names:
        results[name] = run_segmenter(name, cases, overrides.get(name))
        for group, values in results[name].items():
            print(f"{name:14s} {group:10s} IoU {mean_pct(values['iou'])}  MSIoU {mean_pct(values['msiou'])}  "
                  f"median CPU {median_s(values['cpu_seconds'])}  wall {median_s(values['seconds'])}")
        if name in overrides:
            continue  # the memory child runs the defaults
        memory[name] = measure_memory(name)
        print(f"{name:14s} 2000x2000 map: peak RSS {memory[name][0]:.0f} MiB "
              f"(+{memory[name][1]:.0f} MiB during the call), CPU {memory[name][2]:.2f} s")
    extra: list[str] = []
    if not args.no_cv:
        parts = {"Bormann dev maps": [case for case in cases if case.group in ("empty", "furnished")],
                 "generated plans": corpus_cases() + cell_cases() + office_cases(),
                 "homes": [case for case in cases if case.group == "homes"] + simulated_home_cases()}
        validations = []
        for name in names:
            if name in CV_GRIDS:
                start = time.perf_counter()
                validations.append(cross_validate(name, parts))
                print(f"{name:14s} cross-validated in {time.perf_counter() - start:.0f} s")
        extra += cv_lines(validations) + furniture_lines(parts["Bormann dev maps"] + parts["generated plans"])
        extra += FURNITURE_NOTES
        if "vrf" in names:
            extra += [""] + home_tables()
        print("\n".join(extra))
    if not (args.no_docs or overrides):
        (REPO / "docs" / "segmentation.md").write_text(render(results, memory, missing, extra))
        print("wrote docs/segmentation.md")


if __name__ == "__main__":
    main()
