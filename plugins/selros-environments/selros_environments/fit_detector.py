"""Fit the detic-like detector model to the object lists of SeLRoS release homes.

    python -m selros_environments.fit_detector ../shared/data/selros30-dev [--homes 01,02,...] [--count 120]
        [--source simulator|procthor|mixed] [--houses ../shared/data/procthor] [--out PATH] [--start PATH]

For each kind of home (``02m``: release ids up to 20, ``025m``: ids above 20) the
statistics of :mod:`.list_statistics` are measured on the release homes' lists
(read with ``selros_datasets.release``), and the rates of a
:class:`.detic_like.DeticLikeModel` are searched so that the same statistics on
``--count`` generated release-like homes of that kind match them. Writes the models
file (default: the ``detic_like.yaml`` shipped with this package) with the dev and
generated statistics beside the rates. ``--homes`` fits on some homes only (a fold).
The search starts from the model's defaults, or from the rates of ``--start FILE``
(the shipped fit started from the nine-rate fit before room agreement,
``detic_like_nine_rates.yaml``: a refit that moves them only where the statistics ask).

The statistics matched: labels per segment, the shares of the label classes, the
home-wide share, how alike the lists of two segments of one room and of two rooms are (their mean
Jaccard similarity), and per room type the share of its segments that name one of its
signature objects, the share that name another type's
(:data:`.list_statistics.SIGNATURES`) and the share of the other types' segments that name
one of its signatures; a per-type share counts as far off as its
binomial standard error on the release homes' segments of that type allows. The share
of a type's labels that name other rooms' objects is printed beside them, not matched:
no rate of the model sets it per type.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from selros_core import SelrosError

from .detic_like import (KINDS, MODELS_FILE, DeticLikeModel, draw_home_wide, load_models, object_types_by_room,
                         room_labels, room_rng, scene_rng)
from .list_statistics import SIGNATURES, SegmentContext, home_statistics, room_neighbours, segment_contexts, summarise

TARGETS = ("labels_per_segment", "own_share", "neighbour_share", "elsewhere_share", "nowhere_share",
           "home_wide_share")
SIMILARITY_TARGETS = ("same_room_jaccard", "other_room_jaccard")  # held as loosely as their standard error asks
# per-type shares matched, and what they are shares of
ROOM_TARGETS = {**{f"{room}_{which}_signature": f"{room}_segments"
                   for room in SIGNATURES for which in ("own", "other")},
                **{f"{room}_elsewhere_signature": f"{room}_elsewhere_segments" for room in SIGNATURES}}
SHARE_TOLERANCE = 0.02  # a share this far off costs as much as labels per segment 5 % off
COUNT_TOLERANCE = 0.05
ROOM_TOLERANCE = 0.03  # the least tolerance of a per-type share (above it: its standard error on dev)
STEPS = {"own_rate": 0.1, "neighbour_rate": 0.05, "far_rate": 0.02, "salience": 0.5, "leak_salience": 0.5,
         "home_wide_labels": 2.0, "home_wide_rate": 0.1, "fixtures": 1.0, "hallucinations": 1.0,
         "room_agreement": 0.2}
LOWER = {"leak_salience": -4.0}
UPPER = {"own_rate": 1.0, "neighbour_rate": 1.0, "far_rate": 1.0, "home_wide_rate": 1.0, "room_agreement": 1.0,
         "salience": 4.0, "leak_salience": 4.0}


def release_kind(home_id: str) -> str:
    """The kind of a release home: ``02m`` for ids up to 20 (homes 01-20), ``025m`` above."""
    return "025m" if int(home_id) > 20 else "02m"


def release_statistics(directory: str, home_ids: list[str] | None = None) -> dict[str, dict[str, dict[str, float]]]:
    """:func:`.list_statistics.home_statistics` of the release homes: kind -> home id -> statistics."""
    try:
        from selros_datasets.release import read_release_home, release_home_ids
    except ImportError as error:
        raise SelrosError(f"fitting reads the release with selros-datasets, which is not installed ({error})") from None
    known = release_home_ids(directory)
    unknown = sorted(set(home_ids or []) - set(known))
    if unknown:
        raise SelrosError(f"homes {', '.join(unknown)} are not in {directory}; its homes are {', '.join(known)}")
    by_kind: dict[str, dict[str, dict[str, float]]] = {}
    for home_id in home_ids or known:
        scene = read_release_home(directory, home_id)
        if scene.ground_truth is None or scene.objects is None:
            raise SelrosError(f"release home {home_id} of {directory} has no ground truth or no object lists")
        contexts = segment_contexts(scene.segmentation, scene.ground_truth.labels, scene.ground_truth.types,
                                    scene.map.resolution)
        by_kind.setdefault(release_kind(home_id), {})[home_id] = home_statistics(scene.objects, contexts)
    return by_kind


@dataclass
class GeneratedHome:
    """What the model's lists of one generated home depend on."""

    scene_id: str
    types_by_room: dict[int, list[str]]
    neighbours: dict[int, set[int]]
    contexts: dict[int, SegmentContext]  # every segment's, with the ground-truth room it lies in


def generated_homes(kind: str, count: int, seed: int = 0, source: str = "simulator", houses: str = "",
                    resolution: float = 0.02) -> list[GeneratedHome]:
    """``count`` release-like homes of a kind, reduced to what the lists need."""
    from .corpus import corpus_home

    homes = []
    for index in range(count):
        scene = corpus_home(index, kind, seed=seed, resolution=resolution, detector=DeticLikeModel(), source=source,
                            houses=houses)
        gt, types = scene.ground_truth.labels, scene.ground_truth.types
        contexts = segment_contexts(scene.segmentation, gt, types, scene.map.resolution)
        homes.append(GeneratedHome(scene.id, object_types_by_room(scene), room_neighbours(gt, scene.map.resolution),
                                   contexts))
    return homes


def generated_summary(homes: list[GeneratedHome], model: DeticLikeModel, seed: int = 0) -> dict[str, float]:
    """The statistics of the model's lists on generated homes (the same draws for any rates)."""
    statistics = []
    for home in homes:
        wide = draw_home_wide(home.types_by_room, model, scene_rng(seed, home.scene_id, "home"))
        lists = {segment: room_labels(context.room, home.types_by_room, home.neighbours, wide, model,
                                      scene_rng(seed, home.scene_id, "segment", segment),
                                      room_rng(seed, home.scene_id, context.room))
                 for segment, context in home.contexts.items()}
        statistics.append(home_statistics(lists, home.contexts))
    return summarise(statistics)


def room_tolerance(target: dict[str, float], key: str) -> float:
    """The standard error of a per-type share of the target (smoothed, so that a share of 0 or 1 of a few
    segments is no certainty), at least :data:`ROOM_TOLERANCE`."""
    count = target[ROOM_TARGETS[key]]
    share = (target[key] * count + 1) / (count + 2)
    return max(ROOM_TOLERANCE, float(np.sqrt(share * (1 - share) / max(count, 1.0))))


def mismatch(generated: dict[str, float], target: dict[str, float]) -> float:
    """How far generated statistics are from the target ones (squared, in tolerances)."""
    cost = ((generated["labels_per_segment"] / max(target["labels_per_segment"], 1e-9) - 1) / COUNT_TOLERANCE) ** 2
    for key in TARGETS[1:]:
        cost += ((generated[key] - target[key]) / SHARE_TOLERANCE) ** 2
    for key in SIMILARITY_TARGETS:
        cost += ((generated[key] - target[key]) / max(SHARE_TOLERANCE, target[f"{key}_error"])) ** 2
    for key, count in ROOM_TARGETS.items():
        if target[count]:
            cost += ((generated[key] - target[key]) / room_tolerance(target, key)) ** 2
    return float(cost)


def fit_model(homes: list[GeneratedHome], target: dict[str, float], rounds: int = 6,
              start: DeticLikeModel | None = None) -> DeticLikeModel:
    """Coordinate search of the rates from ``start`` (default: the defaults): each rate moves by its step while
    that lowers the mismatch; the steps halve after every round."""
    model = start or DeticLikeModel()
    best = mismatch(generated_summary(homes, model), target)
    steps = dict(STEPS)
    for _ in range(rounds):
        for key, step in steps.items():
            improved = True
            while improved:
                improved = False
                for direction in (1, -1):
                    value = float(np.clip(getattr(model, key) + direction * step, LOWER.get(key, 0.0),
                                          UPPER.get(key, np.inf)))
                    candidate = model.model_copy(update={key: round(value, 4)})
                    cost = mismatch(generated_summary(homes, candidate), target)
                    if cost < best - 1e-9:
                        model, best, improved = candidate, cost, True
                        break
        steps = {key: step / 2 for key, step in steps.items()}
    return model


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m selros_environments.fit_detector", description=__doc__.split("\n")[0])
    parser.add_argument("release", help="a SeLRoS release directory (e.g. ../shared/data/selros30-dev)")
    parser.add_argument("--homes", default="", help="comma-separated home ids to fit on (default: all)")
    parser.add_argument("--count", type=int, default=120, help="generated homes per kind (default 120)")
    parser.add_argument("--source", default="simulator", choices=("simulator", "procthor", "mixed"),
                        help="where the generated homes come from (see selros_environments.corpus)")
    parser.add_argument("--houses", default="", help="ProcTHOR houses for --source procthor / mixed")
    parser.add_argument("--out", default=str(Path(__file__).with_name(MODELS_FILE)), help="models file to write")
    parser.add_argument("--start", default="", help="models file whose rates the search starts from (default: the "
                        "model's defaults)")
    args = parser.parse_args(argv)
    homes = [h.strip() for h in args.homes.split(",") if h.strip()] or None
    try:
        dev = release_statistics(args.release, homes)
        document: dict = {"command": "python -m selros_environments.fit_detector " + " ".join(argv or sys.argv[1:]),
                          "fitted_on": {}, "dev": {}, "generated": {}, "models": {}}
        starts = load_models(args.start).models if args.start else {}
        for kind, statistics in sorted(dev.items()):
            target = summarise(list(statistics.values()))
            generated = generated_homes(kind, args.count, source=args.source, houses=args.houses)
            model = fit_model(generated, target, start=starts.get(kind))
            fitted = generated_summary(generated, model)
            document["fitted_on"][kind] = sorted(statistics)
            document["dev"][kind] = {k: round(float(v), 4) for k, v in target.items()}
            document["generated"][kind] = {k: round(float(v), 4) for k, v in fitted.items()}
            document["models"][kind] = model.model_dump()
            print(f"{kind}: {model.model_dump()}")
            for key in ("segments_per_home", *TARGETS, *SIMILARITY_TARGETS, "anywhere_share", "home_wide_per_home",
                        *ROOM_TARGETS, *(f"{room}_away_share" for room in SIGNATURES)):
                print(f"  {key:20s} dev {target[key]:7.3f}  generated {fitted[key]:7.3f}")
        previous = load_models(args.out).models if Path(args.out).is_file() else {}
        for kind in KINDS:  # a kind the fitted homes do not cover keeps the previous rates
            if kind not in document["models"]:
                document["models"][kind] = previous.get(kind, DeticLikeModel()).model_dump()
    except SelrosError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    Path(args.out).write_text(yaml.safe_dump(document, sort_keys=False))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
