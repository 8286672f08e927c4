"""Integration S' = g(S, I): union of same-label segments connected through borders that show they are one room.

Equal labels alone are not enough: an LLM (or the offline reasoner) may give two
neighbouring rooms of the same type one label. A join of two neighbouring
segments with the same label needs evidence that they are pieces of one room:

* one of them is a fragment (smaller than ``fragment_m2``, too small to be a room: a
  sliver left by the segmenter joins its room whatever the contact);
* or, for two room-sized segments, their border is more than a corner contact (two
  rooms touching at a corner are two rooms) and either wide for their size (at least
  ``wide_border_share`` of the narrower segment's width: one room cut by furniture)
  or, with ``first_guesses``, each segment's own objects point to the shared type (its
  first, room-level guess names it; a labeler that makes no first guesses, a single
  query, gives only its labels, and they are taken as that evidence).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .interfaces import Merger
from .types import RoomInfo, SemanticInfo, room_type_of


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
    """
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


def one_room_evidence(a: RoomInfo, b: RoomInfo, semantic: SemanticInfo, fragment_m2: float,
                      wide_border_share: float, first_guesses: bool = True) -> bool:
    """Whether two neighbouring segments with the same label show they are pieces of one room.

    See the module docstring. A pair with no recorded border is not joined.
    """
    border = next((boundary for boundary in a.boundaries if boundary.neighbour == b.id), None)
    if border is None:
        return False
    if min(a.area_m2, b.area_m2) < fragment_m2:
        return True
    if border.kind == "corner":
        return False
    if border.length_m >= wide_border_share * min(a.width_m, b.width_m):
        return True
    if not first_guesses:
        return False
    if a.id not in semantic.first_guess or b.id not in semantic.first_guess:
        return True   # a single-query labeler: its label is all the object evidence there is
    room_type = room_type_of(semantic.labels.get(a.id, ""))
    return all(room_type_of(semantic.first_guess[s]) == room_type for s in (a.id, b.id))


class AdjacencyMerger(Merger):
    """Union of same-label neighbouring segments whose border, size or objects show they are one room."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        evidence: bool = Field(True, description="join only pieces that show they are one room (see "
                                                 "fragment_m2, wide_border_share); false: every pair of "
                                                 "neighbours with the same label, as in the paper")
        fragment_m2: float = Field(2.5, ge=0, description="a segment smaller than this is a fragment of a room "
                                                         "and joins its same-labelled neighbour")
        wide_border_share: float = Field(1.0, ge=0, description="two room-sized segments join when their border "
                                         "is at least this share of the narrower one's width, or when each one's "
                                         "first guess names their type")
        first_guesses: bool = Field(True, description="count each segment's first guess naming the shared type "
                                                      "as evidence that two room-sized segments are one room")

    def merge(self, labels: np.ndarray, semantic: SemanticInfo,
              rooms: dict[int, RoomInfo]) -> tuple[np.ndarray, dict[int, int]]:
        p = self.params
        joinable = None
        if p.evidence:
            def joinable(a: int, b: int) -> bool:
                return a in rooms and b in rooms and one_room_evidence(rooms[a], rooms[b], semantic, p.fragment_m2,
                                                                       p.wide_border_share, p.first_guesses)
        return merge_segments(labels, semantic.labels, {i: r.adjacent for i, r in rooms.items()}, joinable)
