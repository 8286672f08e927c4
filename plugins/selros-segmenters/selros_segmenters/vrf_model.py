"""The learned part of the Voronoi Random Field: boosted feature functions, CRF weights, loopy BP.

A node's label is one of ``LABELS`` (room, hallway, doorway). The model is a
conditional random field over the Voronoi graph:

* node potentials ``log phi_i(y) = a_y F_y(x_i) + b_y``, where ``F_y`` is a sum of
  decision stumps on the node's features, learned by gentle AdaBoost one class
  against the rest (the boosted feature functions of Friedman et al.);
* edge potentials ``log psi(y_i, y_j) = W[y_i, y_j]``, a symmetric 3 x 3 matrix.

``a``, ``b`` and ``W`` are fitted by maximum pseudo-likelihood on boosting
outputs of held-out maps (two-fold cross-fitting, so the CRF does not learn the
over-confidence of boosting on its own training data). Inference is sum-product
loopy belief propagation in the log domain with damping. Training is
deterministic: stump thresholds are fixed quantiles, ties break by index, folds
come from a seeded permutation of the maps, and the optimiser is deterministic.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import minimize
from scipy.sparse import csr_matrix

from selros_core.errors import SelrosError

LABELS = ("room", "hallway", "doorway")
ROOM, HALLWAY, DOORWAY = 0, 1, 2
IGNORE = -1
FORMAT = "selros-vrf-1"


@dataclass
class Stump:
    feature: int
    threshold: float
    below: float
    above: float


@dataclass
class VRFModel:
    """Boosted stumps per label, CRF weights and the feature names they were trained on."""

    feature_names: list[str]
    stumps: list[list[Stump]]
    node_scale: np.ndarray
    node_bias: np.ndarray
    pair_weights: np.ndarray
    meta: dict = field(default_factory=dict)
    merge_feature_names: list[str] = field(default_factory=list)
    merge_stumps: list[Stump] = field(default_factory=list)

    def merge_scores(self, features: np.ndarray) -> np.ndarray:
        """(P,) boosted score of merging each pair of pieces (positive: likelier one room than two)."""
        return _stump_sum(self.merge_stumps, features)

    def boosted(self, features: np.ndarray) -> np.ndarray:
        """(N, 3) boosted feature-function values F_y(x)."""
        return np.stack([_stump_sum(stumps, features) for stumps in self.stumps], axis=1)

    def node_potentials(self, features: np.ndarray) -> np.ndarray:
        """(N, 3) log node potentials."""
        return self.boosted(features) * self.node_scale + self.node_bias

    def marginals(self, features: np.ndarray, edges: np.ndarray, iterations: int = 30,
                  damping: float = 0.5) -> np.ndarray:
        """(N, 3) label marginals of every node by loopy belief propagation."""
        return loopy_belief_propagation(self.node_potentials(features), edges, self.pair_weights, iterations, damping)

    def to_json(self) -> dict:
        return {
            "format": FORMAT,
            "labels": list(LABELS),
            "feature_names": self.feature_names,
            "stumps": [[[s.feature, s.threshold, s.below, s.above] for s in stumps] for stumps in self.stumps],
            "node_scale": self.node_scale.tolist(),
            "node_bias": self.node_bias.tolist(),
            "pair_weights": self.pair_weights.tolist(),
            "meta": self.meta,
            "merge_feature_names": self.merge_feature_names,
            "merge_stumps": [[s.feature, s.threshold, s.below, s.above] for s in self.merge_stumps],
        }

    @classmethod
    def from_json(cls, data: dict, source: str = "weights") -> "VRFModel":
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise SelrosError(f"{source} is not a VRF weights file (expected JSON with \"format\": \"{FORMAT}\")")
        try:
            stumps = [[Stump(int(f), float(t), float(b), float(a)) for f, t, b, a in per_label]
                      for per_label in data["stumps"]]
            model = cls(feature_names=list(data["feature_names"]), stumps=stumps,
                        node_scale=np.asarray(data["node_scale"], dtype=float),
                        node_bias=np.asarray(data["node_bias"], dtype=float),
                        pair_weights=np.asarray(data["pair_weights"], dtype=float), meta=dict(data.get("meta", {})),
                        merge_feature_names=list(data.get("merge_feature_names", [])),
                        merge_stumps=[Stump(int(f), float(t), float(b), float(a))
                                      for f, t, b, a in data.get("merge_stumps", [])])
        except (KeyError, TypeError, ValueError) as error:
            raise SelrosError(f"{source} is a damaged VRF weights file ({error}); retrain or reinstall it") from None
        if len(model.stumps) != len(LABELS) or model.pair_weights.shape != (3, 3):
            raise SelrosError(f"{source} is a damaged VRF weights file (expected {len(LABELS)} labels)")
        return model

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_json(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> "VRFModel":
        path = Path(path)
        if not path.is_file():
            problem = "is a directory" if path.is_dir() else "does not exist"
            raise SelrosError(f"VRF weights file {path} {problem}; give the path of a JSON file written by "
                              "python -m selros_segmenters.vrf_train")
        try:
            data = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as error:
            raise SelrosError(f"VRF weights file {path} is not valid JSON ({error})") from None
        return cls.from_json(data, str(path))


def _stump_sum(stumps: list[Stump], features: np.ndarray) -> np.ndarray:
    out = np.zeros(features.shape[0])
    for stump in stumps:
        out += np.where(features[:, stump.feature] <= stump.threshold, stump.below, stump.above)
    return out


def loopy_belief_propagation(node_log: np.ndarray, edges: np.ndarray, pair_log: np.ndarray,
                             iterations: int = 30, damping: float = 0.5) -> np.ndarray:
    """Sum-product loopy belief propagation on a pairwise model, in the log domain.

    Parameters
    ----------
    node_log : (N, K) log node potentials
    edges : (E, 2) int array of undirected edges
    pair_log : (K, K) symmetric log edge potential
    iterations : int
    damping : float
        New messages are mixed with the old ones by this weight on the old.

    Returns
    -------
    (N, K) normalised marginals.
    """
    count, labels = node_log.shape
    if edges.size == 0:
        return _normalised(node_log)
    source = np.concatenate([edges[:, 0], edges[:, 1]])
    target = np.concatenate([edges[:, 1], edges[:, 0]])
    reverse = np.concatenate([np.arange(len(edges)) + len(edges), np.arange(len(edges))])
    gather = csr_matrix((np.ones(source.size), (target, np.arange(source.size))), shape=(count, source.size))
    messages = np.zeros((source.size, labels))
    for _ in range(iterations):
        incoming = gather @ messages
        cavity = node_log[source] + incoming[source] - messages[reverse]
        new = _logsumexp(cavity[:, :, None] + pair_log[None, :, :], axis=1)
        new -= _logsumexp(new, axis=1)[:, None]
        messages = damping * messages + (1 - damping) * new
    return _normalised(node_log + gather @ messages)


def _logsumexp(values: np.ndarray, axis: int) -> np.ndarray:
    top = values.max(axis=axis, keepdims=True)
    return (top + np.log(np.exp(values - top).sum(axis=axis, keepdims=True))).squeeze(axis)


def _normalised(log_belief: np.ndarray) -> np.ndarray:
    return np.exp(log_belief - _logsumexp(log_belief, axis=1)[:, None])


def _quantile_bins(features: np.ndarray, bins: int) -> list[np.ndarray]:
    """Candidate stump thresholds of each feature: distinct interior quantiles."""
    thresholds = []
    for column in features.T:
        q = np.unique(np.quantile(column, np.linspace(0, 1, bins + 1)[1:-1]))
        thresholds.append(q)
    return thresholds


def gentle_boost(features: np.ndarray, target: np.ndarray, weights: np.ndarray, rounds: int,
                 bins: int = 32) -> list[Stump]:
    """Gentle AdaBoost with regression stumps for one label against the rest.

    Parameters
    ----------
    features : (N, D) array
    target : (N,) array of +1 / -1
    weights : (N,) initial sample weights (class balance)
    rounds : int
    bins : int
        Thresholds are the ``bins - 1`` interior quantiles of each feature.

    Returns
    -------
    list of Stump; their sum is the boosted feature function.
    """
    thresholds = _quantile_bins(features, bins)
    codes = [np.searchsorted(t, column, side="left") for t, column in zip(thresholds, features.T)]
    w = weights / weights.sum()
    stumps: list[Stump] = []
    for _ in range(rounds):
        best = None
        for feature, (t, code) in enumerate(zip(thresholds, codes)):
            if t.size == 0:
                continue
            w_bin = np.bincount(code, weights=w, minlength=t.size + 1)
            wz_bin = np.bincount(code, weights=w * target, minlength=t.size + 1)
            w_low, wz_low = np.cumsum(w_bin)[:-1], np.cumsum(wz_bin)[:-1]
            w_high, wz_high = w_bin.sum() - w_low, wz_bin.sum() - wz_low
            # Weighted squared error reduction of fitting the means on both sides.
            gain = np.divide(wz_low ** 2, w_low, out=np.zeros_like(w_low), where=w_low > 1e-12) + \
                np.divide(wz_high ** 2, w_high, out=np.zeros_like(w_high), where=w_high > 1e-12)
            split = int(np.argmax(gain))
            if best is None or gain[split] > best[0] + 1e-15:
                below = wz_low[split] / w_low[split] if w_low[split] > 1e-12 else 0.0
                above = wz_high[split] / w_high[split] if w_high[split] > 1e-12 else 0.0
                best = (gain[split], feature, float(t[split]), float(below), float(above))
        if best is None:
            break
        _, feature, threshold, below, above = best
        stump = Stump(feature, threshold, below, above)
        stumps.append(stump)
        step = np.where(features[:, feature] <= threshold, below, above)
        w = w * np.exp(-target * step)
        w /= w.sum()
    return stumps


def train_boosting(features: np.ndarray, labels: np.ndarray, rounds: int) -> list[list[Stump]]:
    """Boosted feature functions, one per label (labels IGNORE are left out)."""
    keep = labels != IGNORE
    x, y = features[keep], labels[keep]
    per_label = []
    for label in range(len(LABELS)):
        target = np.where(y == label, 1.0, -1.0)
        positives = max(int((target > 0).sum()), 1)
        negatives = max(int((target < 0).sum()), 1)
        weights = np.where(target > 0, 0.5 / positives, 0.5 / negatives)
        if (target > 0).sum() == 0:
            per_label.append([])
            continue
        per_label.append(gentle_boost(x, target, weights, rounds))
    return per_label


def _pack(params: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    scale, bias = params[0:3], params[3:6]
    a, b, c, d, e, f = params[6:12]
    pair = np.array([[a, b, c], [b, d, e], [c, e, f]])
    return scale, bias, pair


def train_crf(boosted: np.ndarray, labels: np.ndarray, edges: np.ndarray, class_weights: np.ndarray,
              regularisation: float = 1e-3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Node scale, node bias and pair weights maximising the weighted pseudo-likelihood.

    Parameters
    ----------
    boosted : (N, 3) boosted feature functions of all training nodes (all graphs stacked)
    labels : (N,) int labels (IGNORE = not used as a term, but used as a neighbour when known)
    edges : (E, 2) edges between stacked nodes
    class_weights : (3,) weight of the pseudo-likelihood term of each true label
    regularisation : float
        L2 weight on all parameters.
    """
    known = labels != IGNORE
    source = np.concatenate([edges[:, 0], edges[:, 1]])
    target = np.concatenate([edges[:, 1], edges[:, 0]])
    usable = known[source]
    source, target = source[usable], target[usable]
    neighbour_onehot = np.eye(3)[labels[source]]
    counts = np.zeros((labels.size, 3))
    np.add.at(counts, target, neighbour_onehot)  # counts[i, l] = neighbours of i with label l
    terms = np.flatnonzero(known)
    y = labels[terms]
    weight = class_weights[y]
    weight = weight / weight.sum()
    f = boosted[terms]
    n = counts[terms]

    def objective(params: np.ndarray) -> float:
        scale, bias, pair = _pack(params)
        logits = f * scale + bias + n @ pair.T
        log_z = _logsumexp(logits, axis=1)
        return float(-(weight * (logits[np.arange(y.size), y] - log_z)).sum() + regularisation * (params ** 2).sum())

    start = np.concatenate([np.ones(3), np.zeros(3), np.zeros(6)])
    result = minimize(objective, start, method="L-BFGS-B", options={"maxiter": 300})
    return _pack(result.x)
