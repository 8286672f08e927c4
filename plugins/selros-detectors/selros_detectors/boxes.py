"""Box arithmetic for detectors: IoU, non-maximum suppression, decoding OWL-ViT outputs (numpy only)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def box_iou(box: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Intersection over union of one box with each of several.

    Parameters
    ----------
    box : (4,) array
        x0, y0, x1, y1 (x1 >= x0, y1 >= y0).
    others : (N, 4) array
        Boxes in the same format.

    Returns
    -------
    (N,) float array; 0 where both boxes have zero area.
    """
    others = np.asarray(others, dtype=float).reshape(-1, 4)
    width = np.clip(np.minimum(box[2], others[:, 2]) - np.maximum(box[0], others[:, 0]), 0, None)
    height = np.clip(np.minimum(box[3], others[:, 3]) - np.maximum(box[1], others[:, 1]), 0, None)
    intersection = width * height
    area = (box[2] - box[0]) * (box[3] - box[1])
    areas = (others[:, 2] - others[:, 0]) * (others[:, 3] - others[:, 1])
    union = area + areas - intersection
    return np.divide(intersection, union, out=np.zeros_like(intersection), where=union > 0)


def non_max_suppression(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float,
                        labels: np.ndarray | None = None) -> np.ndarray:
    """Greedy non-maximum suppression.

    Boxes are visited by decreasing score (ties: lower index first); a box is
    dropped when its IoU with an already kept box exceeds ``iou_threshold``. With
    ``labels``, only boxes of the same label suppress each other.

    Parameters
    ----------
    boxes : (N, 4) array
        x0, y0, x1, y1.
    scores : (N,) array
    iou_threshold : float
        In [0, 1]; at 1 nothing is dropped (no IoU exceeds 1).
    labels : (N,) int array, optional

    Returns
    -------
    (K,) int array of kept indices, by decreasing score.
    """
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
    scores = np.asarray(scores, dtype=float).reshape(-1)
    order = np.lexsort((np.arange(len(scores)), -scores))
    kept: list[int] = []
    for index in order:
        if kept:
            candidates = np.array(kept)
            if labels is not None:
                candidates = candidates[np.asarray(labels)[candidates] == labels[index]]
            if candidates.size and (box_iou(boxes[index], boxes[candidates]) > iou_threshold).any():
                continue
        kept.append(int(index))
    return np.array(kept, dtype=int)


@dataclass
class ImageDetections:
    """Detections in one image: boxes (K, 4) in pixels, scores (K,), indices (K,) into the text queries."""

    boxes: np.ndarray
    scores: np.ndarray
    labels: np.ndarray


def decode_owlvit(logits: np.ndarray, pred_boxes: np.ndarray, image_sizes: list[tuple[int, int]],
                  score_threshold: float, nms_iou: float, nms_across_labels: bool = True,
                  max_detections: int = 100) -> list[ImageDetections]:
    """Turn OWL-ViT's raw outputs into per-image detections.

    Each image patch predicts one box and a logit per text query; its score is the
    sigmoid of its best query's logit and its label that query.

    Parameters
    ----------
    logits : (B, P, Q) array
        Per image, patch and query.
    pred_boxes : (B, P, 4) array
        Centre x, centre y, width, height relative to the image (0..1).
    image_sizes : list of (height, width)
        Sizes of the original images the boxes are scaled to.
    score_threshold : float
        Patches scoring below are dropped.
    nms_iou : float
        IoU above which a lower-scoring box is suppressed.
    nms_across_labels : bool
        Suppress overlapping boxes of different labels too (synonymous queries).
    max_detections : int
        At most this many detections per image, the best scoring.
    """
    logits = np.asarray(logits, dtype=float)
    pred_boxes = np.asarray(pred_boxes, dtype=float)
    results = []
    for image_logits, image_boxes, (height, width) in zip(logits, pred_boxes, image_sizes):
        best = image_logits.argmax(axis=1)
        scores = 1.0 / (1.0 + np.exp(-image_logits[np.arange(len(best)), best]))
        cx, cy, w, h = image_boxes.T
        corners = np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1)
        corners = np.clip(corners, 0.0, 1.0) * np.array([width, height, width, height], dtype=float)
        keep = np.nonzero(scores >= score_threshold)[0]
        kept = keep[non_max_suppression(corners[keep], scores[keep], nms_iou,
                                        None if nms_across_labels else best[keep])][:max_detections]
        results.append(ImageDetections(boxes=corners[kept], scores=scores[kept], labels=best[kept]))
    return results
