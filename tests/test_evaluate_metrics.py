"""The metrics of SPEC.md section 3 on hand-made label images, with the answers worked out by hand."""

from __future__ import annotations

import numpy as np
import pytest

from selros_core import SelrosError
from selros_core.metrics import msiou_weights, segmentation_metrics, semantic_accuracy
from selros_core.report import mean_scores


def halves() -> np.ndarray:
    """10x10 ground truth: room 1 = columns 0-4 (50 px), room 2 = columns 5-9 (50 px)."""
    gt = np.zeros((10, 10), np.int32)
    gt[:, :5], gt[:, 5:] = 1, 2
    return gt


def test_over_segmented_room():
    # room 1 split into columns 0-2 (30 px) and 3-4 (20 px); room 2 is one segment
    pred = np.zeros((10, 10), np.int32)
    pred[:, :3], pred[:, 3:5], pred[:, 5:] = 1, 2, 3
    result = segmentation_metrics(halves(), pred)
    # IoU: room 1 best 30/50 = 0.6, room 2 1.0 -> 0.8
    assert result["iou"] == pytest.approx(0.8)
    # MSIoU room 1: IoUs 0.6, 0.4 weighted 1, 0.9 and normalised: (0.6 + 0.36) / 1.9
    assert result["msiou"] == pytest.approx(((0.6 + 0.9 * 0.4) / 1.9 + 1.0) / 2)
    # precision: every segment lies inside one room; recall: room 1's best segment covers 30 of 50 px
    assert result["precision"] == pytest.approx(1.0)
    assert result["recall"] == pytest.approx((0.6 + 1.0) / 2)
    assert (result["gt_rooms"], result["segments"], result["over_segmented"], result["under_segmented"]) == (2, 3, 1, 0)


def test_under_segmented_home():
    gt = np.zeros((10, 10), np.int32)
    gt[:, :6], gt[:, 6:] = 1, 2                 # 60 px and 40 px
    pred = np.ones((10, 10), np.int32)          # one segment over both
    result = segmentation_metrics(gt, pred)
    assert result["iou"] == pytest.approx((60 / 100 + 40 / 100) / 2)
    # the segment belongs to room 1 (60 px overlap); room 2 owns no segment and scores 0
    assert result["msiou"] == pytest.approx((0.6 + 0.0) / 2)
    assert result["precision"] == pytest.approx(0.6)
    assert result["recall"] == pytest.approx(1.0)
    assert (result["over_segmented"], result["under_segmented"]) == (0, 1)


def test_msiou_weights_stop_at_a_tenth():
    assert msiou_weights(12).tolist() == pytest.approx([1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.1, 0.1])
    # one 20-px room: a 10-px segment (IoU 0.5) and ten 1-px segments (IoU 0.05 each)
    gt = np.ones((1, 20), np.int32)
    pred = np.concatenate([np.ones(10, np.int32), np.arange(2, 12, dtype=np.int32)])[None, :]
    result = segmentation_metrics(gt, pred)
    weights = 5.5 + 0.1                          # 1.0 + 0.9 + ... + 0.1, and 0.1 for the 11th
    assert result["msiou"] == pytest.approx((0.5 + 0.05 * (4.5 + 0.1)) / weights)
    assert result["iou"] == pytest.approx(0.5)


def test_segment_spilling_outside_the_ground_truth_and_a_mask():
    gt = np.zeros((10, 10), np.int32)
    gt[:, :5] = 1
    pred = np.zeros((10, 10), np.int32)
    pred[:, :7] = 1                              # 70 px, 50 of them in the room
    result = segmentation_metrics(gt, pred)
    assert result["iou"] == pytest.approx(50 / 70) and result["precision"] == pytest.approx(50 / 70)
    assert result["recall"] == pytest.approx(1.0)
    mask = np.ones((10, 10), bool)
    mask[:, 5:] = False                          # only the room's columns count
    assert segmentation_metrics(gt, pred, mask)["iou"] == pytest.approx(1.0)


def test_no_segment_at_all_scores_zero():
    result = segmentation_metrics(halves(), np.zeros((10, 10), np.int32))
    assert (result["iou"], result["msiou"], result["segments"], result["gt_rooms"]) == (0.0, 0.0, 0, 2)


def test_bad_pairs_are_errors():
    with pytest.raises(SelrosError, match="same size"):
        segmentation_metrics(halves(), np.ones((10, 11), np.int32))
    with pytest.raises(SelrosError, match="no rooms"):
        segmentation_metrics(np.zeros((10, 10), np.int32), np.ones((10, 10), np.int32))


def test_semantic_accuracy_normalises_labels_and_judges_each_segment():
    gt = halves()
    pred = np.zeros((10, 12), np.int32)
    gt = np.pad(gt, ((0, 0), (0, 2)))            # columns 10-11: no room
    pred[:, 0:3] = 1                             # in room 1 (Kitchen)
    pred[:, 3:5] = 5                             # in room 1, no label
    pred[:, 5:8] = 2                             # in room 2 (LivingRoom)
    pred[:5, 8:10] = 3                           # in room 2
    pred[5:, 8:10] = 6                           # in room 2
    pred[:, 10:] = 4                             # outside every room: not judged
    labels = {1: "kitchen", 2: "Living room", 3: "LivingRoom2", 6: "Hallway3", 4: "Bedroom1"}
    result = semantic_accuracy(gt, {1: "Kitchen", 2: "LivingRoom"}, pred, labels)
    assert result["judged"] == 5 and result["correct"] == 3
    assert result["accuracy"] == pytest.approx(3 / 5)
    assert result["per_segment"][2] == {"predicted": "LivingRoom", "true": "LivingRoom", "correct": True}
    assert result["per_segment"][6]["predicted"] == "Hallway" and not result["per_segment"][6]["correct"]
    assert result["per_segment"][5]["predicted"] is None and 4 not in result["per_segment"]


def test_dataset_means_pool_accuracy_over_segments():
    def home(iou, correct, judged):
        return {"iou": iou, "msiou": iou / 2, "precision": 1.0, "recall": 1.0, "input_iou": iou,
                "input_msiou": iou / 2, "segments": judged, "rooms": judged, "gt_rooms": 2,
                "accuracy_counts": [correct, judged], "accuracy_improved_counts": [correct, judged]}

    mean = mean_scores({"a": home(0.9, 9, 10), "b": home(0.5, 0, 2), "c": home(0.4, 0, 0)})
    assert mean["iou"] == pytest.approx((0.9 + 0.5 + 0.4) / 3)
    assert mean["msiou"] == pytest.approx((0.45 + 0.25 + 0.2) / 3)
    assert mean["accuracy"] == pytest.approx(9 / 12)     # not (0.9 + 0.0) / 2
    assert mean["accuracy_counts"] == [9, 12] and mean["homes"] == 3
    assert mean_scores({"c": home(0.4, 0, 0)})["accuracy"] is None


@pytest.mark.parametrize("gt, pred, mask, message", [
    ([[1, 1], [2, 2]], np.ones((2, 2), np.int32), None, r"the ground truth must be a 2-D integer label array .* got list"),
    (np.ones((2, 2), np.int32), np.ones((2, 2)), None, r"the prediction must be .* got a 2-D array of float64"),
    (np.ones((2, 2), np.int32), np.ones((2, 2), np.int32), np.ones((1, 2), bool),
     r"the evaluation mask must be a bool array of the labels' shape \(2, 2\), got an array of bool of shape \(1, 2\)"),
    (np.ones((2, 2), np.int32), np.ones((2, 2), np.int32), np.ones((2, 2), np.int64),
     r"mask must be a bool array .* got an array of int64"),
    (-np.ones((2, 2), np.int32), np.ones((2, 2), np.int32), None, r"the ground truth has negative ids \(smallest -1\)"),
])
def test_metrics_of_arrays_that_are_not_label_images_are_one_clear_error(gt, pred, mask, message):
    with pytest.raises(SelrosError, match=message):
        segmentation_metrics(gt, pred, mask=mask)
