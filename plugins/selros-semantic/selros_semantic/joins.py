"""A learned model of "these two neighbouring segments are pieces of one room".

Logistic regression on a few general facts of a pair of neighbouring segments
(:data:`FEATURES`): how long their border is, for the smaller one's perimeter, and
of which kind, how large each is for the home's segments, how alike their object
lists are (labels seen from most segments of the home count less), how well their
type distributions agree, how many segments the home has and how many neighbours
they have. The weights are fitted on generated homes by
:mod:`selros_semantic.fit_joins` and shipped in ``knowledge/joins.json``;
evaluating the model needs only numpy.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from selros_core import SegmentFacts, SelrosError
from selros_core.merge import GEOMETRY_FEATURES, pair_geometry

FEATURES = GEOMETRY_FEATURES + (
    "object_overlap",        # weighted Jaccard of the two object lists (see label_weights)
    "type_agreement",        # ln of the probability that both segments are of one type
)
PACKAGED = "joins.json"


@dataclass(frozen=True)
class JoinModel:
    """Standardised logistic regression: ``log-odds = bias + sum_k w_k (x_k - mean_k) / scale_k``."""

    features: tuple[str, ...]
    mean: np.ndarray
    scale: np.ndarray
    weights: np.ndarray
    bias: float
    trained_on: str = ""

    def log_odds(self, x: np.ndarray) -> np.ndarray:
        """Log-odds of one room for each row of ``x`` (rows of :data:`FEATURES`)."""
        return self.bias + ((np.atleast_2d(x) - self.mean) / self.scale) @ self.weights

    def raw_weights(self) -> dict[str, float]:
        """The weights on the features as they are (not standardised), and ``bias``."""
        weights = self.weights / self.scale
        values = _rounded([self.bias - weights @ self.mean, *weights])
        return dict(zip(("bias", *self.features), values))

    def to_json(self) -> dict:
        """The model as JSON data, numbers to 10 significant digits (a refit gives the same file)."""
        return {"features": list(self.features), "mean": _rounded(self.mean), "scale": _rounded(self.scale),
                "weights": _rounded(self.weights), "bias": _rounded([self.bias])[0], "trained_on": self.trained_on}

    @classmethod
    def from_json(cls, data: dict, source: str) -> "JoinModel":
        try:
            model = cls(tuple(data["features"]), np.array(data["mean"], float), np.array(data["scale"], float),
                        np.array(data["weights"], float), float(data["bias"]), str(data.get("trained_on", "")))
        except (KeyError, TypeError, ValueError) as error:
            raise SelrosError(f"join model {source} is not a join model file (features, mean, scale, weights, "
                              f"bias): {error}") from None
        if model.features != FEATURES or not (len(model.mean) == len(model.scale) == len(model.weights)
                                              == len(FEATURES)):
            raise SelrosError(f"join model {source} has the features {list(model.features)}; this version "
                              f"computes {list(FEATURES)} (refit it with python -m selros_semantic.fit_joins)")
        return model


def _rounded(values) -> list[float]:
    return [float(f"{float(v):.10g}") for v in values]


@lru_cache(maxsize=8)
def load_join_model(path: str = "") -> JoinModel:
    """The model of a JSON file written by :mod:`selros_semantic.fit_joins` ("": the packaged one)."""
    if path:
        file = Path(path)
        if not file.is_file():
            raise SelrosError(f"join model file {path} does not exist; give a JSON file written by "
                              "python -m selros_semantic.fit_joins, or none for the packaged model")
        text, source = file.read_text(encoding="utf-8"), path
    else:
        text = resources.files("selros_semantic").joinpath("knowledge", PACKAGED).read_text(encoding="utf-8")
        source = f"knowledge/{PACKAGED}"
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise SelrosError(f"join model {source} is not valid JSON: {error}") from None
    return JoinModel.from_json(data, source)


def label_weights(segments: list[SegmentFacts]) -> dict[str, float]:
    """Weight of each label for list similarity: 1 - the share of the home's other segments that list it.

    A label the detector reports from most segments of a home says nothing about which
    of them are one room.
    """
    seen: dict[str, int] = {}
    for segment in segments:
        for name in set(segment.objects):
            seen[name] = seen.get(name, 0) + 1
    others = max(len(segments) - 1, 1)
    return {name: 1.0 - (n - 1) / others for name, n in seen.items()}


def pair_features(a: SegmentFacts, b: SegmentFacts, log_q: dict[int, np.ndarray], weights: dict[str, float],
                  mean_area_m2: float, segments: int) -> np.ndarray:
    """The :data:`FEATURES` of two neighbouring segments.

    Parameters
    ----------
    a, b : the two segments' facts (``a.info.boundaries`` names ``b`` when they share a border).
    log_q : per-segment type log-probabilities (the reasoner's object evidence).
    weights : :func:`label_weights` of the home.
    mean_area_m2, segments : the home's mean segment area and number of segments.
    """
    objects_a, objects_b = set(a.objects), set(b.objects)
    union = sum(weights.get(n, 0.0) for n in objects_a | objects_b)
    shared = sum(weights.get(n, 0.0) for n in objects_a & objects_b)
    pa, pb = np.exp(log_q[a.info.id]), np.exp(log_q[b.info.id])
    return np.concatenate([pair_geometry(a.info, b.info, mean_area_m2, segments),
                           [shared / union if union > 0 else 0.0, float(np.log(max(float(pa @ pb), 1e-9)))]])


def neighbour_pairs(segments: list[SegmentFacts]) -> list[tuple[SegmentFacts, SegmentFacts]]:
    """Each pair of neighbouring segments once, the smaller id first."""
    by_id = {s.info.id: s for s in segments}
    return [(by_id[a], by_id[b]) for a in sorted(by_id) for b in sorted(set(by_id[a].info.adjacent))
            if b in by_id and a < b]


def home_features(segments: list[SegmentFacts],
                  log_q: dict[int, np.ndarray]) -> tuple[list[tuple[int, int]], np.ndarray]:
    """The neighbouring pairs of a home (ids) and their feature rows."""
    pairs = neighbour_pairs(segments)
    weights = label_weights(segments)
    mean_area = sum(s.info.area_m2 for s in segments) / max(len(segments), 1)
    rows = [pair_features(a, b, log_q, weights, mean_area, len(segments)) for a, b in pairs]
    return ([(a.info.id, b.info.id) for a, b in pairs],
            np.array(rows).reshape(len(rows), len(FEATURES)))
