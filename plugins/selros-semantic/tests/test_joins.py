import json

import numpy as np
import pytest

from selros_core import SelrosError, SemanticInfo, Transcript
from selros_core.interpret import interpret_rooms
from selros_core.merge import AdjacencyMerger
from selros_core.pipeline import Pipeline
from selros_core.recipe import Recipe
from selros_semantic.fit_joins import PACKAGED_PATH, corpus_homes, fit_logistic, pair_scores, training_rows
from selros_semantic.joins import FEATURES, load_join_model
from selros_semantic.labeler import HierarchicalLabeler
from selros_semantic.offline import OfflineReasoner

RELEASE_BACKEND = {"area_scale_power": 0.5, "own_labels_per_room": 14}


def _generated(count, start):
    """Simulator homes of the release-like corpus (no data files needed) as the semantic stage sees them."""
    recipe = Recipe.model_validate({"name": "joins-test", "segmenter": None, "detector": None,
                                    "interpreter": {"name": "room-info"},
                                    "labeler": {"name": "hierarchical", "params": {"mode": "selros"}},
                                    "backend": {"name": "offline", "params": RELEASE_BACKEND},
                                    "merger": {"name": "adjacency"}})
    pipeline = Pipeline.from_recipe(recipe)
    return corpus_homes(count, "", pipeline, start=start), pipeline.backend


def test_a_model_fitted_on_a_few_generated_homes_separates_one_room_pairs_on_other_homes():
    train, backend = _generated(16, 0)
    test, _ = _generated(8, 100)
    x, y, _ = training_rows(train, backend)
    model = fit_logistic(x, y)
    held_out = pair_scores(model, *training_rows(test, backend)[:2])
    assert held_out["pairs"] > 20 and 0.2 < held_out["one_room_share"] < 0.8
    assert held_out["auc"] > 0.7
    again = fit_logistic(x, y)
    assert np.array_equal(again.weights, model.weights) and again.bias == model.bias


def _rooms_touching_at_a_corner():
    """Two 4 x 3.5 m rooms at 0.05 m/px that touch only where two corners meet, and a third room beside each."""
    labels = np.zeros((160, 180), np.int32)
    labels[0:70, 0:80] = 1
    labels[70:140, 80:160] = 2
    labels[70:140, 0:78] = 3
    return labels


def _a_room_and_its_piece():
    """A 4 x 3.5 m room and its 2 x 3.5 m piece across their whole 3.5 m border (0.05 m/px); three rooms behind
    doors."""
    labels = np.zeros((144, 240), np.int32)
    labels[0:70, 0:80] = 1
    labels[0:70, 80:120] = 2
    labels[0:70, 122:240] = 3
    labels[30:50, 120:122] = 3
    labels[72:144, 0:120] = 4
    labels[70:72, 40:60] = 4
    labels[72:144, 122:240] = 5
    labels[70:72, 160:180] = 5
    return labels


def _joined(labels, semantic, merger):
    rooms = interpret_rooms(labels, 0.05)
    _, mapping = merger.merge(labels, semantic, rooms)
    return mapping, rooms


def test_the_merger_with_the_model_does_not_join_rooms_touching_at_a_corner():
    weights = json.loads(PACKAGED_PATH.read_text(encoding="utf-8"))["merger_join_weights"]
    merger = AdjacencyMerger(AdjacencyMerger.Params(evidence="model", join_weights=weights))
    corner, rooms = _joined(_rooms_touching_at_a_corner(),
                            SemanticInfo(labels={1: "Bedroom1", 2: "Bedroom1", 3: "Kitchen1"}), merger)
    assert [b.kind for b in rooms[1].boundaries if b.neighbour == 2] == ["corner"]
    assert corner[1] != corner[2]
    pieces, rooms = _joined(_a_room_and_its_piece(), SemanticInfo(
        labels={1: "LivingRoom1", 2: "LivingRoom1", 3: "LivingRoom1", 4: "LivingRoom1", 5: "Bedroom1"}), merger)
    assert [b.kind for b in rooms[1].boundaries if b.neighbour == 4] == ["passage"]
    assert pieces[1] == pieces[2] and len({pieces[1], pieces[3], pieces[4]}) == 3


def test_the_merger_model_needs_weights_and_knows_its_features():
    with pytest.raises(ValueError, match="needs join_weights"):
        AdjacencyMerger.Params(evidence="model")
    with pytest.raises(ValueError, match="unknown features"):
        AdjacencyMerger.Params(evidence="model", join_weights={"object_overlap": 1.0})


def _labels(segments, **params):
    backend = OfflineReasoner(OfflineReasoner.Params(**(RELEASE_BACKEND | params)))
    return HierarchicalLabeler(HierarchicalLabeler.Params(mode="selros")).label(segments, backend, Transcript()).labels


def test_the_reasoner_groups_with_the_model(segment, home):
    labels = _labels(home, joins="model", join_weight=2.0)
    assert labels[2] == labels[3] and labels[2].startswith("Bedroom")
    assert len({labels[1], labels[2], labels[4]}) == 3
    apart = [segment(1, ["bed", "pillow", "dresser"], area_m2=12.0, neighbours=[(2, "passage", 0.9)]),
             segment(2, ["toilet", "bathtub", "towel"], area_m2=6.0, neighbours=[(1, "passage", 0.9)])]
    assert _labels(apart, joins="model", join_weight=2.0) == {1: "Bedroom1", 2: "Bathroom1"}


def test_the_packaged_model_has_this_version_s_features_and_a_bad_file_is_one_clear_error(tmp_path):
    assert load_join_model().features == FEATURES
    bad = tmp_path / "joins.json"
    bad.write_text(json.dumps({"features": ["border_share"], "mean": [0], "scale": [1], "weights": [1], "bias": 0}))
    with pytest.raises(SelrosError, match="refit it"):
        OfflineReasoner(OfflineReasoner.Params(joins="model", join_model=str(bad)))
    with pytest.raises(SelrosError, match="does not exist"):
        OfflineReasoner(OfflineReasoner.Params(joins="model", join_model=str(tmp_path / "none.json")))
