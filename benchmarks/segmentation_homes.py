"""`vrf` on release homes and AI2-THOR-like maps, its parameters chosen by cross-validation (issue 12).

The maps, grouped by source:

* the dev homes of ``../shared/data/selros30-dev`` (01-10 and the small blocky homes
  21-25; free = non-black pixels of ``vrf/NN_segmented.png``), 0.02 m/px;
* the five Bormann floor plans of ``../shared/data/ipa-maps``, plain and furnished, 0.05 m/px,
  and ten generated Bormann-like plans (``selros_segmenters.floorplans``, seeds of
  ``benchmarks/segmentation.py``'s corpus), plain and furnished;
* the 40 ProcTHOR houses of ``../shared/data/procthor`` drawn as AI2-THOR's reachable
  positions (0.25 m lattice, agent radius 0.2 m, no walls), with and without furniture;
* homes of the embedded simulator (seeds 9000-9019, never used for training) drawn the
  same way, with and without furniture;
* small homes like 21-25 (``SMALL_HOMES`` simulator homes of the release-like corpus's
  ``025m`` kind, ``selros_environments.corpus``: rooms of 0.3-0.5 times the usual area,
  clutter, the 0.25 m lattice; corpus seed ``SMALL_HOMES_SEED``), with and without furniture.

Every combination of ``GRID`` is run on every map. A combination is *chosen* on a set
of maps by the mean over the six sources (dev homes, Bormann plans, generated
plans, ProcTHOR houses, simulated homes, small simulated homes) of each source's mean IoU. The
cross-validated figure of a map is its score under the combination chosen without
it: each dev home and each Bormann plan (plain and furnished together) is one fold,
the generated plans, ProcTHOR houses and (small) simulated homes fall into five folds each
(a map with and without furniture in the same fold). The in-sample figure is the score under the
combination chosen on all maps. The VRF weights never saw any of these maps: they are
trained on generated offices and simulator homes of other seeds
(``python -m selros_segmenters.vrf_train``).

Run (from the repository root)::

    nice .venv/bin/python benchmarks/segmentation_homes.py            # print, and rewrite the section of docs/segmentation.md
    nice .venv/bin/python benchmarks/segmentation_homes.py --no-docs  # print only
    nice .venv/bin/python benchmarks/segmentation_homes.py --set weights=/tmp/w.json --set small_obstacle_m=1.5

``benchmarks/segmentation.py`` includes the same section (:func:`home_tables`).
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import yaml
from selros_core.errors import SelrosError, collect_segmentation_warnings
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import OccupancyMap

sys.path.insert(0, str(Path(__file__).resolve().parent))
from segmentation import (DATA, REPO, corpus_cases, fold_choices, grid_candidates, home_cases,  # noqa: E402
                          ipa_cases, objective)

SECTION = "## vrf on release homes"
# Cut parameters only (the graph is built once per map). Earlier grids on the same maps also
# tried doorway_threshold 0.2 and 0.35, min_room_area_m2 0.5 and 1.5, max_merge_area_m2 10, 20 and 80,
# merge_border_fraction 0.15,
# min_cut_spacing_m 0.6 (now 0.35) and small_obstacle_m 4 and 6 (a graph parameter): no fold chose them.
# merge_score_threshold None skips the learned merge.
GRID = {"doorway_threshold": (0.05, 0.1), "merge_border_fraction": (0.2, 0.3, 0.4),
        "merge_score_threshold": (None, 1.0, 1.5, 2.0)}
SIMULATOR_SEEDS = range(9000, 9020)
SMALL_HOMES, SMALL_HOMES_SEED = 30, 12  # the semantic benchmarks' release-like corpora use other seeds
OFFICE_PLANS = 10  # generated Bormann-like plans (selros_segmenters.floorplans), plain and furnished
GENERATED_FOLDS = 5
# The authors' VRF output on the release homes (``../shared/data/README.md``; IoU, same metric).
AUTHORS_VRF = {"dev homes 01-10": 60.2, "dev homes 21-25": 54.7}
GROUPS = ("dev homes 01-10", "dev homes 21-25", "Bormann plain", "Bormann furnished", "generated offices, plain",
          "generated offices, furnished", "ProcTHOR reachable, furnished", "ProcTHOR reachable, empty",
          "simulator reachable, furnished", "simulator reachable, empty", "small simulated, furnished",
          "small simulated, empty")
SOURCE = {"dev homes 01-10": "dev homes", "dev homes 21-25": "dev homes", "Bormann plain": "Bormann",
          "Bormann furnished": "Bormann", "generated offices, plain": "offices",
          "generated offices, furnished": "offices", "ProcTHOR reachable, furnished": "ProcTHOR",
          "ProcTHOR reachable, empty": "ProcTHOR", "simulator reachable, furnished": "simulator",
          "simulator reachable, empty": "simulator", "small simulated, furnished": "small homes",
          "small simulated, empty": "small homes"}


@dataclass
class Map:
    group: str
    name: str
    fold: str
    free: np.ndarray
    rooms: np.ndarray
    resolution: float


def reachable_maps() -> tuple[list[Map], list[str]]:
    """The ProcTHOR houses and (small) simulated homes as reachable-position maps, with and without furniture."""
    from selros_environments.corpus import home_seed, simulated_home
    from selros_environments.reachable import ReachableGrid
    from selros_environments.simulator import generate_home

    def scene_map(scene, group: str, name: str, fold: str) -> Map:
        free = scene.map.free
        return Map(group, name, fold, free, np.where(free, scene.ground_truth.labels, 0), scene.map.resolution)

    maps, notes = [], []
    for index, seed in enumerate(SIMULATOR_SEEDS):
        for furnished in (True, False):
            scene = generate_home(seed, reachable=ReachableGrid(), furniture_in_map=furnished)
            group = f"simulator reachable, {'furnished' if furnished else 'empty'}"
            maps.append(scene_map(scene, group, str(seed), f"simulator {index % GENERATED_FOLDS}"))
    for index in range(SMALL_HOMES):
        seed = home_seed(SMALL_HOMES_SEED, "025m", index)
        for furnished in (True, False):
            scene, _ = simulated_home("025m", seed, 0.02, ReachableGrid(), furnished)
            group = f"small simulated, {'furnished' if furnished else 'empty'}"
            maps.append(scene_map(scene, group, f"small-{index}", f"small homes {index % GENERATED_FOLDS}"))
    try:
        from selros_environments.procthor import house_to_scene, iter_houses

        index = 0
        for split in ("train", "val"):
            for house_id, house in iter_houses(DATA / "procthor" / f"tiny-{split}.jsonl.gz"):
                for furnished in (True, False):
                    scene = house_to_scene(house, house_id=house_id, reachable=ReachableGrid(),
                                           furniture_in_map=furnished)
                    group = f"ProcTHOR reachable, {'furnished' if furnished else 'empty'}"
                    maps.append(scene_map(scene, group, f"{split}-{house_id}", f"ProcTHOR {index % GENERATED_FOLDS}"))
                index += 1
    except SelrosError as error:
        notes.append(f"ProcTHOR houses left out: {error}")
    return maps, notes


def all_maps() -> tuple[list[Map], list[str]]:
    maps = []
    for case in home_cases(DATA / "selros30-dev"):
        group = "dev homes 21-25" if int(case.name) > 20 else "dev homes 01-10"
        maps.append(Map(group, case.name, f"home {case.name}", case.free, case.gt, case.resolution))
    for case in ipa_cases(DATA / "ipa-maps"):
        group = "Bormann plain" if case.group == "empty" else "Bormann furnished"
        maps.append(Map(group, case.name, f"Bormann {case.name}", case.free, case.gt, case.resolution))
    offices = corpus_cases(OFFICE_PLANS)
    names = sorted({case.name for case in offices})
    for case in offices:
        group = "generated offices, plain" if case.group == "generated plain" else "generated offices, furnished"
        fold = f"offices {names.index(case.name) % GENERATED_FOLDS}"
        maps.append(Map(group, case.name, fold, case.free, case.gt, case.resolution))
    generated, notes = reachable_maps()
    return maps + generated, notes


def perfect_merge(labels: np.ndarray, rooms: np.ndarray) -> np.ndarray:
    """``labels`` with every segment joined to the others whose free pixels lie mostly in the same true room.

    What an oracle merge of the segments scores tells cuts from merges: a furnished map
    that loses against the same map empty after the merge, but not before it, was cut
    well and merged badly.
    """
    from selros_segmenters.common import majority_rooms

    return np.where(labels > 0, majority_rooms(labels, rooms)[labels], 0)


def run_grid(maps: list[Map], combos: list[dict], fixed: dict | None = None) -> dict[str, np.ndarray]:
    """IoU, IoU after a perfect merge, segment counts, room counts, warned flags and CPU seconds:
    arrays of (maps, combinations).

    The graph and doorway marginals of a map are computed once (``VRFSegmenter.doorways``;
    ``GRID`` holds cut parameters only) and cut with every combination; a run's CPU
    time is both parts. ``fixed`` holds further non-default parameters of every run
    (e.g. other weights).
    """
    registry = default_registry()
    base = registry.create("segmenter", "vrf", fixed or {})
    segmenters = [registry.create("segmenter", "vrf", {**(fixed or {}), **params}) for params in combos]
    shape = (len(maps), len(combos))
    out = {key: np.zeros(shape) for key in ("iou", "perfect", "segments", "rooms", "warned", "cpu")}
    for i, item in enumerate(maps):
        start = time.process_time()
        doorways = base.doorways(OccupancyMap.from_free(item.free, item.resolution))
        graph_seconds = time.process_time() - start
        for j, segmenter in enumerate(segmenters):
            start = time.process_time()
            labels, notes = collect_segmentation_warnings(segmenter.cut, doorways)
            out["cpu"][i, j] = graph_seconds + time.process_time() - start
            scores = segmentation_metrics(item.rooms, labels, mask=item.free)
            out["iou"][i, j] = scores["iou"]
            out["perfect"][i, j] = segmentation_metrics(item.rooms, perfect_merge(labels, item.rooms),
                                                        mask=item.free)["iou"]
            out["segments"][i, j] = scores["segments"]
            out["rooms"][i, j] = scores["gt_rooms"]
            out["warned"][i, j] = bool(notes)
    return out


def default_index(combos: list[dict]) -> int | None:
    from selros_segmenters.vrf import VRFSegmenter

    defaults = VRFSegmenter.Params()
    for j, params in enumerate(combos):
        if all(getattr(defaults, key) == value for key, value in params.items()):
            return j
    return None


def home_tables(fixed: dict | None = None) -> list[str]:
    """Run the grid and cross-validation on :func:`all_maps`; print the figures and return the markdown section.

    ``fixed``: further non-default vrf parameters of every run (the section then says so).
    """
    maps, notes = all_maps()
    combos = grid_candidates(GRID)
    started = time.time()
    grid = run_grid(maps, combos, fixed)
    elapsed = time.time() - started
    scores, sources = grid["iou"].T, np.array([SOURCE[m.group] for m in maps])
    best = int(np.argmax(objective(scores, sources, np.ones(len(maps), dtype=bool))))
    cv_scores, chosen = fold_choices(scores, sources, np.array([m.fold for m in maps]))
    default = None if fixed else default_index(combos)
    groups = np.array([m.group for m in maps])
    describe = lambda j: ", ".join(f"{key} {value}" for key, value in combos[j].items())  # noqa: E731

    lines = [SECTION, "",
             "Generated by `nice .venv/bin/python benchmarks/segmentation_homes.py` (also part of",
             "`benchmarks/segmentation.py`). Mean IoU (%) over free pixels. The parameter grid",
             f"({'; '.join(f'`{k}` {list(v)}' for k, v in GRID.items())}) is run on every map; a",
             "combination is chosen by the mean over six sources (dev homes, Bormann plans, generated",
             "Bormann-like plans, ProcTHOR houses, simulated homes, small simulated homes) of each source's",
             "mean IoU.",
             "*Cross-validated*: each map scored with the combination chosen without it",
             "(leave-one-home-out over the 15 dev homes, leave-one-plan-out over the Bormann plans, five",
             "folds over each generated source, a map with and without furniture in the same fold); this is the",
             "result. *In-sample*: every map scored with the combination chosen on all maps",
             f"({describe(best)}). *Shipped defaults*: "
             + (f"{describe(default)}." if default is not None else
                f"not run (further parameters: {fixed}); that column repeats in-sample." if fixed else
                "not in the grid; that column repeats in-sample."),
             "The VRF weights (node model and merge model) were trained on generated maps only (offices and",
             "simulator homes of other seeds, `python -m selros_segmenters.vrf_train`); ProcTHOR houses are drawn as",
             "AI2-THOR reachable positions on a 0.25 m lattice (agent radius 0.2 m) by",
             "`selros_environments.reachable`. `merge_score_threshold` None skips the learned merge of adjacent",
             "pieces (`vrf.learned_merge`). *One segment* counts maps of three or more rooms",
             "returned as one segment; *warned* counts maps whose result carried a `SegmentationWarning`",
             "(it fires only for free space larger or longer than one room, `vrf.likely_several_rooms`).",
             "*Perfect merge*: the shipped defaults' segments joined by their majority true room, what an",
             "ideal merge step would score: where it stays high on furnished maps, the cuts are right and",
             "the merge loses. *Small simulated* homes are the simulator homes of the release-like corpus's",
             "`025m` kind (`selros_environments.corpus`: rooms of 0.3-0.5 times the usual area, clutter, the",
             "0.25 m lattice), the generated likes of homes 21-30.",
             "Earlier grids on the same maps also tried `doorway_threshold` 0.2 and 0.35 (against 0.1),",
             "`min_room_area_m2` 0.5 and 1.5 (against 1.0), `max_merge_area_m2` 10, 20 and 80 (against 40),",
             "`merge_border_fraction` 0.15,",
             "`min_cut_spacing_m` 0.6 (against 0.35) and",
             "`small_obstacle_m` 4 and 6 (against 2.5); no fold chose them. The",
             "training choices (reachable-position homes at scales 0.6-1.0, `small_obstacle_m` 2.5) were made",
             "on the ProcTHOR and simulator maps only (`plugins/selros-segmenters/README.md`).",
             "Before issue 12 (weights and defaults of commit a6dc008) `vrf` scored 67.1 on dev homes 01-10",
             "and 23.9 on dev homes 21-25, four of those five in one segment; 81.4 / 80.5 on the Bormann plans.",
             "Before the learned merge (commit c50d6eb) furnished reachable maps lost 14.4 (ProcTHOR) and 11.2",
             "(simulator) points against the same maps empty.",
             "",
             "Tried for the small homes (issue 12, fifth round) and not kept; the same 225 maps, doorways of",
             "the shipped node model, the same folds and objective (mean over the six sources; shipped weights",
             "and defaults: cross-validated 82.2, in-sample 82.4). Merge models were run with `doorway_threshold`",
             "(0.03, 0.05, 0.1) x `merge_score_threshold` (None, 1.5, 2, 3), the cut rules at the shipped",
             "defaults beside the shipped cut. Cross-validated / in-sample objective:",
             "",
             "- the merge model retrained on pieces cut at `doorway_threshold` 0.03 (the extra cuts it must",
             "  undo), its maps plus 150 small `025m` homes of another corpus seed: 81.0 / 81.6 (furnished",
             "  ProcTHOR 72.2, dev homes 21-25 54.3); the same cut at 0.1: 81.6 / 82.1;",
             "- a merge feature without scale, the border's doorway marginal over the map's largest (true",
             "  doorways of small homes get marginals of 0.3-0.55, those of large homes about 0.9, so the",
             "  learned merge undoes them): 82.1 / 82.1 (furnished ProcTHOR 76.6); with the 150 small homes",
             "  81.2 / 81.9;",
             "- a room count from the map: where the cut leaves fewer segments than free area / A, cut at the",
             "  next lower doorway marginals (1, 2, 4, ... more nodes) until it does. For every map (A 6 m²,",
             "  in-sample) dev homes 21-25 53.0 -> 70.9 but 01-10 78.7 -> 63.1 and furnished ProcTHOR",
             "  79.4 -> 75.4. Only on maps under 35 / 45 m² of free space or 2.3 / 2.6 m of widest passage",
             "  (A 5 / 6 / 8; 16 combinations): 82.6 / 82.9, dev homes 01-10 71.7, 21-25 69.3 cross-validated.",
             "  Not kept: small homes of two rooms (03, 06: 26-29 m²) are cut like small homes of six, so it",
             "  trades the large homes for the small ones, and its bounds were picked after seeing the dev",
             "  homes' areas;",
             "- the one-segment fallback also for two or three segments on maps `likely_several_rooms`: 81.8 / 82.1;",
             "- the node model (and the merge model) retrained with 100 small `025m` homes added to the",
             "  training maps (grid `doorway_threshold` 0.05-0.5 x `merge_score_threshold` 0.5-1.5): 81.4 / 81.9;",
             "  small simulated homes 69.2 / 77.0 and dev homes 21-25 66.5 cross-validated, but dev homes 01-10",
             "  67.8, furnished ProcTHOR 74.6, furnished simulator 77.9, Bormann 85.2 / 84.8 (furniture",
             "  narrowings become doorways); with 30 small homes 80.7 / 81.8. New node weights would also",
             "  change the semantic corpus's segmentations.",
             "",
             "On homes 21-25 several true room borders carry no narrowing (two rooms' lattices touch along a",
             "straight line): cut at `doorway_threshold` 0.02 without the learned merge, a perfect merge would",
             "still reach only 71.5 there (small simulated homes 73.8 furnished / 80.9 empty).",
             "",
             "| maps | n | cross-validated | in-sample | shipped defaults | perfect merge | authors' VRF "
             "| one segment (>= 3 rooms) | warned | segments / rooms | median CPU time |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    shipped = default if default is not None else best
    for group in GROUPS:
        rows = groups == group
        if not rows.any():
            continue
        collapsed = int(((grid["segments"][rows, shipped] == 1) & (grid["rooms"][rows, shipped] >= 3)).sum())
        ratio = grid["segments"][rows, shipped].sum() / max(grid["rooms"][rows, shipped].sum(), 1)
        line = (f"| {group} | {int(rows.sum())} | {100 * cv_scores[rows].mean():.1f} "
                f"| {100 * grid['iou'][rows, best].mean():.1f} | {100 * grid['iou'][rows, shipped].mean():.1f} "
                f"| {100 * grid['perfect'][rows, shipped].mean():.1f} | {AUTHORS_VRF.get(group, '-')} | {collapsed} | {int(grid['warned'][rows, shipped].sum())} "
                f"| {ratio:.2f} | {statistics.median(grid['cpu'][rows, shipped]):.3f} s |")
        lines.append(line)
    lines += ["", "Furniture: IoU of the furnished maps minus the same maps without furniture "
              "(shipped defaults, cross-validated in brackets; then the same after a perfect merge of the "
              "segments):", ""]
    for furnished, empty in (("Bormann furnished", "Bormann plain"),
                             ("generated offices, furnished", "generated offices, plain"),
                             ("ProcTHOR reachable, furnished", "ProcTHOR reachable, empty"),
                             ("simulator reachable, furnished", "simulator reachable, empty"),
                             ("small simulated, furnished", "small simulated, empty")):
        if (groups == furnished).any() and (groups == empty).any():
            loss = 100 * (grid["iou"][groups == furnished, shipped].mean() - grid["iou"][groups == empty, shipped].mean())
            cv_loss = 100 * (cv_scores[groups == furnished].mean() - cv_scores[groups == empty].mean())
            perfect = 100 * (grid["perfect"][groups == furnished, shipped].mean()
                             - grid["perfect"][groups == empty, shipped].mean())
            lines.append(f"- {furnished.replace(', furnished', '').replace(' furnished', '')}: {loss:+.1f} "
                         f"({cv_loss:+.1f}) points; after a perfect merge {perfect:+.1f}")
    counts: dict[int, int] = {}
    for j in chosen.values():
        counts[j] = counts.get(j, 0) + 1
    lines += ["", f"Choices over the {len(chosen)} folds: "
              + "; ".join(f"{describe(j)}: {n}" for j, n in sorted(counts.items(), key=lambda kv: -kv[1])) + ".",
              "", f"{len(maps)} maps x {len(combos)} combinations in {elapsed:.0f} s wall time on a shared machine."]
    for note in notes or []:
        lines += ["", f"Note: {note}"]
    lines.append("")
    print("\n".join(lines))
    return lines


def write_section(lines: list[str], path: Path = REPO / "docs" / "segmentation.md") -> None:
    """Replace the section of ``path`` (from its heading to the next ``## `` heading) by ``lines``, or append it."""
    text = path.read_text() if path.exists() else ""
    heading = re.search(rf"^{re.escape(SECTION)}$", text, flags=re.MULTILINE)  # the heading, not a mention of it
    start = heading.start() if heading else -1
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + "\n".join(lines)
    else:
        end = text.find("\n## ", start + len(SECTION))
        text = text[:start] + "\n".join(lines).rstrip("\n") + "\n" + ("\n" + text[end + 1:] if end >= 0 else "")
    path.write_text(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--no-docs", action="store_true", help="print only, do not rewrite the docs section")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a further non-default vrf parameter of every run, e.g. weights=/tmp/w.json "
                             "(implies --no-docs)")
    args = parser.parse_args()
    fixed = {}
    for setting in args.set:
        key, _, value = setting.partition("=")
        if not value:
            sys.exit(f"--set {setting}: expected KEY=VALUE")
        fixed[key] = yaml.safe_load(value)
    cv2.setNumThreads(1)
    if not (DATA / "selros30-dev").is_dir():
        sys.exit(f"benchmark data not found in {DATA}; see ../shared/data/README.md")
    lines = home_tables(fixed)
    if not (args.no_docs or fixed):
        write_section(lines)
        print(f"wrote the section {SECTION!r} of docs/segmentation.md")


if __name__ == "__main__":
    main()
