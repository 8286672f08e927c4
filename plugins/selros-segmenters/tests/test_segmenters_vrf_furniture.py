"""VRF on reachable-position maps with furniture: the learned merge joins pieces that furniture split apart."""

import json

import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.metrics import segmentation_metrics
from selros_core.types import OccupancyMap

from selros_segmenters.vrf import VRFSegmenter, load_model, vrf_doorways
from selros_segmenters.vrf_features import PAIR_FEATURE_NAMES, pair_features
from selros_segmenters.vrf_model import VRFModel
from selros_segmenters.vrf_train import generate_office, merge_examples, train, train_merge

pytest.importorskip("selros_environments")
from selros_environments.reachable import ReachableGrid  # noqa: E402
from selros_environments.simulator import generate_home  # noqa: E402

# Seeds the training (7000-7099, 8000-8099) and the benchmark (9000-9019) do not use.
SEEDS = range(300, 308)


@pytest.fixture(scope="module")
def furnished_and_empty():
    """(furnished, empty) reachable-position maps of the same homes: free space, rooms, resolution."""
    homes = []
    for seed in SEEDS:
        pair = []
        for furnished in (True, False):
            scene = generate_home(seed, reachable=ReachableGrid(), furniture_in_map=furnished)
            free = scene.map.free
            pair.append((free, np.where(free, scene.ground_truth.labels, 0), scene.map.resolution))
        homes.append(pair)
    return homes


def scores(homes, params):
    """Mean IoU and segments per room of ``homes`` under vrf ``params``."""
    segmenter = VRFSegmenter(VRFSegmenter.Params(**params))
    ious, segments, rooms = [], 0, 0
    for free, truth, resolution in homes:
        labels = segmenter.segment(OccupancyMap.from_free(free, resolution))
        metrics = segmentation_metrics(truth, labels, mask=free)
        ious.append(metrics["iou"])
        segments += metrics["segments"]
        rooms += metrics["gt_rooms"]
    return float(np.mean(ious)), segments / rooms


def test_furnished_homes_get_about_as_many_segments_per_room_as_the_same_homes_empty(furnished_and_empty):
    furnished = [pair[0] for pair in furnished_and_empty]
    empty = [pair[1] for pair in furnished_and_empty]
    shipped = VRFSegmenter.Params().merge_score_threshold
    assert shipped is not None  # the learned merge is on by default
    iou_furnished, per_room_furnished = scores(furnished, {})
    iou_empty, per_room_empty = scores(empty, {})
    _, per_room_rules_only = scores(furnished, {"merge_score_threshold": None})
    assert per_room_furnished <= per_room_empty + 0.2
    assert per_room_furnished < per_room_rules_only  # furniture splits are what the learned merge joins
    assert iou_furnished >= iou_empty - 0.15


def test_pair_features_see_two_passages_around_an_obstacle():
    labels = np.zeros((40, 60), dtype=np.int32)
    labels[5:35, 5:30] = 1
    labels[5:35, 30:55] = 2
    labels[15:25, 28:32] = 0  # an obstacle on the border: two passages, above and below it
    clearance = np.ones(labels.shape)
    pairs, features = pair_features(labels, clearance, np.zeros(labels.shape, np.float32), 0.05)
    assert pairs == [(1, 2)]
    named = dict(zip(PAIR_FEATURE_NAMES, features[0]))
    assert named["border_parts"] == 2
    assert named["border_m"] == pytest.approx(20 * 0.05)
    assert named["log_area_small"] == pytest.approx(np.log10((30 * 25 - 20) * 0.05 ** 2), abs=0.01)


def test_merge_training_learns_same_room_pairs_and_round_trips(tmp_path):
    maps = [generate_office(seed, furnished=True) for seed in (11, 12)]
    model = train(maps, rounds=5, seed=1)
    features, same = merge_examples(maps[0], model, np.random.default_rng(0))
    assert features.shape == (same.size, len(PAIR_FEATURE_NAMES))
    train_merge(maps, model, rounds=10, seed=1)
    assert model.merge_stumps and model.merge_feature_names == list(PAIR_FEATURE_NAMES)
    path = tmp_path / "weights.json"
    model.save(path)
    loaded = VRFModel.load(path)
    assert np.allclose(loaded.merge_scores(features), model.merge_scores(features))


def test_a_merge_threshold_needs_weights_with_a_merge_model(tmp_path):
    data = load_model().to_json()
    data.pop("merge_stumps")
    data.pop("merge_feature_names")
    old = tmp_path / "old.json"
    old.write_text(json.dumps(data))
    free = np.zeros((60, 60), dtype=bool)
    free[5:55, 5:55] = True
    with pytest.raises(SelrosError, match="no merge model"):
        VRFSegmenter(VRFSegmenter.Params(weights=str(old))).segment(OccupancyMap.from_free(free, 0.05))
    labels = VRFSegmenter(VRFSegmenter.Params(weights=str(old), merge_score_threshold=None)).segment(
        OccupancyMap.from_free(free, 0.05))
    assert labels.max() >= 1
    assert vrf_doorways(free, 0.05).model.merge_stumps  # the shipped weights have one
