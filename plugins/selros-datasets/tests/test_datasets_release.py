"""The selros-release reader on a tiny release directory written by the tests."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from selros_core import SelrosError, default_registry
from selros_core.interpret import interpret_rooms
from selros_core.metrics import segmentation_metrics
from selros_datasets.release import (map_size_matches, parse_centres, parse_object_list, read_release_home,
                                     release_home_ids)

RED = (0, 0, 200)          # BGR
GREEN = (0, 180, 0)
ABSENT = (10, 20, 30)      # listed in the centres file but not drawn
BLUE_DOT = (255, 0, 0)
WHITE = (255, 255, 255)
GT_A = (211, 24, 147)      # BGR of ground-truth rooms
GT_B = (24, 211, 52)

OBJECT_LIST = """Entire Map's size is (1.2, 0.8)
Room 001 - Area: 50.0 % in entire map, Approximate length and width: (0.6, 0.4), Adjacent to: Room 002, Observed Object = {bed, pillow}
Room 002 - Area: 50.0 % in entire map, Approximate length and width: (0.6, 0.4), Adjacent to: Room 001, Observed Object = {sink, toilet
"""


def write_release(root: Path, home: str = "01", gt_size: tuple[int, int] = (40, 60)) -> Path:
    """A 40x60 home: red segment on the left, green on the right, white strip, blue dot, black border."""
    (root / "vrf").mkdir(parents=True, exist_ok=True)
    for sub in ("object_information", "ground_truth", "selros"):
        (root / sub).mkdir(exist_ok=True)
    vrf = np.zeros((40, 60, 3), np.uint8)
    vrf[5:35, 5:30] = RED
    vrf[5:35, 30:55] = GREEN
    vrf[5:35, 52:55] = WHITE
    vrf[19:21, 14:16] = BLUE_DOT
    cv2.imwrite(str(root / "vrf" / f"{home}_segmented.png"), vrf)
    (root / "vrf" / f"{home}_bgr_centers.txt").write_text(
        "Room #1, center [0.3, 0.4], color [B: 0, G: 180, R: 0]\n"
        "Room #2, center [0.9, 0.4], color [B: 10, G: 20, R: 30]\n"
        "Room #3, center [0.2, 0.4], color [B: 0, G: 0, R: 200]\n")
    (root / "object_information" / f"{home}_segmented_with_object_list.txt").write_text(OBJECT_LIST)
    gt = np.zeros((*gt_size, 3), np.uint8)
    gt[5:35, 5:25] = GT_A
    gt[5:35, 25:55] = GT_B
    gt[5, 25:29] = (200, 100, 100)  # an anti-aliased edge colour: 4 pixels, noise
    cv2.imwrite(str(root / "ground_truth" / f"{home}_ground_truth.png"), gt)
    output = vrf.copy()
    output[5:35, 30:52] = RED       # the authors' SeLRoS merged both segments
    cv2.imwrite(str(root / "selros" / f"{home}_output.png"), output)
    types = {home: [{"rgb": [147, 24, 211], "type": "Bedroom"}, {"rgb": [52, 211, 24], "type": "Bathroom"}]}
    (root / "room_types.json").write_text(json.dumps(types))
    return root


def test_home_ids_come_from_the_vrf_images(tmp_path):
    write_release(tmp_path, "02")
    write_release(tmp_path, "01")
    assert release_home_ids(tmp_path) == ["01", "02"]


def test_segments_are_numbered_as_the_object_list_rooms(tmp_path):
    scene = read_release_home(write_release(tmp_path), "01")
    # GREEN is the 1st centre colour in the image, ABSENT does not occur, RED is the 2nd.
    assert scene.segmentation[10, 40] == 1
    assert scene.segmentation[10, 10] == 2
    assert scene.objects == {1: ["bed", "pillow"], 2: ["sink", "toilet"]}
    assert scene.meta["centres"] == {1: [0.3, 0.4], 2: [0.2, 0.4]}
    assert scene.meta["selros_output"].endswith("01_output.png")


def test_dots_are_filled_white_is_free_but_unsegmented(tmp_path):
    scene = read_release_home(write_release(tmp_path), "01")
    assert (scene.segmentation[19:21, 14:16] == 2).all()
    assert (scene.segmentation[5:35, 52:55] == 0).all()
    assert scene.map.free[5:35, 5:55].all()
    assert not scene.map.free[:5].any() and scene.map.free.sum() == 30 * 50
    assert scene.map.resolution == 0.02
    unfilled = read_release_home(tmp_path, "01", fill_centre_dots=False)
    assert (unfilled.segmentation[19:21, 14:16] == 0).all()


def test_ground_truth_drops_edge_noise_and_gets_types(tmp_path):
    scene = read_release_home(write_release(tmp_path), "01")
    gt = scene.ground_truth
    assert sorted(np.unique(gt.labels).tolist()) == [0, 1, 2]
    assert gt.labels[5, 26] == 0  # the 4 noise pixels
    assert gt.types[gt.labels[10, 10]] == "Bedroom" and gt.types[gt.labels[10, 40]] == "Bathroom"
    assert scene.skipped == []
    # red (30x25 px) holds GT_A (30x20): 600/750; green (30x22) lies in GT_B (30x30 less 4 noise px): 660/896
    result = segmentation_metrics(gt.labels, scene.segmentation)
    assert result["iou"] == pytest.approx((600 / 750 + 660 / 896) / 2)


def test_given_segmentation_can_be_the_authors_output_or_none(tmp_path):
    write_release(tmp_path)
    output = read_release_home(tmp_path, "01", segmentation="selros-output")
    assert sorted(np.unique(output.segmentation).tolist()) == [0, 1]
    assert (output.segmentation[19:21, 14:16] == 1).all() and (output.segmentation[5:35, 52:55] == 0).all()
    assert output.objects is None
    bare = read_release_home(tmp_path, "01", segmentation="none")
    assert bare.segmentation is None and bare.objects is None
    assert np.array_equal(bare.map.cells, output.map.cells) and bare.ground_truth is not None


def test_missing_room_types_is_reported_not_fatal(tmp_path):
    write_release(tmp_path)
    (tmp_path / "room_types.json").unlink()
    scene = read_release_home(tmp_path, "01")
    assert scene.ground_truth.types == {}
    assert any("room_types.json" in reason for reason in scene.skipped)


def test_object_list_quirks(tmp_path):
    path = tmp_path / "list.txt"
    path.write_text("Entire Map's size is (9.1, 9.1)\n"
                    "Room 001 - Area: 100.0 % in entire map, Approximate length and width: (9.08, 9.06), "
                    "Adjacent to: No adjacent rooms, Observed Object = {coffee_table, speaker_(stero_equipment), table\n"
                    "Room 002 - Area: 3.1 % in entire map, Approximate length and width: (1.5, 0.5), "
                    "Adjacent to: Room 001, Room 004, Observed Object = {}\n")
    listed = parse_object_list(path)
    rooms = listed.rooms
    assert listed.map_size_m == (9.1, 9.1)
    assert rooms[1].adjacent == [] and rooms[1].objects == ["coffee_table", "speaker_(stero_equipment)", "table"]
    assert rooms[1].length_m == 9.08 and rooms[1].area_pct == 100.0
    assert rooms[2].adjacent == [1, 4] and rooms[2].objects == []


def test_bad_room_line_names_file_and_line(tmp_path):
    path = tmp_path / "list.txt"
    path.write_text("Room 001 - Area: lots\n")
    with pytest.raises(SelrosError, match="line 1"):
        parse_object_list(path)


def test_a_room_listed_twice_is_an_error_naming_both_lines(tmp_path):
    path = tmp_path / "list.txt"
    room = ("Room 00{n} - Area: 50.0 % in entire map, Approximate length and width: (1.0, 1.0), "
            "Adjacent to: No adjacent rooms, Observed Object = {{{objects}}}\n")
    path.write_text(room.format(n=1, objects="bed") + room.format(n=2, objects="sofa")
                    + room.format(n=1, objects="toilet"))
    with pytest.raises(SelrosError, match=r"list\.txt line 3 lists Room 001 a second time \(line 1\)"):
        parse_object_list(path)


def test_centres_parse_and_reject_garbage(tmp_path):
    path = tmp_path / "c.txt"
    path.write_text("Room #1, center [11.68, 5.06], color [B: 134, G: 137, R: 28]\n")
    (centre,) = parse_centres(path)
    assert (centre.number, centre.x, centre.y, centre.bgr) == (1, 11.68, 5.06, (134, 137, 28))
    path.write_text("Room #1 somewhere\n")
    with pytest.raises(SelrosError, match="line 1"):
        parse_centres(path)


def test_centres_in_double_brackets_parse_and_unbalanced_brackets_do_not(tmp_path):
    path = tmp_path / "c.txt"
    path.write_text("Room #1, center [-0.27, 3.29], color [[B: 43, G: 149, R: 214]]\n"
                    "Room #2, center [-1.87, 2.61], color [[ B: 49, G: 191, R: 25 ]]\n")
    first, second = parse_centres(path)
    assert (first.number, first.x, first.y, first.bgr) == (1, -0.27, 3.29, (43, 149, 214))
    assert second.bgr == (49, 191, 25)
    path.write_text("Room #1, center [-0.27, 3.29], color [[B: 43, G: 149, R: 214]]\n"
                    "Room #2, center [-1.87, 2.61], color [[B: 49, G: 191, R: 25]\n")
    with pytest.raises(SelrosError, match=r"c\.txt line 2 .*double brackets"):
        parse_centres(path)


def test_map_size_is_read_in_either_order_and_a_bad_size_line_is_an_error(tmp_path):
    path = tmp_path / "list.txt"
    path.write_text("Entire Map's size is (7.5, 6.5)\n")
    assert parse_object_list(path).map_size_m == (7.5, 6.5)
    assert map_size_matches((7.5, 6.5), (375, 325), 0.02)      # height, width
    assert map_size_matches((6.5, 7.5), (375, 325), 0.02)      # width, height
    assert not map_size_matches((7.5, 7.5), (375, 325), 0.02)
    path.write_text("Room 001 - Area: 100.0 % in entire map, Approximate length and width: (1.0, 1.0), "
                    "Adjacent to: No adjacent rooms, Observed Object = {bed}\nEntire Map's size is big\n")
    with pytest.raises(SelrosError, match=r"list\.txt line 2 is not a map-size line"):
        parse_object_list(path)


def write_reachable_home(root: Path, home: str = "21", size_line: str = "Entire Map's size is (1.5, 2.0)") -> Path:
    """A home of the release's second kind: a 0.25 m reachable-position grid drawn at 50 px/m.

    Free space is whole 12.5 px blocks (no walls drawn: segments touch directly),
    the centres file writes colours in double brackets and the map size is height, width.
    """
    (root / "vrf").mkdir(parents=True, exist_ok=True)
    for sub in ("object_information", "ground_truth"):
        (root / sub).mkdir(exist_ok=True)
    cells = np.zeros((6, 8), bool)          # 0.25 m cells: 1.5 m x 2.0 m
    cells[1:5, 1:7] = True
    cells[4, 1:3] = False                    # a blocky notch
    pixels = cv2.resize(cells.astype(np.uint8), (100, 75), interpolation=cv2.INTER_NEAREST).astype(bool)
    vrf = np.zeros((75, 100, 3), np.uint8)
    vrf[pixels & (np.arange(100) < 50)[None, :]] = (43, 149, 214)
    vrf[pixels & (np.arange(100) >= 50)[None, :]] = (49, 191, 25)
    cv2.imwrite(str(root / "vrf" / f"{home}_segmented.png"), vrf)
    (root / "vrf" / f"{home}_bgr_centers.txt").write_text(
        "Room #1, center [-0.27, 3.29], color [[B: 49, G: 191, R: 25]]\n"
        "Room #2, center [-1.87, 2.61], color [[B: 43, G: 149, R: 214]]\n")
    (root / "object_information" / f"{home}_segmented_with_object_list.txt").write_text(
        f"{size_line}\n"
        "Room 001 - Area: 52.0 % in entire map, Approximate length and width: (1.0, 1.0), Adjacent to: Room 002, "
        "Observed Object = {bed, pillow, refrigerator, sofa, toilet}\n"
        "Room 002 - Area: 48.0 % in entire map, Approximate length and width: (1.0, 1.0), Adjacent to: Room 001, "
        "Observed Object = {sofa, television_set, bed, toilet, cistern\n")
    gt = np.zeros((75, 100, 3), np.uint8)
    gt[pixels] = (211, 24, 147)
    cv2.imwrite(str(root / "ground_truth" / f"{home}_ground_truth.png"), gt)
    return root


def test_a_reachable_position_home_loads(tmp_path):
    scene = read_release_home(write_reachable_home(tmp_path), "21")
    assert scene.skipped == ["no room_types.json in " + str(tmp_path) + ": ground-truth rooms have no types"]
    assert scene.segmentation[30, 75] == 1 and scene.segmentation[30, 25] == 2
    assert scene.objects[2][-1] == "cistern" and len(scene.objects[1]) == 5
    assert scene.map.free.sum() == (scene.segmentation > 0).sum() == scene.ground_truth.labels.astype(bool).sum()
    rooms = interpret_rooms(scene.segmentation, scene.map.resolution)
    assert rooms[1].adjacent == [2] and rooms[1].boundaries[0].length_m == pytest.approx(1.0, abs=0.05)


def test_a_map_size_of_neither_order_is_reported_not_fatal(tmp_path):
    scene = read_release_home(write_reachable_home(tmp_path, size_line="Entire Map's size is (3.0, 3.0)"), "21")
    assert any("map size (3.0, 3.0)" in reason for reason in scene.skipped)
    assert scene.segmentation.max() == 2


def test_bad_locations_give_clear_errors(tmp_path):
    with pytest.raises(SelrosError, match="does not exist"):
        release_home_ids(tmp_path / "nowhere")
    with pytest.raises(SelrosError, match="not a SeLRoS release"):
        release_home_ids(tmp_path)
    write_release(tmp_path)
    with pytest.raises(SelrosError, match="its homes are 01"):
        read_release_home(tmp_path, "07")


def test_ground_truth_of_another_size_is_an_error(tmp_path):
    write_release(tmp_path, gt_size=(40, 61))
    with pytest.raises(SelrosError, match="same size"):
        read_release_home(tmp_path, "01")


def test_corrupt_vrf_image_is_an_error(tmp_path):
    write_release(tmp_path)
    (tmp_path / "vrf" / "01_segmented.png").write_bytes(b"not a png")
    with pytest.raises(SelrosError, match="not a readable image"):
        read_release_home(tmp_path, "01")


def test_registered_as_dataset_plugin(tmp_path):
    reader = default_registry().create("dataset", "selros-release", {"fill_centre_dots": False})
    write_release(tmp_path)
    assert reader.home_ids(str(tmp_path)) == ["01"]
    assert (reader.load(str(tmp_path), "01").segmentation[19:21, 14:16] == 0).all()


RELEASE = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "selros30-dev"


@pytest.mark.skipif(not RELEASE.is_dir(), reason="the shared SeLRoS release data is not present")
def test_release_homes_score_as_published_in_the_data_readme():
    ious, msious = [], []
    for home in release_home_ids(RELEASE):
        scene = read_release_home(RELEASE, home, fill_centre_dots=False)
        assert scene.skipped == [] and set(scene.objects) == set(np.unique(scene.segmentation)) - {0}
        result = segmentation_metrics(scene.ground_truth.labels, scene.segmentation)
        ious.append(result["iou"])
        msious.append(result["msiou"])
    assert len(ious) == 15  # homes 01-10 and 21-25, both colour variants of the centres files
    assert np.mean(ious) == pytest.approx(0.584, abs=0.001)
    assert np.mean(msious) == pytest.approx(0.471, abs=0.001)


def test_a_home_that_cannot_load_fails_alone_in_eval(tmp_path, capsys):
    from selros_core.evaluate import run_eval

    data = write_reachable_home(write_release(tmp_path / "release", "01"), "21")
    (data / "vrf" / "21_bgr_centers.txt").write_text("Room #1, center [-0.27, 3.29], color [[B: 49, G: 191, R: 25]]\n"
                                                    "Room #2, center [-1.87, 2.61], colour (43, 149, 214)\n")
    recipe = Path(__file__).resolve().parents[3] / "examples" / "selros_release.yaml"
    document = run_eval([recipe], f"selros-release:{data}", tmp_path / "out", [], workers=1, progress=False)
    assert list(document["homes"]) == ["01"] and list(document["failed"]) == ["21"]
    assert "21_bgr_centers.txt line 2 is not of the form" in document["failed"]["21"]
