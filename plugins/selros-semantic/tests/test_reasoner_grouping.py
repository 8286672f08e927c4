"""The greedy grouping of segments into rooms, checked against the model it optimises on generated grid homes.

The home's score is computed here from its definition (module docstring of
:mod:`selros_semantic.reasoner`): per room its area term, its segments' evidence and
first guesses; per type the log-probability of its count. The grouping must stop
only where no join of two neighbouring rooms, retyped by coordinate ascent, raises
that score by more than the join's border log-odds cost, and its types must be an
optimum of the ascent.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from selros_core import ROOM_TYPES
from selros_semantic.knowledge import load_knowledge
from selros_semantic.reasoner import (ReasonerSettings, area_log_likelihood, area_scale, group_rooms, join_log_odds,
                                      segment_evidence)

BENCHMARK = Path(__file__).resolve().parents[3] / "benchmarks" / "reasoner_scale.py"
TYPES = list(ROOM_TYPES)
KNOWLEDGE = load_knowledge()
GUESSES = ["Kitchen", "Bedroom", "Bathroom", "LivingRoom"]


def grid_home(segments, seed):
    spec = importlib.util.spec_from_file_location("reasoner_scale", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.grid_home(segments, seed, KNOWLEDGE)


class Model:
    """The home's score of a grouping and typing, from the reasoner's public building blocks."""

    def __init__(self, home, settings, guesses):
        self.home, self.settings = {s.info.id: s for s in home}, settings
        self.log_q = segment_evidence(home, KNOWLEDGE, settings).log_q
        self.scale = area_scale(sum(s.info.area_m2 for s in home), KNOWLEDGE, settings.area_scale_power)
        self.guesses = guesses or {}
        self.link = join_log_odds(home, segment_evidence(home, KNOWLEDGE, settings), KNOWLEDGE, settings)
        self.rooms = {}

    def room(self, members, room_type):
        if (members, room_type) not in self.rooms:
            self.rooms[(members, room_type)] = self._room(members, room_type)
        return self.rooms[(members, room_type)]

    def _room(self, members, room_type):
        t = TYPES.index(room_type)
        area = sum(self.home[m].info.area_m2 for m in members) / self.scale
        value = area_log_likelihood(area, KNOWLEDGE, self.settings.fragment_penalty)[t]
        value += sum(self.log_q[m][t] for m in members)
        return value + self.settings.guess_weight * sum(self.guesses.get(m) == room_type for m in members)

    def score(self, rooms):
        """``rooms``: list of (members, type)."""
        counts = {t: sum(room_type == t for _, room_type in rooms) for t in TYPES}
        return (sum(self.room(members, room_type) for members, room_type in rooms)
                + sum(KNOWLEDGE.log_count_probability(t, n) for t, n in counts.items()))

    def ascend(self, rooms):
        """Coordinate ascent over the types, room by room in the given order, from the given types."""
        rooms = list(rooms)
        for _ in range(len(rooms) + 1):
            moved = False
            for k, (members, room_type) in enumerate(rooms):
                here = self.score(rooms)
                trials = [(self.score(rooms[:k] + [(members, t)] + rooms[k + 1:]) - here, t) for t in TYPES]
                gain, best = max(trials, key=lambda trial: trial[0])
                if gain > 1e-9:
                    rooms[k], moved = (members, best), True
            if not moved:
                break
        return rooms

    def bonus(self, first, second):
        return max((self.link.get((a, b), -np.inf) for a in first for b in second), default=-np.inf)


CASES = [(segments, seed, joins) for segments, seed in ((14, 0), (18, 1), (24, 2), (30, 3)) for joins in ("border", "model")]


@pytest.mark.parametrize("segments,seed,joins", CASES)
def test_no_join_of_neighbouring_rooms_raises_the_score(segments, seed, joins):
    home = grid_home(segments, seed)
    guesses = {s.info.id: GUESSES[s.info.id % 4] for s in home} if seed % 2 else None
    model = Model(home, ReasonerSettings(joins=joins), guesses)
    rooms = [(r.segments, r.room_type) for r in group_rooms(home, KNOWLEDGE, model.settings, guesses)[0]]
    assert len(rooms) < segments  # some joins were made
    assert sorted(m for members, _ in rooms for m in members) == sorted(model.home)
    current = model.score(rooms)
    assert model.ascend(rooms) == rooms, "the types are not an optimum of the ascent"
    neighbours = 0
    for i, (first, first_type) in enumerate(rooms):
        for j in range(i + 1, len(rooms)):
            bonus = model.bonus(first, rooms[j][0])
            if bonus == -np.inf:
                continue
            neighbours += 1
            kept = rooms[:i] + rooms[i + 1:j] + rooms[j + 1:]
            joined = model.ascend(kept + [(tuple(sorted(first + rooms[j][0])), first_type)])
            assert model.score(joined) + bonus - current <= 1e-9, (first, rooms[j][0])
    assert neighbours > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_grouping_does_not_depend_on_the_order_or_the_numbering_of_segments(seed):
    home = grid_home(40, seed)
    expected = {(r.segments, r.room_type) for r in group_rooms(home, KNOWLEDGE, ReasonerSettings())[0]}
    shuffled = [home[i] for i in np.random.default_rng(seed).permutation(len(home))]
    assert {(r.segments, r.room_type) for r in group_rooms(shuffled, KNOWLEDGE, ReasonerSettings())[0]} == expected
    # numbering: ids spread out (same order), so nothing may hang on ids being 1..n
    spread = [s.model_copy(update={"info": s.info.model_copy(update={
        "id": 7 * s.info.id + 100, "adjacent": [7 * n + 100 for n in s.info.adjacent],
        "boundaries": [b.model_copy(update={"neighbour": 7 * b.neighbour + 100}) for b in s.info.boundaries]})})
        for s in home]
    renumbered = {(tuple((m - 100) // 7 for m in r.segments), r.room_type)
                  for r in group_rooms(spread, KNOWLEDGE, ReasonerSettings())[0]}
    assert renumbered == expected


def test_a_home_without_borders_keeps_one_room_per_segment():
    home = [s.model_copy(update={"info": s.info.model_copy(update={"adjacent": [], "boundaries": []})})
            for s in grid_home(9, 0)]
    rooms, _ = group_rooms(home, KNOWLEDGE, ReasonerSettings())
    assert [r.segments for r in rooms] == [(s.info.id,) for s in home]
    model = Model(home, ReasonerSettings(), None)
    typed = [(r.segments, r.room_type) for r in rooms]
    assert model.ascend(typed) == typed


def greedy(model, segments):
    """The grouping by its definition: from one room per segment, make the best join until none raises the score."""
    rooms = model.ascend([((s,), TYPES[int(np.argmax([model.room((s,), t) for t in TYPES]))])
                          for s in sorted(segments)])
    while True:
        current, best = model.score(rooms), None
        for i, (first, first_type) in enumerate(rooms):
            for j in range(i + 1, len(rooms)):
                bonus = model.bonus(first, rooms[j][0])
                if bonus == -np.inf:
                    continue
                kept = rooms[:i] + rooms[i + 1:j] + rooms[j + 1:]
                joined = model.ascend(kept + [(tuple(sorted(first + rooms[j][0])), first_type)])
                gain = model.score(joined) + bonus - current
                if gain > 1e-9 and (best is None or gain > best[0] + 1e-9):
                    best = (gain, joined)
        if best is None:
            return sorted(rooms)
        rooms = sorted(best[1])


# homes where joins retype other rooms through the type counts, and homes where they do not
@pytest.mark.parametrize("segments,seed,joins", [(10, 2, "border"), (14, 2, "model"), (14, 7, "model"),
                                                 (18, 3, "border"), (12, 4, "border"), (20, 6, "border")])
def test_grouping_makes_the_best_join_first(segments, seed, joins):
    home = grid_home(segments, seed)
    guesses = {s.info.id: GUESSES[s.info.id % 4] for s in home} if seed % 2 else None
    model = Model(home, ReasonerSettings(joins=joins), guesses)
    rooms = [(r.segments, r.room_type) for r in group_rooms(home, KNOWLEDGE, model.settings, guesses)[0]]
    assert rooms == greedy(model, model.home)
