"""Statistics of per-segment object lists, measured alike on the SeLRoS release and on generated homes.

Each label of a segment's list is put in one class by what it names
(:func:`.lvis.label_rooms`) and where the segment lies (its ground-truth room and
that room's neighbours): ``own`` names an object of the segment's room type,
``neighbour`` one of a neighbouring room's type only, ``elsewhere`` one of neither,
``anywhere`` an object found in three or four room types, ``nowhere`` nothing a
ProcTHOR home has. A label is ``home-wide`` when most segments of its home report it.

Per room type, the share of its segments whose list names one of the type's
:data:`SIGNATURES` (large objects that tell that room type from the others), and the
share naming a signature of another type that no object of the segment's own type is
reported under (a leak, not an object the room has): whether the objects that tell
the rooms apart are reported where they stand and how often they leak elsewhere; and
the share of its labels that name an object of other rooms only (``neighbour`` or
``elsewhere``): how much of its list the rest of the home fills.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from selros_core.merge import label_jaccard

from .lvis import ANY_ROOM, BATH, BED, KITCHEN, LIVING, label_rooms

CLASSES = ("own", "neighbour", "elsewhere", "anywhere", "nowhere")
NEIGHBOUR_REACH_M = 0.5  # ground-truth rooms closer than this are neighbours (reachable maps leave gaps)
HOME_WIDE_SHARE = 0.6  # a label reported by at least this share of a home's segments is home-wide
MIN_SEGMENTS_HOME_WIDE = 3
# the large objects that tell a room type from the others, written down from what the rooms are
# (before any fitting, not read from the lists)
SIGNATURES: dict[str, frozenset[str]] = {
    BATH: frozenset({"toilet", "cistern", "bathtub", "shower_curtain", "toilet_tissue"}),
    BED: frozenset({"bed", "headboard", "mattress", "pillow"}),
    KITCHEN: frozenset({"refrigerator", "stove", "oven", "microwave_oven", "dishwasher"}),
    LIVING: frozenset({"sofa", "armchair", "coffee_table", "television_set"}),
}


@dataclass(frozen=True)
class SegmentContext:
    """Where a segment lies: the type of the ground-truth room it overlaps most, its neighbours' types, that room."""

    own: str | None
    neighbours: frozenset[str]
    room: int = 0


def room_neighbours(gt_labels: np.ndarray, resolution: float) -> dict[int, set[int]]:
    """Ground-truth room id -> the ids of the rooms closer than ``NEIGHBOUR_REACH_M`` to it."""
    reach = max(1, int(round(NEIGHBOUR_REACH_M / resolution)))
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1))
    neighbours = {}
    height, width = gt_labels.shape
    for room in np.unique(gt_labels).tolist():
        if room:
            rows, cols = np.nonzero(gt_labels == room)
            r0, r1 = max(rows.min() - reach, 0), min(rows.max() + reach + 1, height)
            c0, c1 = max(cols.min() - reach, 0), min(cols.max() + reach + 1, width)
            window = gt_labels[r0:r1, c0:c1]
            grown = cv2.dilate((window == room).astype(np.uint8), kernel) > 0
            neighbours[room] = set(np.unique(window[grown]).tolist()) - {0, room}
    return neighbours


def segment_rooms(segmentation: np.ndarray, gt_labels: np.ndarray) -> dict[int, int]:
    """The ground-truth room each segment overlaps most.

    Parameters
    ----------
    segmentation : (H, W) int segment ids, 0 = none
    gt_labels : (H, W) int ground-truth room ids, 0 = none

    Returns
    -------
    dict segment id -> room id (0 when the segment overlaps no room), for every segment present.
    """
    rooms = {}
    for segment in np.unique(segmentation).tolist():
        if segment == 0:
            continue
        ids, counts = np.unique(gt_labels[(segmentation == segment) & (gt_labels > 0)], return_counts=True)
        rooms[segment] = int(ids[np.argmax(counts)]) if len(ids) else 0
    return rooms


def segment_contexts(segmentation: np.ndarray, gt_labels: np.ndarray, gt_types: dict[int, str],
                     resolution: float) -> dict[int, SegmentContext]:
    """The :class:`SegmentContext` of every segment of a label image.

    Parameters
    ----------
    segmentation : (H, W) int segment ids, 0 = none
    gt_labels : (H, W) int ground-truth room ids, 0 = none
    gt_types : ground-truth room id -> room type
    resolution : metres per pixel

    Returns
    -------
    dict segment id -> context; a segment overlapping no typed room has ``own`` None.
    """
    near = room_neighbours(gt_labels, resolution)
    neighbours = {room: {gt_types[r] for r in near.get(room, set()) if r in gt_types} for room in gt_types}
    contexts = {}
    for segment, room in segment_rooms(segmentation, gt_labels).items():
        own = gt_types.get(room)
        contexts[segment] = SegmentContext(own, frozenset(neighbours.get(room, set()) - ({own} if own else set())),
                                           room)
    return contexts


def label_class(label: str, context: SegmentContext) -> str:
    """One of :data:`CLASSES` for a label reported in a segment with this context."""
    rooms = label_rooms().get(label)
    if not rooms:
        return "nowhere"
    if len(rooms) >= 3:
        return "anywhere"
    if context.own in rooms:
        return "own"
    if rooms & context.neighbours:
        return "neighbour"
    return "elsewhere"


def home_statistics(lists: dict[int, list[str]], contexts: dict[int, SegmentContext]) -> dict[str, float]:
    """Counts of one home: segments, labels, labels per class, home-wide labels and their reports, and the
    similarity of pairs of lists of one room and of two rooms.

    Only segments with a context that has a room type count.
    """
    segments = [s for s in lists if s in contexts and contexts[s].own is not None]
    result = {"homes": 1.0, "segments": float(len(segments)), "labels": 0.0,
              **{name: 0.0 for name in CLASSES}, "home_wide_reports": 0.0, "home_wide_labels": 0.0,
              "segments_home_wide": 0.0, "labels_home_wide_homes": 0.0,
              **{f"{which}_{key}": 0.0 for which in ("same_room", "other_room")
                 for key in ("pairs", "jaccard", "jaccard_squares")},
              **{f"{kind}_{room}": 0.0 for room in SIGNATURES for kind in ("segments", "signature_own",
                                                                             "signature_other", "labels", "away",
                                                                             "segments_not", "signature_elsewhere")}}
    reports: dict[str, int] = {}
    for segment in segments:
        labels = sorted(set(lists[segment]))
        own = contexts[segment].own
        kinds = [label_class(label, contexts[segment]) for label in labels]
        result["labels"] += len(labels)
        for label, label_kind in zip(labels, kinds):
            result[label_kind] += 1
            reports[label] = reports.get(label, 0) + 1
        if own in SIGNATURES:
            result[f"segments_{own}"] += 1
            result[f"signature_own_{own}"] += bool(SIGNATURES[own].intersection(labels))
            result[f"signature_other_{own}"] += any(own not in label_rooms().get(label, ANY_ROOM)
                                                    for room in SIGNATURES if room != own
                                                    for label in SIGNATURES[room].intersection(labels))
            result[f"labels_{own}"] += len(labels)
            result[f"away_{own}"] += sum(kind in ("neighbour", "elsewhere") for kind in kinds)
        for room, signature in SIGNATURES.items():
            if room != own:
                result[f"segments_not_{room}"] += 1
                result[f"signature_elsewhere_{room}"] += bool(signature.intersection(labels))
    for i, first in enumerate(segments):
        for second in segments[i + 1:]:
            one_room = contexts[first].room != 0 and contexts[first].room == contexts[second].room
            which = "same_room" if one_room else "other_room"
            similarity = label_jaccard(lists[first], lists[second])
            result[f"{which}_pairs"] += 1
            result[f"{which}_jaccard"] += similarity
            result[f"{which}_jaccard_squares"] += similarity ** 2
    if len(segments) >= MIN_SEGMENTS_HOME_WIDE:
        wide = [label for label, count in reports.items() if count >= HOME_WIDE_SHARE * len(segments)]
        result["home_wide_labels"] = float(len(wide))
        result["home_wide_reports"] = float(sum(reports[label] for label in wide))
        result["segments_home_wide"] = float(len(segments))
        result["labels_home_wide_homes"] = float(sum(len(set(lists[s])) for s in segments))
    return result


def summarise(homes: list[dict[str, float]]) -> dict[str, float]:
    """Corpus figures from :func:`home_statistics` of several homes.

    ``labels_per_segment``; the share of each class among all labels; ``home_wide_share``:
    the share of labels (in homes of at least three segments) that are home-wide;
    ``home_wide_per_home``: home-wide labels per such home; ``same_room_jaccard`` and
    ``other_room_jaccard``: the mean :func:`selros_core.merge.label_jaccard` of two lists of a home whose segments
    lie in one ground-truth room, and in two (``..._pairs``: how many pairs; ``..._jaccard_error``: the
    standard error of that mean); per room type ``ROOM_segments``,
    ``ROOM_own_signature`` and ``ROOM_other_signature``: the share of that type's segments
    naming one of its signatures, one of another type's that the type's own objects do not explain;
    ``ROOM_labels`` and ``ROOM_away_share``: its segments' labels, the share of them naming only
    objects of other room types; ``ROOM_elsewhere_segments`` and ``ROOM_elsewhere_signature``: the
    segments of the other types, the share of them naming one of this type's signatures.
    """
    total = {key: sum(home[key] for home in homes) for key in homes[0]} if homes else {}
    labels = max(total.get("labels", 0.0), 1.0)
    wide_homes = sum(1 for home in homes if home["segments_home_wide"] > 0)
    summary = {"homes": total.get("homes", 0.0),
               "segments_per_home": total.get("segments", 0.0) / max(total.get("homes", 0.0), 1.0),
               "labels_per_segment": total.get("labels", 0.0) / max(total.get("segments", 0.0), 1.0)}
    summary.update({f"{name}_share": total.get(name, 0.0) / labels for name in CLASSES})
    summary["home_wide_share"] = total.get("home_wide_reports", 0.0) / max(total.get("labels_home_wide_homes", 0.0), 1)
    summary["home_wide_per_home"] = total.get("home_wide_labels", 0.0) / max(wide_homes, 1)
    for which in ("same_room", "other_room"):
        pairs = max(total.get(f"{which}_pairs", 0.0), 1.0)
        mean = total.get(f"{which}_jaccard", 0.0) / pairs
        spread = max(total.get(f"{which}_jaccard_squares", 0.0) / pairs - mean ** 2, 0.0)
        summary[f"{which}_pairs"] = total.get(f"{which}_pairs", 0.0)
        summary[f"{which}_jaccard"] = mean
        summary[f"{which}_jaccard_error"] = float(np.sqrt(spread / pairs))
    for room in SIGNATURES:
        segments = total.get(f"segments_{room}", 0.0)
        summary[f"{room}_segments"] = segments
        summary[f"{room}_own_signature"] = total.get(f"signature_own_{room}", 0.0) / max(segments, 1.0)
        summary[f"{room}_other_signature"] = total.get(f"signature_other_{room}", 0.0) / max(segments, 1.0)
        summary[f"{room}_labels"] = total.get(f"labels_{room}", 0.0)
        summary[f"{room}_away_share"] = total.get(f"away_{room}", 0.0) / max(summary[f"{room}_labels"], 1.0)
        summary[f"{room}_elsewhere_segments"] = total.get(f"segments_not_{room}", 0.0)
        summary[f"{room}_elsewhere_signature"] = (total.get(f"signature_elsewhere_{room}", 0.0)
                                                  / max(summary[f"{room}_elsewhere_segments"], 1.0))
    return summary
