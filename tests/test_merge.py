import numpy as np

from selros_core import SemanticInfo
from selros_core.interpret import interpret_rooms
from selros_core.merge import AdjacencyMerger, merge_segments


def _strip():
    labels = np.zeros((10, 40), np.int32)
    for seg in range(4):
        labels[:, seg * 10:(seg + 1) * 10] = seg + 1
    return labels


def test_same_label_chain_merges_and_mapping_is_kept():
    labels = _strip()
    adjacency = {1: [2], 2: [1, 3], 3: [2, 4], 4: [3]}
    merged, mapping = merge_segments(labels, {1: "Bedroom1", 2: "Bedroom1", 3: "Bedroom1", 4: "Kitchen1"}, adjacency)
    assert mapping == {1: 1, 2: 1, 3: 1, 4: 2}
    assert set(np.unique(merged)) == {1, 2}
    assert (merged[:, :30] == 1).all() and (merged[:, 30:] == 2).all()


def test_same_label_without_adjacency_stays_apart():
    labels = _strip()
    adjacency = {1: [2], 2: [1, 3], 3: [2, 4], 4: [3]}
    merged, mapping = merge_segments(labels, {1: "Bedroom1", 2: "Kitchen1", 3: "Bedroom1", 4: "Kitchen1"}, adjacency)
    assert len(set(mapping.values())) == 4
    assert np.array_equal(merged, labels)


def test_merger_plugin_uses_interpreted_adjacency_and_keeps_background():
    labels = _strip()
    labels[:, 38:] = 0
    rooms = interpret_rooms(labels, 0.05)
    merged, mapping = AdjacencyMerger().merge(
        labels, SemanticInfo(labels={1: "LivingRoom1", 2: "LivingRoom1", 3: "Bathroom1", 4: "Bathroom1"}), rooms)
    assert mapping == {1: 1, 2: 1, 3: 2, 4: 2}
    assert (merged[:, 38:] == 0).all()
