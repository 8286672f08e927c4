"""Integration S' = g(S, I): union of same-label segments connected through borders that show they are one room.

Equal labels alone are not enough: an LLM (or the offline reasoner) may give two
neighbouring rooms of the same type one label. A join of two neighbouring
segments with the same label needs evidence that they are pieces of one room:

* one of them is a fragment (smaller than ``fragment_m2``, too small to be a room: a
  sliver left by the segmenter joins its room whatever the contact), except through a
  corner contact that is not its longest border (a sliver along one room that touches
  another at a corner does not chain the two);
* or, for two room-sized segments, their border is more than a corner contact (two
  rooms touching at a corner are two rooms) and either wide for their size (at least
  ``wide_border_share`` of the narrower segment's width: one room cut by furniture)
  or, with ``first_guesses``, each segment's own objects point to the shared type (its
  first, room-level guess names it; a labeler that makes no first guesses, a single
  query, gives only its labels, and they are taken as that evidence; a segment with no
  objects has no such evidence: its label is a guess from its geometry);
  or, with ``shared_objects``, the two segments' object lists are alike (their
  :func:`label_jaccard` at least that share): pieces of one room see the same things.

With ``evidence: model`` the evidence is instead a learned logistic model of the
pair's geometry (:data:`GEOMETRY_FEATURES`, weights ``join_weights`` fitted on
generated homes by ``python -m selros_semantic.fit_joins``): a pair joins when its
probability of being one room is at least ``join_probability``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from .checks import check_label_array
from .errors import SelrosError
from .interfaces import Merger
from .types import RoomInfo, SemanticInfo, room_type_of

GEOMETRY_FEATURES = (
    "border_per_perimeter",  # border length / the smaller segment's perimeter (2 x (length + width))
    "log_border",            # ln of the border length in metres (+ 0.05)
    "opening",               # border kind one-hot (corner is the baseline)
    "passage",
    "log_small_area",        # ln of the smaller segment's area / the home's mean segment area
    "log_large_area",        # ln of the larger one's
    "log_segments",          # ln of the number of segments of the home (the more, the more pieces per room)
    "fewer_neighbours",      # the smaller neighbour count of the two
)


def pair_geometry(a: RoomInfo, b: RoomInfo, mean_area_m2: float, segments: int) -> np.ndarray:
    """The :data:`GEOMETRY_FEATURES` of two neighbouring segments of a home.

    ``mean_area_m2`` and ``segments`` are the home's mean segment area and number of
    segments. A pair with no recorded border counts as a corner contact of length 0.
    """
    border = next((x for x in a.boundaries if x.neighbour == b.id), None)
    length, kind = (border.length_m, border.kind) if border is not None else (0.0, "corner")
    small, large = sorted((a, b), key=lambda info: info.area_m2)
    perimeter = 2 * (small.length_m + small.width_m)
    unit = max(mean_area_m2, 1e-6)
    return np.array([
        length / perimeter if perimeter > 0 else 0.0,
        np.log(length + 0.05),
        float(kind == "opening"),
        float(kind == "passage"),
        np.log(max(small.area_m2, 1e-3) / unit),
        np.log(max(large.area_m2, 1e-3) / unit),
        np.log(max(segments, 1)),
        float(min(len(a.adjacent), len(b.adjacent))),
    ])


def geometry_log_odds(a: RoomInfo, b: RoomInfo, mean_area_m2: float, segments: int,
                      weights: dict[str, float]) -> float:
    """``weights["bias"] + sum_k weights[k] x_k`` over the pair's :func:`pair_geometry` (a missing weight is 0)."""
    x = pair_geometry(a, b, mean_area_m2, segments)
    return weights.get("bias", 0.0) + float(sum(weights.get(name, 0.0) * v for name, v in zip(GEOMETRY_FEATURES, x)))


def merge_segments(labels: np.ndarray, segment_labels: dict[int, str], adjacency: dict[int, list[int]],
                   joinable: Callable[[int, int], bool] | None = None) -> tuple[np.ndarray, dict[int, int]]:
    """Merge segments that share a semantic label and are connected through adjacency.

    Parameters
    ----------
    labels : (H, W) int array
        Segmentation S (0 = no room).
    segment_labels : dict of int -> str
        Label of each segment, e.g. ``{1: "Bedroom1", 2: "Bedroom1"}``.
    adjacency : dict of int -> list of int
        Neighbours of each segment.
    joinable : optional ``joinable(a, b)``; a pair of neighbours with the same label is
        joined only when it returns true (None: every such pair is).

    Returns
    -------
    merged : (H, W) int32 array
        S' with new ids 1..M, numbered in order of each group's smallest old id.
    mapping : dict of int -> int
        Old segment id -> new room id, for every segment of ``labels``.

    Raises
    ------
    SelrosError
        If ``labels`` is not a 2-D array of non-negative integers, or a key of
        ``segment_labels`` or ``adjacency`` is not an int.
    """
    labels = check_label_array(labels, "the caller of merge_segments")
    for name, by_segment in (("segment_labels", segment_labels), ("adjacency", adjacency)):
        wrong = next((key for key in by_segment if isinstance(key, bool) or not isinstance(key, (int, np.integer))),
                     None)
        if wrong is not None:
            raise SelrosError(f"merge_segments: {name} must be keyed by segment id (an int), got the key {wrong!r}"
                              " (ids read from JSON are strings: convert them with int())")
    ids = [int(v) for v in np.nonzero(np.bincount(labels.ravel()))[0] if v != 0]
    parent = {i: i for i in ids}

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for seg in ids:
        for neighbour in adjacency.get(seg, []):
            if neighbour in parent and segment_labels.get(seg) is not None \
                    and segment_labels.get(seg) == segment_labels.get(neighbour) \
                    and (joinable is None or joinable(seg, neighbour)):
                a, b = find(seg), find(neighbour)
                if a != b:
                    parent[max(a, b)] = min(a, b)
    roots = sorted({find(i) for i in ids})
    new_id = {root: n + 1 for n, root in enumerate(roots)}
    mapping = {seg: new_id[find(seg)] for seg in ids}
    lookup = np.zeros(max(ids, default=0) + 1, dtype=np.int32)
    for seg, room in mapping.items():
        lookup[seg] = room
    return lookup[labels], mapping


def label_jaccard(first: list[str], second: list[str]) -> float:
    """Labels two lists share over the labels of either (0 for two empty lists)."""
    a, b = set(first), set(second)
    return len(a & b) / len(a | b) if a | b else 0.0


def one_room_evidence(a: RoomInfo, b: RoomInfo, semantic: SemanticInfo, fragment_m2: float,
                      wide_border_share: float, first_guesses: bool = True, shared_objects: float = 0.0) -> bool:
    """Whether two neighbouring segments with the same label show they are pieces of one room.

    See the module docstring. A pair with no recorded border is not joined.
    """
    border = next((boundary for boundary in a.boundaries if boundary.neighbour == b.id), None)
    if border is None:
        return False
    small = min((a, b), key=lambda info: info.area_m2)
    if small.area_m2 < fragment_m2:
        # through a corner contact only into the neighbour it touches most (a speck has nothing but corners)
        return border.kind != "corner" or border.length_m >= max((x.length_m for x in small.boundaries),
                                                                  default=border.length_m)
    if border.kind == "corner":
        return False
    if border.length_m >= wide_border_share * min(a.width_m, b.width_m):
        return True
    if shared_objects and label_jaccard(semantic.objects.get(a.id, []), semantic.objects.get(b.id, [])) \
            >= shared_objects:
        return True
    if not first_guesses or not (semantic.objects.get(a.id) and semantic.objects.get(b.id)):
        return False  # a label given with no objects seen is a guess from geometry, no evidence of one room
    if a.id not in semantic.first_guess or b.id not in semantic.first_guess:
        return True   # a single-query labeler: its label is all the object evidence there is
    room_type = room_type_of(semantic.labels.get(a.id, ""))
    return all(room_type_of(semantic.first_guess[s]) == room_type for s in (a.id, b.id))


class AdjacencyMerger(Merger):
    """Union of same-label neighbouring segments whose border, size or objects show they are one room."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        evidence: bool | Literal["model"] = Field(
            True, description="join only pieces that show they are one room (true: see fragment_m2, "
            "wide_border_share; model: the learned model of join_weights); false: every pair of neighbours with "
            "the same label, as in the paper")
        fragment_m2: float = Field(2.5, ge=0, description="a segment smaller than this is a fragment of a room "
                                                         "and joins its same-labelled neighbour (through a corner "
                                                         "contact only the neighbour it touches most)")
        wide_border_share: float = Field(1.0, ge=0, description="two room-sized segments join when their border "
                                         "is at least this share of the narrower one's width, or when each one's "
                                         "first guess names their type")
        first_guesses: bool = Field(True, description="count each segment's first guess naming the shared type "
                                                      "as evidence that two room-sized segments are one room "
                                                      "(only for segments with objects)")
        shared_objects: float = Field(0.0, ge=0, le=1, description="with evidence true: two room-sized segments "
                                      "also join when the Jaccard similarity of their object lists is at least this "
                                      "(0: never)")
        join_weights: dict[str, float] = Field(
            default_factory=dict, description="evidence model: weight of each geometry feature ("
            + ", ".join(GEOMETRY_FEATURES) + ") and bias, as python -m selros_semantic.fit_joins prints them")
        join_probability: float = Field(0.5, gt=0, lt=1, description="evidence model: a pair joins when its "
                                        "probability of being one room is at least this")

        @model_validator(mode="after")
        def _check_model(self) -> "AdjacencyMerger.Params":
            unknown = set(self.join_weights) - set(GEOMETRY_FEATURES) - {"bias"}
            if unknown:
                raise ValueError(f"join_weights names unknown features {sorted(unknown)}; valid: "
                                 f"{', '.join(GEOMETRY_FEATURES)}, bias")
            if self.evidence == "model" and not self.join_weights:
                raise ValueError("evidence: model needs join_weights (python -m selros_semantic.fit_joins prints "
                                 "them)")
            return self

    def merge(self, labels: np.ndarray, semantic: SemanticInfo,
              rooms: dict[int, RoomInfo]) -> tuple[np.ndarray, dict[int, int]]:
        p = self.params
        joinable = None
        if p.evidence == "model":
            threshold = float(np.log(p.join_probability / (1 - p.join_probability)))
            mean_area = sum(r.area_m2 for r in rooms.values()) / max(len(rooms), 1)

            def joinable(a: int, b: int) -> bool:
                return a in rooms and b in rooms and geometry_log_odds(
                    rooms[a], rooms[b], mean_area, len(rooms), p.join_weights) >= threshold
        elif p.evidence:
            def joinable(a: int, b: int) -> bool:
                return a in rooms and b in rooms and one_room_evidence(rooms[a], rooms[b], semantic, p.fragment_m2,
                                                                       p.wide_border_share, p.first_guesses,
                                                                       p.shared_objects)
        return merge_segments(labels, semantic.labels, {i: r.adjacent for i, r in rooms.items()}, joinable)
