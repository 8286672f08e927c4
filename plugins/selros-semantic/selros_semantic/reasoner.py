"""The offline reasoner's algorithms: object evidence, room typing and grouping of segments into rooms.

Plain functions on the structured facts of a home (no text, no model). The model
behind them, in log-probability units:

* each segment's objects give a type likelihood ``log q_s(t)`` — the sum of the
  objects' evidence weights (``knowledge/objects.yaml``), plus a share of the weights
  of what its viewpoint saw standing in other segments (when detections are located:
  a piece of a room sees the rest of it), a label reported only once
  (one view, no neighbouring segment) doubted as a possible false detection and
  measured against what a random label gives (:func:`robust_weights`), each object discounted
  when it is seen from most segments of the home, and shared out when a
  neighbouring segment saw it too (the detector looks through openings): first
  halved, then attributed in proportion to how well it fits each segment that saw
  it; a list given without view counts (a detector's list per segment) holding
  ``n`` labels with evidence is taken to be false in a share ``1 - k / n`` of them
  (``own_labels_per_room`` ``k``: a room's own objects give only so many labels),
  each doubted like a single report; the sums are turned into probabilities with the type prior;
* a room (a connected group of segments) of type ``t`` and area ``A`` scores
  ``sum_s log q_s(t) + log N(ln A; ln m_t, sd)`` (typical areas ``m_t``), minus a
  penalty when it is smaller than the smallest plausible room (a fragment); typical
  and minimum areas scale with the mapped area of the home (``area_scale_power``);
* a home scores the sum of its rooms plus ``log P(count of rooms of type t)``
  for every type, plus the log-odds of the borders across which segments were
  joined: by the kind of border (``knowledge/rooms.yaml``), or, with ``joins:
  model``, ``join_weight`` times the learned pairwise model's log-odds that the
  two segments are pieces of one room (:mod:`selros_semantic.joins`).

Rooms are formed greedily: starting from one room per segment, the pair of
neighbouring rooms whose union raises the home's score most is joined (of pairs
within 1e-9 of the most, the first by the rooms' smallest segment ids), until no
union raises it. Types are the best joint assignment found by coordinate ascent,
again after every join.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from selros_core import ROOM_TYPES, SegmentFacts

from .joins import home_features, load_join_model
from .knowledge import Knowledge

TYPES = list(ROOM_TYPES)
FEWEST_SEGMENTS_TO_DISCOUNT = 5


@dataclass(frozen=True)
class ReasonerSettings:
    """Knobs of the reasoner (see :class:`selros_semantic.offline.OfflineReasoner.Params`)."""

    evidence_scale: float = 1.0
    discount_from_share: float = 0.5
    fragment_penalty: float = 8.0
    guess_weight: float = 0.75
    shared_with_neighbour: float = 0.5
    false_label_share: float = 0.1
    chance_evidence: float = 0.5
    seen_elsewhere_weight: float = 0.5
    area_scale_power: float = 0.0
    own_labels_per_room: float = 0.0
    joins: str = "border"
    join_weight: float = 1.0
    join_model: str = ""


@dataclass
class Evidence:
    """Per-segment type log-likelihoods and the objects behind them."""

    log_q: dict[int, np.ndarray]
    support: dict[int, list[tuple[str, str, float]]] = field(default_factory=dict)


def object_discounts(object_sets: list[set[str]], discount_from_share: float) -> dict[str, float]:
    """Weight factor of each object: 1, falling linearly to 0 as the share of segments seeing it goes to 1.

    The fall starts above ``discount_from_share`` of the segments. In a home of
    fewer than ``FEWEST_SEGMENTS_TO_DISCOUNT`` segments nothing is discounted: there
    most segments neighbour each other, so a real object seen through the openings
    from all of them is as likely as a detector's label reported everywhere (two
    segments seeing the same bed may well be one bedroom; a fridge seen from all four
    segments of an open-plan flat is still a fridge).
    """
    count = len(object_sets)
    seen: dict[str, int] = {}
    for objects in object_sets:
        for name in objects:
            seen[name] = seen.get(name, 0) + 1
    if count < FEWEST_SEGMENTS_TO_DISCOUNT or discount_from_share >= 1:
        return {name: 1.0 for name in seen}
    return {name: min(1.0, max(0.0, (1 - n / count) / (1 - discount_from_share))) for name, n in seen.items()}


def segment_evidence(segments: list[SegmentFacts], knowledge: Knowledge, settings: ReasonerSettings,
                     home_wide: bool = True) -> Evidence:
    """Type log-likelihoods ``log q_s`` of every segment from its objects.

    ``home_wide`` discounts objects seen from most segments and shares out objects
    that neighbouring segments saw too; a room-level question sees one segment and
    can do neither. A shared object first counts ``settings.shared_with_neighbour``
    in each segment; then it is attributed in proportion to how well it fits each
    segment that saw it (the probability of the object's own room type in that
    segment), so a bedroom does not become a kitchen from the kitchen it sees
    through its door.
    """
    object_sets = [set(s.objects) for s in segments]
    if not home_wide:
        return _evidence_pass(segments, object_sets, knowledge, settings, lambda seg, name: 1.0,
                              lambda seg, name: 0)
    discounts = object_discounts(object_sets, settings.discount_from_share)
    seen_by = {s.info.id: o for s, o in zip(segments, object_sets)}
    sharers = {(s.info.id, name): [n for n in s.info.adjacent if name in seen_by.get(n, ())]
               for s, objects in zip(segments, object_sets) for name in objects}

    def first(seg: int, name: str) -> float:
        return discounts[name] * (settings.shared_with_neighbour if sharers[(seg, name)] else 1.0)

    def corroborated(seg: int, name: str) -> int:
        return 1 if sharers[(seg, name)] else 0

    evidence = _evidence_pass(segments, object_sets, knowledge, settings, first, corroborated)
    probability = {seg: np.exp(log_q) for seg, log_q in evidence.log_q.items()}

    def attributed(seg: int, name: str) -> float:
        others = sharers[(seg, name)]
        if not others:
            return discounts[name]
        kind = int(np.argmax(knowledge.weights(name)))
        own = probability[seg][kind]
        return discounts[name] * own / (own + sum(probability[n][kind] for n in others))

    return _evidence_pass(segments, object_sets, knowledge, settings, attributed, corroborated)


def _evidence_pass(segments: list[SegmentFacts], object_sets: list[set[str]], knowledge: Knowledge,
                   settings: ReasonerSettings, factor_of, corroborated_by) -> Evidence:
    log_prior = np.log(np.array([knowledge.rooms.type_prior[t] for t in TYPES]))
    log_q, support = {}, {}
    for segment, objects in zip(segments, object_sets):
        score = np.zeros(len(TYPES))
        reasons = []
        list_false_share = _list_false_share(segment, objects, knowledge, settings)
        for name in sorted(objects):
            weights = knowledge.weights(name)
            if weights is None:
                continue
            factor = factor_of(segment.info.id, name)
            reports = segment.sightings.get(name, 0)
            if reports:
                reports += corroborated_by(segment.info.id, name)
                score += robust_weights(weights, reports, settings, knowledge.mean_weights) * factor
            else:
                score += doubted_weights(weights, list_false_share, list_false_share, knowledge.mean_weights) * factor
            best = int(np.argmax(weights))
            if weights[best] * factor > 0:
                reasons.append((name, TYPES[best], float(weights[best] * factor)))
        for name, reports in sorted(_seen_elsewhere(segment, objects).items()):
            weights = knowledge.weights(name)
            if weights is not None and settings.seen_elsewhere_weight > 0:
                score += settings.seen_elsewhere_weight * robust_weights(weights, reports, settings,
                                                                         knowledge.mean_weights)
        logits = settings.evidence_scale * score + log_prior
        log_q[segment.info.id] = logits - _logsumexp(logits)
        support[segment.info.id] = sorted(reasons, key=lambda r: -r[2])
    return Evidence(log_q, support)


def _seen_elsewhere(segment: SegmentFacts, own: set[str]) -> dict[str, int]:
    """Label -> views of what the segment's viewpoint saw standing in other segments.

    Every other segment counts alike, whatever the border: furniture cuts a room into
    pieces that touch only through narrow gaps, or not at all. A label counts once, with
    the most views it got in any one segment; a label the segment holds itself not at all.
    """
    views: dict[str, int] = {}
    for labels in segment.seen_elsewhere.values():
        for name, reports in labels.items():
            if name not in own:
                views[name] = max(views.get(name, 0), reports)
    return views


def _list_false_share(segment: SegmentFacts, objects: set[str], knowledge: Knowledge,
                      settings: ReasonerSettings) -> float:
    """Share of false labels in a list given without view counts: ``1 - k / n``, at least 0.

    ``n`` is the number of the segment's labels that carry evidence and ``k`` is
    ``settings.own_labels_per_room``, how many such labels a room's own objects give
    (0: every label of a given list is trusted). A detector that sees through
    openings and reports 30 labels from a room with 10 objects of its own reports
    20 that do not describe the room.
    """
    if settings.own_labels_per_room <= 0 or segment.sightings:
        return 0.0
    informative = sum(1 for name in objects if knowledge.weights(name) is not None)
    return max(0.0, 1 - settings.own_labels_per_room / informative) if informative else 0.0


def doubted_weights(weights: np.ndarray, share: float, chance_share: float,
                    chance_weights: np.ndarray) -> np.ndarray:
    """Evidence of a label that is false with probability ``share``, less ``chance_share`` of a random label's.

    The mixture ``(1 - share) exp(w_t) + share exp(max w)`` keeps the weight of the
    object's own type and raises the others towards it; ``chance_share * chance_weights``
    (the mean weights of the knowledge's entries) is then taken off.
    """
    if share > 0:
        top = float(weights.max())
        weights = top + np.log((1 - share) * np.exp(weights - top) + share)
    return weights - chance_share * chance_weights


def robust_weights(weights: np.ndarray, reports: int, settings: ReasonerSettings,
                   chance_weights: np.ndarray) -> np.ndarray:
    """An object's evidence when its label may be a false detection.

    ``reports`` counts the independent reports of the label: the views of the segment's
    viewpoint it was detected in, plus one when a neighbouring segment saw it too. A label
    reported at least twice is trusted (a detector's false labels do not recur across
    views), and so is every label of a list given without view counts (``reports == 0``:
    nothing is known about it). A label reported once

    * is false with probability ``settings.false_label_share``, and then says nothing about
      the room: the mixture ``(1 - share) exp(w_t) + share exp(max w)`` keeps the weight of
      the object's own type and raises the others towards it, so that no single report makes
      one type more than ``1 / share`` times likelier than another;
    * is measured against what a label drawn at random would give: ``settings.chance_evidence``
      times ``chance_weights`` (the mean weights of the knowledge's entries, highest for
      the kitchen, which has the most kinds of objects) is taken off, so a few stray labels
      do not make a kitchen just because most kinds of objects belong there.
    """
    if reports != 1:
        return weights
    return doubted_weights(weights, settings.false_label_share, settings.chance_evidence, chance_weights)


def area_log_likelihood(area_m2: float, knowledge: Knowledge, fragment_penalty: float) -> np.ndarray:
    """``log P(area | type)`` of a whole room, per type, with the fragment penalty for tiny spaces.

    A space below the minimum room area is scored as a fragment: the same
    penalty for every type (its type is what its objects say), growing as it shrinks.
    """
    rooms = knowledge.rooms
    if area_m2 < rooms.minimum_room_area_m2:
        shortfall = 1 - area_m2 / rooms.minimum_room_area_m2 if rooms.minimum_room_area_m2 else 0.0
        return np.full(len(TYPES), -fragment_penalty * shortfall)
    typical = np.log(np.array([rooms.typical_area_m2[t] for t in TYPES]))
    return -((np.log(area_m2) - typical) ** 2) / (2 * rooms.area_log_sd**2)


def area_scale(home_area_m2: float, knowledge: Knowledge, power: float) -> float:
    """Factor on every typical and minimum room area for a home of this mapped area.

    ``(home area / expected home area) ** power``, the expected home area being the
    knowledge's typical room areas times the expected room counts. Maps differ in how
    much of a home's floor they show (the free floor between furniture, or only the
    positions a robot reaches), and rooms shrink with them; 0 keeps the areas as written.
    """
    if power == 0 or home_area_m2 <= 0:
        return 1.0
    return (home_area_m2 / knowledge.expected_home_area_m2) ** power


def room_level_type(segment: SegmentFacts, knowledge: Knowledge, settings: ReasonerSettings,
                    use_area: bool = True) -> tuple[str, list[tuple[str, str, float]]]:
    """The most likely type of one segment seen on its own, and the objects that support it.

    The home's mapped area, for :func:`area_scale`, follows from the segment's area and its share of it.
    """
    evidence = segment_evidence([segment], knowledge, settings, home_wide=False)
    score = evidence.log_q[segment.info.id].copy()
    info = segment.info
    home_area = info.area_m2 * 100 / info.area_pct if info.area_pct > 0 else 0.0
    area = info.area_m2 / area_scale(home_area, knowledge, settings.area_scale_power)
    if use_area and area >= knowledge.rooms.minimum_room_area_m2:
        score += area_log_likelihood(area, knowledge, settings.fragment_penalty)
    return TYPES[int(np.argmax(score))], evidence.support[segment.info.id]


@dataclass
class Room:
    segments: tuple[int, ...]
    room_type: str


def group_rooms(segments: list[SegmentFacts], knowledge: Knowledge, settings: ReasonerSettings,
                guesses: dict[int, str] | None = None) -> tuple[list[Room], Evidence]:
    """Group the segments of a home into rooms and type them (see the module docstring).

    Each candidate join is scored by what it changes (see :func:`_join_gains`), all
    candidates at once; the union scores of the joins with the room just formed are the
    only ones computed anew.

    Parameters
    ----------
    segments : facts of every segment (area, adjacency with boundary kinds, objects).
    guesses : optional first guesses per segment (room-level answers); each segment of a
        room whose type equals its guess adds ``settings.guess_weight``.

    Returns
    -------
    rooms : list of :class:`Room`, ordered by their smallest segment id.
    evidence : the per-segment evidence used.
    """
    evidence = segment_evidence(segments, knowledge, settings)
    by_id = {s.info.id: s for s in segments}
    guess_vectors = {}
    for seg, guess in (guesses or {}).items():
        if seg in by_id and guess in TYPES:
            guess_vectors[seg] = settings.guess_weight * (np.array(TYPES) == guess)
    scale = area_scale(sum(s.info.area_m2 for s in segments), knowledge, settings.area_scale_power)
    link = join_log_odds(segments, evidence, knowledge, settings)

    def room_scores(members: tuple[int, ...]) -> np.ndarray:
        area = sum(by_id[m].info.area_m2 for m in members) / scale
        total = area_log_likelihood(area, knowledge, settings.fragment_penalty)
        for m in members:
            total = total + evidence.log_q[m] + guess_vectors.get(m, 0.0)
        return total

    # rooms are keyed by their smallest segment id, which also orders them
    members = {s.info.id: (s.info.id,) for s in segments}
    scores = {seg: room_scores(group) for seg, group in members.items()}
    count_term = np.array([[knowledge.log_count_probability(t, n) for n in range(len(members) + 2)] for t in TYPES])
    keys = sorted(members)
    initial = np.array([scores[k] for k in keys]).reshape(len(keys), len(TYPES))
    typing = np.argmax(initial, axis=1)
    counts = np.bincount(typing, minlength=len(TYPES))
    _ascend(initial, typing, counts, count_term)
    types = dict(zip(keys, typing.tolist()))
    bonus: dict[tuple[int, int], float] = {}
    for (a, b), value in link.items():
        if a < b and value > -np.inf:
            bonus[(a, b)] = value
    union = {pair: room_scores(pair) for pair in bonus}
    while bonus:
        keys = sorted(members)
        position = {k: p for p, k in enumerate(keys)}
        pairs = sorted(bonus)
        gains, merged_type, final_counts, changed = _join_gains(
            np.array([scores[k] for k in keys]), np.array([types[k] for k in keys]), counts,
            np.array([position[a] for a, _ in pairs]), np.array([position[b] for _, b in pairs]),
            np.array([union[pair] for pair in pairs]), count_term)
        gains += np.array([bonus[pair] for pair in pairs])
        if not gains.max() > 1e-9:
            break
        # ties within rounding: the first pair in id order
        best = int(np.argmax((gains >= gains.max() - 1e-9) & (gains > 1e-9)))
        a, b = pairs[best]
        for p, new in changed.get(best, {}).items():
            types[keys[p]] = new
        joined = tuple(sorted(members.pop(a) + members.pop(b)))
        members[a], scores[a], types[a] = joined, union[(a, b)], int(merged_type[best])
        del scores[b], types[b]
        counts = final_counts[best].copy()
        neighbours: dict[int, float] = {}
        for pair in [pair for pair in bonus if a in pair or b in pair]:
            value = bonus.pop(pair)
            del union[pair]
            other = pair[1] if pair[0] in (a, b) else pair[0]
            if other not in (a, b):
                neighbours[other] = max(neighbours.get(other, -np.inf), value)
        for other, value in neighbours.items():
            pair = (min(a, other), max(a, other))
            bonus[pair] = value
            union[pair] = room_scores(tuple(sorted(joined + members[other])))
    rooms = [Room(members[k], TYPES[types[k]]) for k in sorted(members)]
    return rooms, evidence


def join_log_odds(segments: list[SegmentFacts], evidence: Evidence, knowledge: Knowledge,
                  settings: ReasonerSettings) -> dict[tuple[int, int], float]:
    """Log-odds of joining each pair of neighbouring segments (both orders of every pair).

    ``settings.joins``: ``border`` takes them from the kind of the border
    (``knowledge/rooms.yaml``), ``model`` from the learned pairwise model, times
    ``settings.join_weight``.
    """
    link: dict[tuple[int, int], float] = {}
    if settings.joins == "model":
        pairs, rows = home_features(segments, evidence.log_q)
        values = settings.join_weight * load_join_model(settings.join_model).log_odds(rows) if pairs else []
        for (a, b), value in zip(pairs, values):
            link[(a, b)] = link[(b, a)] = float(value)
        return link
    odds = knowledge.rooms.boundary_log_odds
    ids = {s.info.id for s in segments}
    for segment in segments:
        a = segment.info.id
        kinds = {b.neighbour: b.kind for b in segment.info.boundaries}
        for neighbour in segment.info.adjacent:
            if neighbour in ids and neighbour != a:
                value = odds[kinds.get(neighbour, "passage")]
                for pair in ((a, neighbour), (neighbour, a)):
                    link[pair] = max(link.get(pair, -np.inf), value)
    return link


def _best_moves(scores: np.ndarray, typing: np.ndarray, counts: np.ndarray, count_term: np.ndarray) -> np.ndarray:
    """Each room's type after one step of the ascent, every room seen alone against the counts ``counts``.

    ``scores`` rooms x types; ``counts`` the counts of every type (one row for all rooms
    or one row per room), rooms counted under their ``typing``; ``count_term[t][n]`` is
    ``log P(n rooms of type t)``. A room stays unless a type raises the home's score by
    more than 1e-12; of the types in order, each replaces the best before it only when it
    raises the score by more than 1e-12 more, so the room moves to the type that raises
    it most unless another comes within 1e-12 (then the types are gone through in order).
    """
    rows = np.arange(len(scores))
    kinds = np.arange(len(TYPES))
    own = counts[typing] if counts.ndim == 1 else counts[rows, typing]
    delta = (scores - scores[rows, typing][:, None] + count_term[typing, own - 1][:, None]
             - count_term[typing, own][:, None] + count_term[kinds, counts + 1] - count_term[kinds, counts])
    delta[rows, typing] = -np.inf
    ranked = np.sort(delta, axis=1)
    moving = ranked[:, -1] > 1e-12
    best_type = np.where(moving, np.argmax(delta, axis=1), typing)
    for room in np.flatnonzero(moving & (ranked[:, -1] - ranked[:, -2] <= 1e-9)).tolist():
        best_delta, best_type[room] = 0.0, typing[room]
        for new, value in enumerate(delta[room].tolist()):
            if value > best_delta + 1e-12:
                best_delta, best_type[room] = value, new
    return best_type


def _ascend(scores: np.ndarray, typing: np.ndarray, counts: np.ndarray, count_term: np.ndarray) -> None:
    """Coordinate ascent of ``sum of room scores + sum_t log P(count_t)`` over the rooms' types, in place.

    Sweeps the rooms in order, moving each to its best type given the others
    (:func:`_best_moves`), until a sweep moves none, for at most one sweep more than
    there are rooms. ``counts`` are the counts of ``typing``.
    """
    for _ in range(len(scores) + 1):
        changed, start = False, 0
        while start < len(scores):
            moves = _best_moves(scores[start:], typing[start:], counts, count_term)
            moving = np.flatnonzero(moves != typing[start:])
            if not moving.size:
                break
            room = start + int(moving[0])
            new = int(moves[moving[0]])
            counts[typing[room]] -= 1
            counts[new] += 1
            typing[room] = new
            changed, start = True, room + 1
        if not changed:
            break


def _join_gains(scores: np.ndarray, typing: np.ndarray, counts: np.ndarray, first: np.ndarray,
                second: np.ndarray, union: np.ndarray, count_term: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[int, dict[int, int]]]:
    """What each candidate join changes in the home's score, before the border's log-odds.

    The rooms ``first[p] < second[p]`` (positions in ``scores``, rooms in order) are
    replaced by their union (scores ``union[p]``), placed last and starting from the type
    of ``first[p]``, and the types of all rooms are ascended again (:func:`_ascend`). The
    other rooms rarely move, so the ascent is first followed with them kept: the union's
    move under the counts of the first sweep and, if it moved, the check of the second
    sweep, for all joins at once; only the joins where another room would move (found
    once per distinct type counts, :func:`_unsettled`) or the union would move again get
    the ascent in full.

    Returns
    -------
    gains : change in the home's score per join.
    merged_type : type of each union.
    final_counts : type counts after each join (joins x types).
    changed : join -> position of another room -> its new type, for the joins that retype other rooms.
    """
    kinds = np.arange(len(TYPES))
    start, dropped = typing[first], typing[second]
    without_second = counts - (kinds == dropped[:, None])
    after = without_second.copy()
    merged_type = _best_moves(union, start, after, count_term)
    moved = merged_type != start
    after[moved] += (kinds == merged_type[moved, None]).astype(int) - (kinds == start[moved, None])
    first_sweep = _unsettled(scores, typing, without_second, count_term)
    second_sweep = _unsettled(scores, typing, after[moved], count_term)
    settled = _best_moves(union[moved], merged_type[moved], after[moved], count_term) == merged_type[moved]
    full = set(np.flatnonzero(moved)[~settled].tolist())
    for p, rooms in enumerate(first_sweep):
        if rooms and rooms - {first[p], second[p]}:
            full.add(p)
    for p, rooms in zip(np.flatnonzero(moved).tolist(), second_sweep):
        if rooms and rooms - {first[p], second[p]}:
            full.add(p)
    gains = np.zeros(len(first))
    changed: dict[int, dict[int, int]] = {}
    for p in sorted(full):
        kept = np.flatnonzero((np.arange(len(scores)) != first[p]) & (np.arange(len(scores)) != second[p]))
        trial_scores = np.vstack([scores[kept], union[p]])
        trial_typing = np.append(typing[kept], start[p])
        trial_counts = without_second[p].copy()
        _ascend(trial_scores, trial_typing, trial_counts, count_term)
        retyped = np.flatnonzero(trial_typing[:-1] != typing[kept])
        changed[p] = {int(kept[r]): int(trial_typing[r]) for r in retyped}
        gains[p] = float(np.sum(trial_scores[retyped, trial_typing[retyped]]
                                - scores[kept[retyped], typing[kept[retyped]]]))
        merged_type[p], after[p] = trial_typing[-1], trial_counts
    rows = np.arange(len(first))
    gains += (union[rows, merged_type] - scores[first, start] - scores[second, dropped]
              + (count_term[kinds, after] - count_term[kinds, counts]).sum(axis=1))
    return gains, merged_type, after, changed


def _unsettled(scores: np.ndarray, typing: np.ndarray, counts: np.ndarray, count_term: np.ndarray) -> list[set[int]]:
    """Per row of ``counts`` (type counts), the positions of the rooms that would move under it (:func:`_best_moves`)."""
    keys = [row.tobytes() for row in counts]
    row_of = {key: p for p, key in enumerate(keys)}
    slot = {key: i for i, key in enumerate(row_of)}
    distinct = counts[list(row_of.values())].reshape(len(row_of), len(TYPES))
    rooms = len(scores)
    moves = _best_moves(np.tile(scores, (len(distinct), 1)), np.tile(typing, len(distinct)),
                        np.repeat(distinct, rooms, axis=0), count_term).reshape(len(distinct), rooms)
    found = [set(np.flatnonzero(row != typing).tolist()) for row in moves]
    return [found[slot[key]] for key in keys]


def room_labels(rooms: list[Room]) -> dict[int, str]:
    """``<Type><n>`` per segment: rooms numbered per type in order of their smallest segment id."""
    numbers: dict[str, int] = {}
    labels = {}
    for room in sorted(rooms, key=lambda r: min(r.segments)):
        numbers[room.room_type] = numbers.get(room.room_type, 0) + 1
        for seg in room.segments:
            labels[seg] = f"{room.room_type}{numbers[room.room_type]}"
    return labels


def _logsumexp(values: np.ndarray) -> float:
    top = float(values.max())
    return top + float(np.log(np.exp(values - top).sum()))
