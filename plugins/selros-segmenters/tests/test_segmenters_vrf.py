"""The VRF segmenter: features, model, training, shipped weights, segmentation."""

import json

import numpy as np
import pytest
from selros_core.errors import SelrosError
from selros_core.metrics import segmentation_metrics
from selros_core.registry import default_registry
from selros_core.types import FREE, UNKNOWN, OccupancyMap

from segmenter_maps import corridor_with_rooms
from selros_segmenters.vrf import VRFSegmenter, build_vrf_graph, load_model, segment_vrf, shipped_weights_path
from selros_segmenters.vrf_features import FEATURE_NAMES, bridge_nodes, VoronoiGraph
from selros_segmenters.vrf_model import DOORWAY, LABELS, ROOM, VRFModel, loopy_belief_propagation
from selros_segmenters.skeleton import working_factor
from selros_segmenters.vrf_train import generate_office, main, map_examples, train


def iou(rooms: np.ndarray, labels: np.ndarray) -> float:
    return segmentation_metrics(rooms, labels, mask=rooms > 0)["iou"]


@pytest.fixture(scope="module")
def tiny_training_set():
    return [generate_office(seed, furnished=seed % 2 == 1) for seed in (1, 2, 3)]


def test_shipped_weights_load_and_match_the_features():
    assert shipped_weights_path().is_file()
    model = load_model()
    assert model.feature_names == list(FEATURE_NAMES)
    assert len(model.stumps) == len(LABELS) and all(model.stumps)
    assert "command" in model.meta and "vrf_train" in model.meta["command"]


@pytest.mark.parametrize("resolution", [0.05, 0.02])
def test_corridor_and_three_rooms_are_split_at_the_doors(resolution):
    cells, rooms = corridor_with_rooms(resolution)
    labels = segment_vrf(cells == FREE, resolution)
    assert iou(rooms, labels) >= 0.85
    assert ((labels > 0) == (cells == FREE)).all()
    # No segment spills through a door: each room's pixels are mostly one segment of its own.
    for room in (2, 3, 4):
        values, counts = np.unique(labels[rooms == room], return_counts=True)
        main = values[np.argmax(counts)]
        assert counts.max() >= 0.8 * counts.sum()
        assert (labels[rooms == 1] == main).mean() < 0.05


def test_doorway_marginals_are_high_at_doors_and_low_in_rooms():
    cells, rooms = corridor_with_rooms(0.05)
    vrf = build_vrf_graph(cells == FREE, 0.05)
    marginals = load_model().marginals(vrf.features, vrf.nodes.edges)
    rows = vrf.nodes.rows * 0.05
    in_doors = (rows > 2.1) & (rows < 2.5)
    deep_in_rooms = rows > 3.5
    assert in_doors.any() and deep_in_rooms.any()
    assert marginals[in_doors, DOORWAY].max() > 0.5
    assert marginals[in_doors, DOORWAY].max() > 3 * np.median(marginals[deep_in_rooms, DOORWAY])


def test_training_is_deterministic_and_learns_doorways(tiny_training_set):
    first = train(tiny_training_set, rounds=8, seed=3)
    second = train(tiny_training_set, rounds=8, seed=3)
    assert json.dumps(first.to_json()) == json.dumps(second.to_json())
    features, labels, edges = map_examples(tiny_training_set[0])
    boosted = first.boosted(features)
    doorway, room = labels == DOORWAY, labels == ROOM
    assert doorway.any() and room.any()
    assert boosted[doorway, DOORWAY].mean() > boosted[room, DOORWAY].mean()


def test_saved_weights_round_trip_and_drive_the_plugin(tmp_path, tiny_training_set):
    model = train(tiny_training_set, rounds=5, seed=0)
    path = tmp_path / "weights.json"
    model.save(path)
    loaded = VRFModel.load(path)
    features, _, edges = map_examples(tiny_training_set[1])
    assert np.allclose(loaded.marginals(features, edges), model.marginals(features, edges))
    # weights of train() alone have no merge model: the learned merge is switched off
    segmenter = default_registry().create("segmenter", "vrf", {"weights": str(path), "doorway_threshold": 0.3,
                                                               "merge_score_threshold": None})
    cells, _ = corridor_with_rooms(0.05)
    labels = segmenter.segment(OccupancyMap(cells=cells, resolution=0.05))
    assert ((labels > 0) == (cells == FREE)).all()


def test_bad_weights_files_get_clear_errors(tmp_path):
    with pytest.raises(SelrosError, match="does not exist"):
        VRFSegmenter(VRFSegmenter.Params(weights=str(tmp_path / "missing.json")))
    with pytest.raises(SelrosError, match=r"VRF weights file .* is a directory; give the path of a JSON file"):
        VRFSegmenter(VRFSegmenter.Params(weights=str(tmp_path)))
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    with pytest.raises(SelrosError, match="not valid JSON"):
        load_model(broken)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"format": "something else"}))
    with pytest.raises(SelrosError, match="not a VRF weights file"):
        load_model(other)
    data = load_model().to_json()
    data["feature_names"] = data["feature_names"][:-1]
    stale = tmp_path / "stale.json"
    stale.write_text(json.dumps(data))
    with pytest.raises(SelrosError, match="retrain"):
        load_model(stale)


def test_loopy_bp_is_exact_on_a_tree_and_agrees_with_its_node_potentials_without_edges():
    node_log = np.log(np.array([[0.7, 0.2, 0.1], [0.1, 0.1, 0.8], [0.3, 0.3, 0.4]]))
    pair = np.array([[1.0, 0.0, -1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])
    edges = np.array([[0, 1], [1, 2]])
    marginals = loopy_belief_propagation(node_log, edges, pair, iterations=50, damping=0.0)
    # Brute force over the 27 joint labellings of the chain 0 - 1 - 2.
    joint = np.zeros((3, 3, 3))
    for a in range(3):
        for b in range(3):
            for c in range(3):
                joint[a, b, c] = np.exp(node_log[0, a] + node_log[1, b] + node_log[2, c] + pair[a, b] + pair[b, c])
    joint /= joint.sum()
    exact = np.stack([joint.sum(axis=(1, 2)), joint.sum(axis=(0, 2)), joint.sum(axis=(0, 1))])
    assert np.allclose(marginals, exact, atol=1e-6)
    alone = loopy_belief_propagation(node_log, np.empty((0, 2), np.int64), pair)
    assert np.allclose(alone, np.exp(node_log))


def test_bridges_are_found_outside_cycles():
    # A triangle 0-1-2 with a tail 2-3-4.
    nodes = VoronoiGraph(rows=np.zeros(5, np.int64), cols=np.arange(5), is_junction=np.zeros(5, bool),
                         edges=np.array([[0, 1], [1, 2], [0, 2], [2, 3], [3, 4]]))
    assert bridge_nodes(nodes).tolist() == [0.0, 0.0, 1.0, 1.0, 1.0]


def test_unknown_is_not_free_and_bad_input_gets_a_clear_error():
    cells, _ = corridor_with_rooms(0.05)
    cells[:, :40] = np.where(cells[:, :40] == FREE, UNKNOWN, cells[:, :40])
    segmenter = default_registry().create("segmenter", "vrf", {})
    labels = segmenter.segment(OccupancyMap(cells=cells, resolution=0.05))
    assert not labels[cells == UNKNOWN].any() and (labels[cells == FREE] > 0).all()
    with pytest.raises(SelrosError, match="no free space"):
        segmenter.segment(OccupancyMap(cells=np.full((40, 40), UNKNOWN, np.uint8), resolution=0.05))
    with pytest.raises(SelrosError, match="less than one pixel"):
        segmenter.segment(OccupancyMap(cells=cells, resolution=1.5))
    huge = OccupancyMap.model_construct(cells=np.broadcast_to(np.uint8(FREE), (10_001, 10_001)), resolution=0.05)
    with pytest.raises(SelrosError, match="10000x10000"):
        segmenter.segment(huge)


def test_training_command_writes_weights_the_segmenter_accepts(tmp_path, capsys):
    out = tmp_path / "cli.json"
    main(["--out", str(out), "--offices", "3", "--homes", "0", "--rounds", "3", "--seed", "2"])
    assert "trained on 3 maps" in capsys.readouterr().out
    model = load_model(out)
    assert "--offices 3 --homes 0 --rounds 3 --seed 2 " in model.meta["command"]
    cells, _ = corridor_with_rooms(0.05)
    VRFSegmenter(VRFSegmenter.Params(weights=str(out))).segment(OccupancyMap(cells=cells, resolution=0.05))


def test_working_grid_follows_the_resolution_and_stays_small_on_huge_maps():
    assert working_factor(0.05, 0.05) == 1
    assert working_factor(0.02, 0.05) == 2
    assert working_factor(0.1, 0.05) == 1
    assert working_factor(0.05, 0.05, (10_000, 10_000)) == 5


def test_plain_function_rejects_masks_without_free_space_or_pixels():
    with pytest.raises(SelrosError, match="no free space"):
        segment_vrf(np.zeros((30, 30), dtype=bool), 0.05)
    with pytest.raises(SelrosError, match="empty"):
        segment_vrf(np.zeros((30, 0), dtype=bool), 0.05)


def test_one_graph_serves_every_set_of_cut_parameters():
    cells, _ = corridor_with_rooms(0.05)
    occupancy = OccupancyMap(cells=cells, resolution=0.05)
    doorways = VRFSegmenter().doorways(occupancy)
    for params in ({}, {"doorway_threshold": 0.6, "min_room_area_m2": 2.0}, {"min_cut_spacing_m": 0.35}):
        segmenter = VRFSegmenter(VRFSegmenter.Params(**params))
        assert (segmenter.cut(doorways) == segmenter.segment(occupancy)).all()
