"""Checks of what a plugin returns, at the boundary between pipeline stages.

A plugin's output is checked before the next stage uses it, so a broken plugin ends in
one clear error that names it (``source``, e.g. ``segmenter 'vrf'``) instead of a crash
somewhere downstream.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from .errors import SelrosError, short_repr
from .limits import limit, over_limit
from .types import DetectedObject, SemanticInfo

MAX_LABEL_CHARS = 64
ROOM_LABEL = re.compile(r"[A-Za-z][A-Za-z0-9 _\-]{0,63}")
_BLANKS = re.compile(r"[\s\x00-\x1f\x7f]+")


def check_label_array(labels: Any, source: str) -> np.ndarray:
    """A 2-D array of non-negative integer segment ids (0 = no room), or one clear error naming ``source``."""
    if not isinstance(labels, np.ndarray):
        raise SelrosError(f"{source} gave {type(labels).__name__}, not a label image; a label image is a 2-D "
                          "integer numpy array (0 = no room, 1..N segments)")
    if labels.ndim != 2:
        raise SelrosError(f"{source} gave a {labels.ndim}-D array; a label image is 2-D (rows, columns)")
    if labels.dtype == np.bool_ or not np.issubdtype(labels.dtype, np.integer):
        raise SelrosError(f"{source} gave labels of type {labels.dtype}; segment ids must be integers "
                          "(e.g. int32: 0 = no room, 1..N segments)")
    if labels.size and labels.min() < 0:
        raise SelrosError(f"{source} gave negative segment ids (smallest {labels.min()}); ids are 0 (no room) "
                          "and 1..N")
    return labels


def check_labels(labels: Any, shape: tuple[int, int], source: str) -> np.ndarray:
    """A label image as int32, or one clear error.

    Valid: a 2-D integer array of the map's shape, 0 = no room, segment ids 1..N with
    at least one segment and N at most the ``segments`` limit.
    """
    labels = check_label_array(labels, source)
    if labels.shape != tuple(shape):
        raise SelrosError(f"{source} gave a {labels.shape[1]}x{labels.shape[0]} label image but the map is "
                          f"{shape[1]}x{shape[0]} pixels; it must have the map's shape")
    highest = int(labels.max(initial=0))
    if highest == 0:
        raise SelrosError(f"{source} found no segment (every label is 0); a segmentation needs at least one room")
    if highest > limit("segments"):
        raise over_limit("segments", f"{source} gave segment ids up to {highest:,}")
    return labels.astype(np.int32, copy=False)


def check_detections(per_view: Any, views: int, source: str) -> list[list[DetectedObject]]:
    """One list of :class:`DetectedObject` per view, in the views' order, or one clear error."""
    if not isinstance(per_view, (list, tuple)) or len(per_view) != views:
        got = f"{len(per_view)} lists" if isinstance(per_view, (list, tuple)) else type(per_view).__name__
        raise SelrosError(f"{source} returned {got} for {views} views; it must return one list of "
                          "DetectedObject per view, in the views' order")
    for index, detections in enumerate(per_view):
        if not isinstance(detections, (list, tuple)) or not all(isinstance(d, DetectedObject) for d in detections):
            raise SelrosError(f"{source} returned {type(detections).__name__} for view {index}; every view's "
                              "detections must be a list of selros_core.DetectedObject")
    return [list(detections) for detections in per_view]


def object_label(label: str) -> str:
    """An object name as the semantic stage sees it: one line, single spaces, at most 64 characters.

    Object names reach LLM prompts; a newline in one could forge a line of the answer format.
    """
    return _BLANKS.sub(" ", label).strip()[:MAX_LABEL_CHARS].strip()


def check_semantic(semantic: Any, segment_ids: list[int], source: str) -> SemanticInfo:
    """Semantic information with labels ``<Type><n>`` for known segments only, or one clear error."""
    if not isinstance(semantic, SemanticInfo):
        raise SelrosError(f"{source} returned {type(semantic).__name__}; a labeler must return "
                          "selros_core.SemanticInfo")
    known = set(segment_ids)
    unknown = sorted(seg for seg in semantic.labels if seg not in known)
    if unknown:
        raise SelrosError(f"{source} labelled segments {unknown[:5]} that the segmentation does not have; "
                          f"its segments are {sorted(known)[:10]}{' ...' if len(known) > 10 else ''}")
    for seg, label in semantic.labels.items():
        if not isinstance(label, str) or not ROOM_LABEL.fullmatch(label):
            raise SelrosError(f"{source} labelled segment {seg} {short_repr(label, 70)}; a label is <Type><n> "
                              "such as Bedroom2 "
                              "(a letter, then letters, digits, spaces, '_' or '-', at most 64 characters)")
    return semantic


def check_merge(result: Any, segment_ids: list[int], shape: tuple[int, int],
                source: str) -> tuple[np.ndarray, dict[int, int]]:
    """A merger's ``(merged label image, old id -> new id mapping)``, complete and in agreement, or one clear
    error."""
    if not (isinstance(result, (tuple, list)) and len(result) == 2):
        got = type(result).__name__
        if isinstance(result, (tuple, list)):
            got = f"a {got} of {len(result)}"
        raise SelrosError(f"{source} returned {got}; merge() must return a pair (merged label image, "
                          "dict of old segment id -> new room id)")
    merged, mapping = result
    if not isinstance(mapping, dict) or not all(isinstance(k, (int, np.integer)) and isinstance(v, (int, np.integer))
                                                for k, v in mapping.items()):
        raise SelrosError(f"{source} returned a mapping of type {type(mapping).__name__}; it must be a dict of "
                          "old segment id -> new room id (integers)")
    mapping = {int(k): int(v) for k, v in mapping.items()}
    missing = [seg for seg in segment_ids if seg not in mapping]
    if missing or len(mapping) != len(segment_ids):
        extra = sorted(set(mapping) - set(segment_ids))
        what = f"no room for segments {missing[:5]}" if missing else f"rooms for segments {extra[:5]} that do not exist"
        raise SelrosError(f"{source} returned a mapping with {what}; it must map every segment to a room")
    merged = check_labels(merged, shape, source)
    rooms = set(np.unique(merged).tolist()) - {0}
    if rooms != set(mapping.values()):
        raise SelrosError(f"{source} returned merged labels whose rooms {sorted(rooms)[:8]} are not the rooms of "
                          f"its mapping {sorted(set(mapping.values()))[:8]}")
    return merged, mapping
