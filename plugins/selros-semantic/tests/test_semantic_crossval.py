"""Cross-validation of fitted knobs: folds mix the kinds of homes and never use a home's own data for its figure."""

from __future__ import annotations

import pytest

from selros_core import SelrosError
from selros_semantic.crossval import cross_validate, stratified_folds

KINDS = {"01": "drawn", "02": "drawn", "03": "drawn", "04": "drawn", "05": "drawn", "06": "drawn",
         "21": "reachable", "22": "reachable", "23": "reachable"}


def test_folds_hold_every_home_once_and_mix_the_kinds():
    folds = stratified_folds(KINDS, k=3)
    assert sorted(h for fold in folds for h in fold) == sorted(KINDS)
    for fold in folds:
        assert {KINDS[h] for h in fold} == {"drawn", "reachable"}
        assert len(fold) == 3
    loho = stratified_folds(KINDS)
    assert sorted(len(fold) for fold in loho) == [1] * len(KINDS)


def test_bad_fold_counts_and_folds_are_errors():
    with pytest.raises(SelrosError, match="between 2 and the number of homes"):
        stratified_folds(KINDS, k=10)
    with pytest.raises(SelrosError, match="exactly once"):
        cross_validate(["01", "02"], 2, lambda c, h: 0.0, [["01"]])


def _thresholds_scores(data: dict[str, float], thresholds: list[float]):
    """Score of a threshold on a home: how close it is to the home's own best value (its data)."""
    return lambda c, h: -abs(thresholds[c] - data[h])


def test_a_home_is_scored_with_knobs_fitted_without_it():
    thresholds = [0.0, 1.0, 2.0, 3.0]
    data = {h: 1.0 for h in KINDS}
    homes = sorted(KINDS)
    folds = stratified_folds(KINDS)
    before = cross_validate(homes, len(thresholds), _thresholds_scores(data, thresholds), folds)
    assert set(before.chosen.values()) == {1} and before.in_sample == 1
    for home in homes:
        changed = dict(data, **{home: 3.0})   # only this home's own data now prefers threshold 3
        after = cross_validate(homes, len(thresholds), _thresholds_scores(changed, thresholds), folds)
        assert after.chosen[home] == before.chosen[home] == 1
        # ... while it does move the choice for the homes it trains
        dominated = dict(data, **{h: 3.0 for h in homes if h != home})
        trained = cross_validate(homes, len(thresholds), _thresholds_scores(dominated, thresholds), folds)
        assert trained.chosen[home] == 3


def test_held_out_figures_come_from_each_homes_own_choice():
    thresholds = [0.0, 2.0]
    data = {"01": 0.0, "02": 0.0, "03": 2.0, "21": 2.0, "22": 2.0}
    homes = sorted(data)
    score = _thresholds_scores(data, thresholds)
    result = cross_validate(homes, len(thresholds), score, stratified_folds({h: KINDS[h] for h in data}))
    # without 01 (or 02) three of four training homes prefer 2.0; without 03, 21 or 22 the
    # training homes tie and the first candidate is kept: every home gets the other value
    assert result.chosen == {"01": 1, "02": 1, "03": 0, "21": 0, "22": 0}
    assert result.in_sample == 1
    figures = {c: {h: score(c, h) for h in homes} for c in range(len(thresholds))}
    assert result.held_out(figures) == {h: -2.0 for h in homes}
    assert sum(figures[result.in_sample].values()) / len(homes) == pytest.approx(-0.8)
