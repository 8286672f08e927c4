"""Cross-validation of the knobs chosen while looking at data: each home is scored by knobs fitted without it.

Everything chosen by looking at results on a set of homes (reasoner settings,
thresholds, knowledge variants) is one *candidate* of a finite list. A candidate's
score on a home depends on that candidate and that home only, so the scores are
computed once, as a table (candidate x home); fitting on a set of training homes
is then picking the candidate with the best mean score over exactly those homes,
and the held-out home is scored with what was picked. The figure of a home
therefore never depends on its own data through the choice of knobs.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from selros_core import SelrosError


def stratified_folds(home_kinds: Mapping[str, Hashable], k: int | None = None) -> list[list[str]]:
    """Held-out homes of each fold, every fold mixing the kinds of homes as evenly as it can.

    Parameters
    ----------
    home_kinds : home id -> its kind (e.g. the layout variant of its files)
    k : number of folds; ``None`` (or the number of homes) is leave-one-home-out.

    Returns
    -------
    list of folds, each a sorted list of held-out home ids; every home is held out exactly once.
    The homes of each kind, in id order, are dealt to the folds in turn, continuing
    where the previous kind stopped, so each fold holds homes of every kind it can.
    """
    homes = sorted(home_kinds)
    if not homes:
        raise SelrosError("cross-validation needs at least one home")
    k = len(homes) if k is None else k
    if not 2 <= k <= len(homes):
        raise SelrosError(f"the number of folds must be between 2 and the number of homes ({len(homes)}), not {k}")
    folds: list[list[str]] = [[] for _ in range(k)]
    position = 0
    for kind in sorted({home_kinds[h] for h in homes}, key=str):
        for home in (h for h in homes if home_kinds[h] == kind):
            folds[position % k].append(home)
            position += 1
    return [sorted(fold) for fold in folds]


@dataclass
class CrossValidation:
    """What each held-out home was scored with, and the in-sample choice over all homes."""

    chosen: dict[str, int]
    """held-out home -> index of the candidate fitted on the other folds"""
    in_sample: int
    """index of the candidate with the best mean score over every home"""

    def held_out(self, values: Mapping[int, Mapping[str, object]]) -> dict[str, object]:
        """Per home, ``values[candidate][home]`` for the candidate it was scored with."""
        return {home: values[candidate][home] for home, candidate in self.chosen.items()}


def best_candidate(scores: np.ndarray, columns: Sequence[int]) -> int:
    """Index of the row with the highest mean over ``columns`` (the first such row on ties)."""
    means = scores[:, list(columns)].mean(axis=1)
    return int(np.flatnonzero(means >= means.max() - 1e-12)[0])


def cross_validate(homes: Sequence[str], candidates: int, score: Callable[[int, str], float],
                   folds: Sequence[Sequence[str]]) -> CrossValidation:
    """Fit the candidate on the training folds of each fold and record it for the held-out homes.

    Parameters
    ----------
    homes : every home id
    candidates : how many candidates there are (indices ``0 .. candidates - 1``)
    score : ``score(candidate, home)``, higher is better; called once per pair
    folds : held-out homes of each fold (see :func:`stratified_folds`)

    Returns
    -------
    :class:`CrossValidation`; the held-out figure of a home is that of ``chosen[home]``.
    """
    homes = list(homes)
    held = [h for fold in folds for h in fold]
    if sorted(held) != sorted(homes):
        raise SelrosError("the folds must hold out every home exactly once")
    if candidates < 1:
        raise SelrosError("cross-validation needs at least one candidate")
    column = {h: j for j, h in enumerate(homes)}
    table = np.array([[score(c, h) for h in homes] for c in range(candidates)], dtype=float)
    chosen: dict[str, int] = {}
    for fold in folds:
        training = [column[h] for h in homes if h not in set(fold)]
        pick = best_candidate(table, training)
        for home in fold:
            chosen[home] = pick
    return CrossValidation(chosen=chosen, in_sample=best_candidate(table, range(len(homes))))
