"""Segmentation and labelling metrics of SPEC.md section 3 (plain functions on label images)."""

from __future__ import annotations

import numpy as np

from .errors import SelrosError
from .types import room_type_of


def _check_pair(gt: np.ndarray, pred: np.ndarray, mask: np.ndarray | None) -> None:
    for name, labels in (("ground truth", gt), ("prediction", pred)):
        if not (isinstance(labels, np.ndarray) and labels.ndim == 2 and labels.dtype.kind in "iu"):
            given = (f"a {labels.ndim}-D array of {labels.dtype}" if isinstance(labels, np.ndarray)
                     else type(labels).__name__)
            raise SelrosError(f"the {name} must be a 2-D integer label array (0 = no room, 1..N), got {given}")
        if labels.size and labels.min() < 0:
            raise SelrosError(f"the {name} has negative ids (smallest {labels.min()}); ids are 0 (no room) and 1..N")
    if mask is not None and not (isinstance(mask, np.ndarray) and mask.dtype == bool and mask.shape == gt.shape):
        given = (f"an array of {mask.dtype} of shape {mask.shape}" if isinstance(mask, np.ndarray)
                 else type(mask).__name__)
        raise SelrosError(f"the evaluation mask must be a bool array of the labels' shape {gt.shape}, got {given}")
    if gt.shape != pred.shape:
        raise SelrosError(f"ground truth is {gt.shape[1]}x{gt.shape[0]} pixels but the prediction is "
                          f"{pred.shape[1]}x{pred.shape[0]}; both must have the same size")
    if not (gt > 0).any():
        raise SelrosError("the ground truth has no rooms (every pixel is 0 / black)")


def overlap_table(gt: np.ndarray, pred: np.ndarray, mask: np.ndarray | None = None):
    """Pixel counts of every (ground-truth room, predicted segment) pair.

    Returns
    -------
    gt_ids, pred_ids : 1-D int arrays (without 0)
    inter : (len(gt_ids), len(pred_ids)) intersection pixel counts
    gt_area, pred_area : pixel counts of each room / segment
    """
    _check_pair(gt, pred, mask)
    g, p = gt.ravel(), pred.ravel()
    if mask is not None:
        keep = mask.ravel()
        g, p = g[keep], p[keep]
    gt_values, g = np.unique(g, return_inverse=True) if g.max(initial=0) > 4096 else (None, g.astype(np.int64))
    pred_values, p = np.unique(p, return_inverse=True) if p.max(initial=0) > 4096 else (None, p.astype(np.int64))
    gt_count = np.bincount(g)
    pred_count = np.bincount(p)
    # one bincount over (gt, pred) pairs gives the whole contingency table
    table = np.bincount(g * len(pred_count) + p, minlength=len(gt_count) * len(pred_count)).reshape(
        len(gt_count), len(pred_count))
    gt_ids = _present_ids(gt_count, gt_values)
    pred_ids = _present_ids(pred_count, pred_values)
    if gt_ids.size == 0:
        raise SelrosError("no ground-truth room pixel lies inside the evaluation mask")
    rows, cols = _present_rows(gt_count, gt_values), _present_rows(pred_count, pred_values)
    return gt_ids, pred_ids, table[np.ix_(rows, cols)], gt_count[rows], pred_count[cols]


def _present_rows(count: np.ndarray, values: np.ndarray | None) -> np.ndarray:
    """Indices of the table rows that are present room / segment ids (not 0)."""
    rows = np.nonzero(count)[0]
    ids = rows if values is None else values[rows]
    return rows[ids > 0]


def _present_ids(count: np.ndarray, values: np.ndarray | None) -> np.ndarray:
    rows = _present_rows(count, values)
    return rows if values is None else values[rows]


def _iou_matrix(inter, gt_area, pred_area) -> np.ndarray:
    union = gt_area[:, None] + pred_area[None, :] - inter
    return np.divide(inter, union, out=np.zeros(inter.shape, dtype=float), where=union > 0)


def msiou_weights(count: int) -> np.ndarray:
    """Weights a_j = max(1 - 0.1 (j - 1), 0.1) of the j-th best segment of a room."""
    return np.maximum(1.0 - 0.1 * np.arange(count), 0.1)


def segmentation_metrics(gt: np.ndarray, pred: np.ndarray, mask: np.ndarray | None = None) -> dict:
    """IoU, MSIoU, Bormann precision / recall and counts of one home.

    Parameters
    ----------
    gt, pred : (H, W) int arrays
        Ground-truth rooms and predicted segments, 0 = no room.
    mask : (H, W) bool array, optional
        Only these pixels count (e.g. free space).

    Returns
    -------
    dict with ``iou`` (mean over ground-truth rooms of the best IoU of any segment),
    ``msiou`` (match-scaled IoU), ``precision`` / ``recall`` (Bormann et al. 2016:
    share of each segment inside its best room / of each room covered by its best
    segment, averaged), ``gt_rooms``, ``segments``, ``over_segmented`` (rooms owning
    more than one segment) and ``under_segmented`` (segments of which at least two
    rooms each hold 20 %); all scores in 0..1.
    """
    gt_ids, pred_ids, inter, gt_area, pred_area = overlap_table(gt, pred, mask)
    n_gt = len(gt_ids)
    if len(pred_ids) == 0:
        return {"iou": 0.0, "msiou": 0.0, "precision": 0.0, "recall": 0.0, "gt_rooms": n_gt,
                "segments": 0, "over_segmented": 0, "under_segmented": 0}
    iou = _iou_matrix(inter, gt_area, pred_area)
    owner = np.argmax(inter, axis=0)
    owned = inter.max(axis=0) > 0
    ms = np.zeros(n_gt)
    for room in range(n_gt):
        scores = np.sort(iou[room, owned & (owner == room)])[::-1]
        if scores.size:
            weights = msiou_weights(scores.size)
            ms[room] = float((weights * scores).sum() / weights.sum())
    segments_per_room = np.bincount(owner[owned], minlength=n_gt)
    share = inter / np.maximum(pred_area[None, :], 1)
    return {
        "iou": float(iou.max(axis=1).mean()),
        "msiou": float(ms.mean()),
        "precision": float((inter.max(axis=0) / np.maximum(pred_area, 1)).mean()),
        "recall": float((inter.max(axis=1) / np.maximum(gt_area, 1)).mean()),
        "gt_rooms": int(n_gt),
        "segments": int(len(pred_ids)),
        "over_segmented": int((segments_per_room > 1).sum()),
        "under_segmented": int(((share >= 0.2).sum(axis=0) >= 2).sum()),
    }


def semantic_accuracy(gt: np.ndarray, gt_types: dict[int, str], pred: np.ndarray,
                      pred_labels: dict[int, str]) -> dict:
    """Share of predicted segments whose type matches the ground-truth room they overlap most.

    Labels are normalised to types (``"LivingRoom2"`` -> ``LivingRoom``). Segments that
    overlap no ground-truth room, or whose room has no type in ``gt_types``, cannot be
    judged and are left out; segments without a label count as wrong.

    Returns
    -------
    dict with ``accuracy`` (0..1), ``correct`` and ``judged`` counts and
    ``per_segment`` {segment id: {"predicted", "true", "correct"}}.
    """
    gt_ids, pred_ids, inter, _, _ = overlap_table(gt, pred)
    per_segment = {}
    for column, seg in enumerate(pred_ids):
        if inter[:, column].max() == 0:
            continue
        true_room = int(gt_ids[np.argmax(inter[:, column])])
        if true_room not in gt_types:
            continue
        true_type = room_type_of(gt_types[true_room])
        predicted = room_type_of(pred_labels[int(seg)]) if int(seg) in pred_labels else None
        per_segment[int(seg)] = {"predicted": predicted, "true": true_type, "correct": predicted == true_type}
    correct = sum(v["correct"] for v in per_segment.values())
    judged = len(per_segment)
    return {"accuracy": correct / judged if judged else 0.0, "correct": correct, "judged": judged,
            "per_segment": per_segment}
