"""IoU, non-maximum suppression and OWL-ViT output decoding on hand-constructed boxes."""

import numpy as np
import pytest
from selros_detectors.boxes import box_iou, decode_owlvit, non_max_suppression


def test_box_iou_of_identical_disjoint_half_overlapping_and_empty_boxes():
    box = np.array([0.0, 0.0, 2.0, 2.0])
    others = np.array([[0, 0, 2, 2], [5, 5, 6, 6], [1, 0, 3, 2], [1, 1, 1, 1]], dtype=float)
    assert box_iou(box, others).tolist() == pytest.approx([1.0, 0.0, 2 / 6, 0.0])
    assert box_iou(np.array([1.0, 1.0, 1.0, 1.0]), np.array([[1.0, 1.0, 1.0, 1.0]])).tolist() == [0.0]


# A and B overlap heavily (IoU 0.8), C is apart, D overlaps A a little (IoU 1/7).
BOXES = np.array([[0, 0, 10, 10], [0, 0, 10, 8], [50, 50, 60, 60], [8, 0, 14, 10]], dtype=float)
SCORES = np.array([0.9, 0.8, 0.7, 0.95])


def test_nms_drops_the_weaker_of_overlapping_boxes_and_orders_by_score():
    assert box_iou(BOXES[0], BOXES[1:]).tolist() == pytest.approx([0.8, 0.0, 20 / 140])
    assert non_max_suppression(BOXES, SCORES, 0.5).tolist() == [3, 0, 2]
    # a stricter threshold lets D (IoU 1/7 with A, 16/124 with B) suppress both
    assert box_iou(BOXES[3], BOXES[1:2]).tolist() == pytest.approx([16 / 124])
    assert non_max_suppression(BOXES, SCORES, 0.1).tolist() == [3, 2]
    assert non_max_suppression(BOXES, SCORES, 0.135).tolist() == [3, 1, 2]
    assert non_max_suppression(BOXES, SCORES, 1.0).tolist() == [3, 0, 1, 2]


def test_nms_with_labels_only_suppresses_within_a_label():
    labels = np.array([0, 1, 0, 0])
    assert non_max_suppression(BOXES, SCORES, 0.5, labels).tolist() == [3, 0, 1, 2]
    same = np.array([0, 0, 0, 0])
    assert non_max_suppression(BOXES, SCORES, 0.5, same).tolist() == [3, 0, 2]


def test_nms_ties_keep_the_lower_index_and_empty_input_is_fine():
    boxes = np.array([[0, 0, 4, 4], [0, 0, 4, 4]], dtype=float)
    assert non_max_suppression(boxes, np.array([0.5, 0.5]), 0.5).tolist() == [0]
    assert non_max_suppression(np.zeros((0, 4)), np.zeros(0), 0.5).tolist() == []


def logit(p):
    return float(np.log(p / (1 - p)))


def test_decode_scores_labels_boxes_threshold_nms_and_cap():
    # one image of 100 x 200 (height x width), 4 patches, 2 queries
    logits = np.array([[[logit(0.9), logit(0.2)],     # patch 0: query 0 at 0.9
                        [logit(0.1), logit(0.85)],    # patch 1: query 1 at 0.85, same box as patch 0
                        [logit(0.05), logit(0.03)],   # patch 2: below the threshold
                        [logit(0.6), logit(0.3)]]])   # patch 3: elsewhere, extends past the right edge
    boxes = np.array([[[0.25, 0.5, 0.5, 0.5], [0.25, 0.5, 0.5, 0.5], [0.5, 0.5, 1.0, 1.0], [0.95, 0.2, 0.2, 0.2]]])
    (image,) = decode_owlvit(logits, boxes, [(100, 200)], score_threshold=0.1, nms_iou=0.3)
    assert image.labels.tolist() == [0, 0]
    assert image.scores.tolist() == pytest.approx([0.9, 0.6])
    np.testing.assert_allclose(image.boxes, [[0, 25, 100, 75], [170, 10, 200, 30]])
    (per_label,) = decode_owlvit(logits, boxes, [(100, 200)], 0.1, 0.3, nms_across_labels=False)
    assert per_label.labels.tolist() == [0, 1, 0]
    (capped,) = decode_owlvit(logits, boxes, [(100, 200)], 0.1, 0.3, nms_across_labels=False, max_detections=2)
    assert capped.scores.tolist() == pytest.approx([0.9, 0.85])
    (everything,) = decode_owlvit(logits, boxes, [(100, 200)], 0.0, 1.0)
    assert len(everything.scores) == 4


def test_decode_scales_each_image_to_its_own_size():
    logits = np.full((2, 1, 1), logit(0.5))
    boxes = np.array([[[0.5, 0.5, 1.0, 1.0]], [[0.5, 0.5, 1.0, 1.0]]])
    first, second = decode_owlvit(logits, boxes, [(10, 20), (30, 40)], 0.1, 0.5)
    assert first.boxes.tolist() == [[0, 0, 20, 10]] and second.boxes.tolist() == [[0, 0, 40, 30]]
