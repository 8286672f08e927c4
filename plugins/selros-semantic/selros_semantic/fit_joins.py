"""Fit the pairwise join model (:mod:`selros_semantic.joins`) on generated release-like homes.

Every pair of neighbouring segments of S in a home of the release-like corpus is
one example: it is positive when both segments overlap the same true room most.
The features are computed with the object evidence of the recipe's offline
reasoner; the fit is L2-regularised logistic regression by Newton's method on
standardised features (deterministic: the same homes give the same weights).

    nice .venv/bin/python -m selros_semantic.fit_joins [--houses ../shared/data/procthor] [--homes 1500] [--seed 0]
        [--recipe examples/selros_release.yaml] [--out plugins/selros-semantic/selros_semantic/knowledge/joins.json]
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from selros_core import GroundTruth, SegmentFacts, SelrosError
from selros_core.metrics import overlap_table
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe
from selros_core.registry import default_registry

from .joins import FEATURES, GEOMETRY_FEATURES, PACKAGED, JoinModel, home_features
from .offline import OfflineReasoner
from .reasoner import segment_evidence

PACKAGED_PATH = Path(__file__).parent / "knowledge" / PACKAGED


@dataclass
class Home:
    """One home as the semantic stage sees it, with its ground truth."""

    id: str
    labels: np.ndarray
    rooms: dict
    facts: list[SegmentFacts]
    gt: GroundTruth
    kind: str = ""
    meta: dict = field(default_factory=dict)


def true_rooms(labels: np.ndarray, gt: np.ndarray) -> dict[int, int]:
    """Segment id -> the true room it overlaps most (0: none; ties go to the smaller room id)."""
    gt_ids, segment_ids, inter, _, _ = overlap_table(gt, labels)
    return {int(seg): int(gt_ids[inter[:, column].argmax()]) if inter[:, column].max() > 0 else 0
            for column, seg in enumerate(segment_ids)}


def corpus_kind(home_id: str) -> str:
    """The kind of a release-like corpus home: the prefix of its id (``02m``, ``025m``)."""
    return home_id.split("-")[0]


def load_homes(scenes, pipeline: Pipeline, kind_of=corpus_kind) -> list[Home]:
    """Segment (or take the given S), interpret and observe every scene the way ``selros eval`` does."""
    homes = []
    for scene in scenes:
        labels = pipeline.segment(scene)
        rooms = pipeline.interpreter.interpret(labels, scene.map.resolution)
        viewpoints, observations = pipeline.observe(scene, labels)
        facts = [SegmentFacts(info=rooms[s], objects=observations[s].objects, viewpoint=viewpoints[s]) for s in rooms]
        homes.append(Home(scene.id, labels, rooms, facts, scene.ground_truth, kind_of(scene.id), scene.meta))
    return homes


def corpus_homes(count: int, houses: str, pipeline: Pipeline, seed: int = 0, resolution: float = 0.05,
                 start: int = 0) -> list[Home]:
    """Homes ``start .. start + count - 1`` of the release-like corpus: ProcTHOR houses of ``houses`` and simulator
    homes mixed (without ``houses``: simulator homes only)."""
    reader = default_registry().create("dataset", "release-like", {"source": "mixed" if houses else "simulator",
                                                                   "houses": houses,
                                                                   "resolution": resolution, "seed": seed})
    location = str(start + count)
    return load_homes((reader.load(location, h) for h in reader.home_ids(location)[start:]), pipeline)


def training_rows(homes: list[Home], backend: OfflineReasoner) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Features, labels (1: one room) and home index of every neighbouring pair of the homes."""
    features, targets, index = [], [], []
    for k, home in enumerate(homes):
        x, y = home_rows(home, backend)
        features.append(x)
        targets.append(y)
        index.append(np.full(len(y), k))
    return (np.concatenate(features) if features else np.zeros((0, len(FEATURES))),
            np.concatenate(targets) if targets else np.zeros(0), np.concatenate(index) if index else np.zeros(0))


def home_rows(home: Home, backend: OfflineReasoner) -> tuple[np.ndarray, np.ndarray]:
    """The feature rows of a home's neighbouring pairs and whether each pair is one true room."""
    evidence = segment_evidence(home.facts, backend.knowledge, backend.settings)
    pairs, rows = home_features(home.facts, evidence.log_q)
    owner = true_rooms(home.labels, home.gt.labels)
    return rows, np.array([float(owner[a] == owner[b] and owner[a] != 0) for a, b in pairs])


def fit_logistic(x: np.ndarray, y: np.ndarray, l2: float = 1.0, iterations: int = 50,
                 trained_on: str = "", features: tuple[str, ...] = FEATURES) -> JoinModel:
    """L2-regularised logistic regression (Newton's method) on standardised features.

    ``l2`` is the penalty on the standardised weights (not on the bias), in units of examples.
    """
    if len(y) == 0 or y.min() == y.max():
        raise SelrosError("fitting the join model needs pairs of both kinds (one room and two rooms); "
                          f"the training homes give {len(y)} pairs, {int(y.sum()) if len(y) else 0} of one room")
    mean = x.mean(axis=0)
    scale = x.std(axis=0)
    scale[scale < 1e-9] = 1.0
    z = np.hstack([np.ones((len(x), 1)), (x - mean) / scale])
    beta = np.zeros(z.shape[1])
    penalty = np.full(z.shape[1], l2)
    penalty[0] = 0.0
    for _ in range(iterations):
        p = 1 / (1 + np.exp(-(z @ beta)))
        gradient = z.T @ (p - y) + penalty * beta
        hessian = (z * (p * (1 - p))[:, None]).T @ z + np.diag(penalty + 1e-9)
        step = np.linalg.solve(hessian, gradient)
        beta -= step
        if np.abs(step).max() < 1e-8:
            break
    return JoinModel(features, mean, scale, beta[1:], float(beta[0]), trained_on)


def pair_scores(model: JoinModel, x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """Log-loss, accuracy at p = 0.5 and ROC AUC of a model on labelled pairs."""
    odds = model.log_odds(x)
    p = 1 / (1 + np.exp(-odds))
    loss = float(-np.mean(y * np.log(np.clip(p, 1e-12, 1)) + (1 - y) * np.log(np.clip(1 - p, 1e-12, 1))))
    order = np.argsort(odds, kind="stable")
    ranks = np.empty(len(odds))
    ranks[order] = np.arange(1, len(odds) + 1)
    positives = y.sum()
    negatives = len(y) - positives
    auc = float((ranks[y == 1].sum() - positives * (positives + 1) / 2) / (positives * negatives)) \
        if positives and negatives else float("nan")
    return {"log_loss": loss, "accuracy": float(np.mean((p >= 0.5) == (y == 1))), "auc": auc,
            "pairs": int(len(y)), "one_room_share": float(y.mean()) if len(y) else 0.0}


def fit_models(x: np.ndarray, y: np.ndarray, l2: float = 1.0, trained_on: str = "") -> tuple[JoinModel, JoinModel]:
    """The join model on all features (the reasoner's) and on the geometry features only (the merger's)."""
    geometry = fit_logistic(x[:, :len(GEOMETRY_FEATURES)], y, l2, trained_on=trained_on, features=GEOMETRY_FEATURES)
    return fit_logistic(x, y, l2, trained_on=trained_on), geometry


def model_file(model: JoinModel, geometry: JoinModel) -> str:
    """The JSON text of the packaged file: the model, and the geometry model's plain weights for the merger."""
    return json.dumps(model.to_json() | {"merger_join_weights": geometry.raw_weights()}, indent=1) + "\n"


def recipe_backend(recipe: str) -> tuple[Pipeline, OfflineReasoner]:
    """The pipeline of a recipe whose backend is the offline reasoner, and that backend."""
    pipeline = Pipeline.from_recipe(load_recipe(recipe))
    if not isinstance(pipeline.backend, OfflineReasoner):
        raise SelrosError(f"recipe {recipe} does not use the offline reasoner as its backend; the join model's "
                          "features come from its object evidence")
    return pipeline, pipeline.backend


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--houses", default=str(Path.cwd().parent / "shared" / "data" / "procthor"),
                        help="ProcTHOR houses (.jsonl.gz file or folder) for the corpus (default: %(default)s)")
    parser.add_argument("--homes", type=int, default=1500, help="corpus homes to fit on (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the corpus (default: %(default)s)")
    parser.add_argument("--recipe", default="examples/selros_release.yaml",
                        help="recipe whose offline reasoner gives the object evidence (default: %(default)s)")
    parser.add_argument("--l2", type=float, default=1.0, help="L2 penalty on the standardised weights")
    parser.add_argument("--out", type=Path, default=PACKAGED_PATH,
                        help="model file to write (default: the packaged one)")
    args = parser.parse_args(argv)
    pipeline, backend = recipe_backend(args.recipe)
    homes = corpus_homes(args.homes, args.houses, pipeline, args.seed)
    x, y, _ = training_rows(homes, backend)
    model, geometry = fit_models(x, y, args.l2, f"release-like:{args.homes} (source mixed, seed {args.seed}, "
                                 f"resolution 0.05), evidence of {Path(args.recipe).name}, l2 {args.l2}")
    args.out.write_text(model_file(model, geometry), encoding="utf-8")
    scores = pair_scores(model, x, y)
    print(f"{len(homes)} homes, {scores['pairs']} pairs ({100 * scores['one_room_share']:.1f} % one room); "
          f"in-sample log-loss {scores['log_loss']:.3f}, accuracy {100 * scores['accuracy']:.1f} %, "
          f"AUC {scores['auc']:.3f}; wrote {args.out}")
    print("standardised weights: " + ", ".join(f"{n} {w:+.3f}" for n, w in zip(FEATURES, model.weights)))
    print("merger (evidence: model) join_weights: "
          + json.dumps({n: round(w, 4) for n, w in geometry.raw_weights().items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
