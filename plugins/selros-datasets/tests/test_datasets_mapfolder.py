"""The map-folder reader on a folder of tiny map / ground-truth pairs written by the tests."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from selros_core import SelrosError, default_registry
from selros_core.mapio import rooms_from_white
from selros_datasets.mapfolder import map_folder_home_ids, read_map_folder_home


def write_pair(root: Path, name: str, furnished: bool = False) -> None:
    grey = np.zeros((40, 80), np.uint8)
    grey[5:35, 5:75] = 254          # free
    grey[5:35, 38:42] = 0           # wall with a door
    grey[15:25, 38:42] = 254
    grey[30:35, 60:75] = 205        # unknown grey: not free
    gt = np.zeros_like(grey)
    gt[5:35, 5:39] = 255
    gt[5:35, 41:75] = 255
    gt[2, 2] = 255                  # a one-pixel speck: drawing noise
    cv2.imwrite(str(root / f"{name}.png"), grey)
    cv2.imwrite(str(root / f"{name}_gt_segmentation.png"), gt)
    if furnished:
        furniture = grey.copy()
        furniture[10:20, 10:20] = 0
        cv2.imwrite(str(root / f"{name}_furnitures.png"), cv2.cvtColor(furniture, cv2.COLOR_GRAY2BGR))


def test_ids_for_plain_furnished_or_both(tmp_path):
    write_pair(tmp_path, "office", furnished=True)
    write_pair(tmp_path, "lab")
    (tmp_path / "notes.png").write_bytes(b"")  # no ground truth beside it: not a map
    assert map_folder_home_ids(tmp_path) == ["lab", "office"]
    assert map_folder_home_ids(tmp_path, "furnished") == ["office_furnitures"]
    assert map_folder_home_ids(tmp_path, "both") == ["lab", "office", "office_furnitures"]


def test_free_space_and_ground_truth_rooms(tmp_path):
    write_pair(tmp_path, "office", furnished=True)
    scene = read_map_folder_home(tmp_path, "office")
    assert scene.map.resolution == 0.05
    assert scene.map.free.sum() == 30 * 70 - 30 * 4 + 10 * 4 - 5 * 15
    labels = scene.ground_truth.labels
    assert sorted(np.unique(labels).tolist()) == [0, 1, 2]
    assert labels[2, 2] == 0 and labels[10, 10] != labels[10, 50]
    assert (labels > 0).sum() == 30 * 34 + 30 * 34
    assert scene.ground_truth.types == {}
    furnished = read_map_folder_home(tmp_path, "office_furnitures")
    assert furnished.map.free.sum() == scene.map.free.sum() - 100
    assert np.array_equal(furnished.ground_truth.labels, labels)


def test_rooms_split_only_by_the_lines_and_small_regions_dropped():
    grey = np.zeros((10, 10), np.uint8)
    grey[1:9, 1:4] = 255
    grey[1:9, 5:9] = 255
    grey[4, 4] = 255                # a 1-px bridge joins the two rooms 4-connected
    grey[0, 9] = 255
    labels = rooms_from_white(grey, min_pixels=2)
    assert labels.max() == 1 and labels[0, 9] == 0
    grey[4, 4] = 0
    labels = rooms_from_white(grey, min_pixels=2)
    assert labels.max() == 2 and labels[2, 2] != labels[2, 6]


def test_bad_folders_and_pairs(tmp_path):
    with pytest.raises(SelrosError, match="does not exist"):
        map_folder_home_ids(tmp_path / "nowhere")
    with pytest.raises(SelrosError, match="holds no map with ground truth"):
        map_folder_home_ids(tmp_path)
    write_pair(tmp_path, "office")
    cv2.imwrite(str(tmp_path / "office_gt_segmentation.png"), np.zeros((20, 20), np.uint8))
    with pytest.raises(SelrosError, match="same size"):
        read_map_folder_home(tmp_path, "office")
    with pytest.raises(SelrosError, match="its maps are office"):
        read_map_folder_home(tmp_path, "lab")
    (tmp_path / "office.png").write_bytes(b"garbage")
    with pytest.raises(SelrosError, match="not a readable image"):
        read_map_folder_home(tmp_path, "office")


def test_empty_ground_truth_is_reported_in_skipped(tmp_path):
    write_pair(tmp_path, "office")
    cv2.imwrite(str(tmp_path / "office_gt_segmentation.png"), np.zeros((40, 80), np.uint8))
    scene = read_map_folder_home(tmp_path, "office")
    assert scene.ground_truth is None and "has no room" in scene.skipped[0]


def test_registered_with_params(tmp_path):
    write_pair(tmp_path, "office", furnished=True)
    reader = default_registry().create("dataset", "map-folder", {"maps": "furnished", "resolution": 0.1})
    assert reader.home_ids(str(tmp_path)) == ["office_furnitures"]
    assert reader.load(str(tmp_path), "office_furnitures").map.resolution == 0.1
    with pytest.raises(SelrosError, match="dataset.params.maps: Input should be 'plain', 'furnished' or 'both'"):
        default_registry().create("dataset", "map-folder", {"maps": "all"})
