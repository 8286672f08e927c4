import numpy as np
import pytest
from selros_core import SelrosError, default_registry
from selros_datasets.release_like import home_kind, release_like_home_ids


def test_ids_count_and_kinds():
    assert release_like_home_ids("4") == ["02m-00000", "02m-00001", "025m-00002", "02m-00003"]
    assert release_like_home_ids("2", "025m") == ["025m-00000", "025m-00001"]
    assert [home_kind("mixed", i) for i in range(6)].count("025m") == 2
    for bad in ("0", "many", "2.5", "-3"):
        with pytest.raises(SelrosError, match="release-like:COUNT"):
            release_like_home_ids(bad)


def test_reader_gives_release_like_homes():
    reader = default_registry().create("dataset", "release-like", {"seed": 5, "resolution": 0.05})
    ids = reader.home_ids("3")
    scene = reader.load("3", ids[2])
    assert scene.id == "025m-00002"
    segments = set(np.unique(scene.segmentation).tolist()) - {0}
    assert segments and set(scene.objects) == segments
    assert all(labels == sorted(set(labels)) for labels in scene.objects.values())
    assert scene.ground_truth.types and scene.meta["corpus"]["seed"] == 5
    again = reader.load("3", ids[2])
    assert again.objects == scene.objects and np.array_equal(again.segmentation, scene.segmentation)
    with pytest.raises(SelrosError, match="not one of release-like:3"):
        reader.load("3", "02m-00009")
    quiet = default_registry().create("dataset", "release-like", {
        "seed": 5, "resolution": 0.05, "overrides": {"own_rate": 0, "neighbour_rate": 0, "far_rate": 0,
                                                     "home_wide_labels": 0, "fixtures": 0, "hallucinations": 0}})
    assert all(labels == [] for labels in quiet.load("3", ids[2]).objects.values())
    with pytest.raises(SelrosError, match="dataset.params.kind: Input should be 'mixed', '02m' or '025m'"):
        default_registry().create("dataset", "release-like", {"kind": "1m"})
