"""Integration S' = g(S, I): union of same-label segments connected through adjacency."""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict

from .interfaces import Merger
from .types import RoomInfo, SemanticInfo


def merge_segments(labels: np.ndarray, segment_labels: dict[int, str],
                   adjacency: dict[int, list[int]]) -> tuple[np.ndarray, dict[int, int]]:
    """Merge segments that share a semantic label and are connected through adjacency.

    Parameters
    ----------
    labels : (H, W) int array
        Segmentation S (0 = no room).
    segment_labels : dict of int -> str
        Label of each segment, e.g. ``{1: "Bedroom1", 2: "Bedroom1"}``.
    adjacency : dict of int -> list of int
        Neighbours of each segment.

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
                    and segment_labels.get(seg) == segment_labels.get(neighbour):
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


class AdjacencyMerger(Merger):
    """Union of same-label segments connected through adjacency (the paper's integration)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

    def merge(self, labels: np.ndarray, semantic: SemanticInfo,
              rooms: dict[int, RoomInfo]) -> tuple[np.ndarray, dict[int, int]]:
        return merge_segments(labels, semantic.labels, {i: r.adjacent for i, r in rooms.items()})
