"""VRF on small blocky homes without walls: never one segment for several rooms, and a warning when unsplit."""

import warnings

import cv2
import numpy as np
import pytest
from selros_core.cli import main
from selros_core.errors import SegmentationWarning, collect_segmentation_warnings
from selros_core.metrics import segmentation_metrics
from selros_core.pipeline import Pipeline
from selros_core.registry import default_registry
from selros_core.types import OccupancyMap, Scene

from selros_segmenters.vrf import likely_several_rooms, segment_vrf, vrf_doorways

pytest.importorskip("selros_environments")
from selros_environments.reachable import ReachableGrid  # noqa: E402
from selros_environments.simulator import generate_home  # noqa: E402


def small_blocky_home(seed: int, rooms: int, scale: float) -> tuple[np.ndarray, np.ndarray, float]:
    """A simulated home drawn as reachable positions on a 0.25 m grid (no walls), ``scale`` times smaller.

    Returns free space, ground-truth rooms and the resolution (0.02 m/px times ``scale``).
    """
    scene = generate_home(seed, rooms=rooms, reachable=ReachableGrid(0.25 / scale, 0.2 / scale))
    free = scene.map.free
    return free, np.where(free, scene.ground_truth.labels, 0), scene.map.resolution * scale


# Homes of three to six rooms, 12-80 m² of free space (the release's small homes have 15-45 m²).
HOMES = [(seed, 3 + seed % 4, scale) for scale in (0.7, 1.0) for seed in range(8)]


@pytest.fixture(scope="module")
def homes():
    return [small_blocky_home(*home) for home in HOMES]


def test_small_blocky_homes_of_several_rooms_are_split(homes):
    scores = []
    for free, rooms, resolution in homes:
        assert len(np.unique(rooms[rooms > 0])) >= 3
        with warnings.catch_warnings():
            warnings.simplefilter("error", SegmentationWarning)  # a home of several rooms is never left unsplit
            labels = segment_vrf(free, resolution)
        metrics = segmentation_metrics(rooms, labels, mask=free)
        assert metrics["segments"] >= 2
        scores.append(metrics["iou"])
    assert np.mean(scores) >= 0.65


def test_a_threshold_that_finds_no_doorway_still_splits_at_the_likeliest_doorways(homes):
    for free, rooms, resolution in homes:
        labels = segment_vrf(free, resolution, doorway_threshold=0.999)
        assert labels.max() >= 2
        assert ((labels > 0) == free).all()


def room_row(rooms: int, side_m: float, resolution: float = 0.05) -> np.ndarray:
    """Free space of ``rooms`` square rooms of ``side_m`` in a row, 0.1 m walls, a 0.9 m door in each wall."""
    wall, door, margin = round(0.1 / resolution), round(0.9 / resolution), round(0.5 / resolution)
    side = round(side_m / resolution)
    free = np.zeros((side + 2 * margin, rooms * side + (rooms - 1) * wall + 2 * margin), dtype=bool)
    free[margin:margin + side, margin:free.shape[1] - margin] = True
    for index in range(1, rooms):
        col = margin + index * side + (index - 1) * wall
        free[margin:margin + side, col:col + wall] = False
        free[margin + (side - door) // 2:margin + (side + door) // 2, col:col + wall] = True
    return free


# Merge rules that join every piece: the fallback cannot split either, whatever the map.
# Every piece merges, and no open cell is split off afterwards (the 0.9 m doors of room_row would be openings).
MERGE_EVERYTHING = {"merge_border_fraction": 0.001, "max_merge_area_m2": 1e6, "merge_score_threshold": None,
                    "max_cell_opening_m": 0.0}


def test_a_single_room_stays_one_segment_without_a_warning():
    free = np.zeros((100, 140), dtype=bool)
    free[10:90, 10:130] = True  # 4 m x 6 m at 0.05 m/px
    with warnings.catch_warnings():
        warnings.simplefilter("error", SegmentationWarning)
        labels = segment_vrf(free, 0.05)
        assert segment_vrf(free, 0.05, **MERGE_EVERYTHING).max() == 1
    assert labels.max() == 1


def test_one_furnished_reachable_room_is_no_alarm():
    for seed in range(3):
        scene = generate_home(seed, rooms=1, reachable=ReachableGrid())
        with warnings.catch_warnings():
            warnings.simplefilter("error", SegmentationWarning)
            segment_vrf(scene.map.free, scene.map.resolution, **MERGE_EVERYTHING)


@pytest.mark.parametrize("rooms, side_m", [(6, 2.5), (2, 5.0)])
def test_rooms_left_in_one_segment_say_so(rooms, side_m):
    # Six small rooms in a row are longer than one room (34 m²), two of 5 m x 5 m larger (50 m²).
    free = room_row(rooms, side_m)
    with pytest.warns(SegmentationWarning, match="one segment"):
        labels = segment_vrf(free, 0.05, **MERGE_EVERYTHING)
    assert labels.max() == 1
    assert segment_vrf(free, 0.05).max() >= 2
    # Small rooms behind narrow openings are split off after the merge, and then nothing is to be said.
    if side_m < 3:
        with warnings.catch_warnings():
            warnings.simplefilter("error", SegmentationWarning)
            assert segment_vrf(free, 0.05, **{**MERGE_EVERYTHING, "max_cell_opening_m": 2.6}).max() >= 2


def test_the_several_rooms_criterion_by_area_and_by_length():
    def several(free: np.ndarray) -> bool:
        return likely_several_rooms(vrf_doorways(free, 0.05).vrf.skeleton, 0.05)

    hall = np.zeros((150, 150), dtype=bool)
    hall[5:145, 5:145] = True  # 7 m x 7 m: 49 m², more than one room of a home holds
    room = np.zeros((100, 140), dtype=bool)
    room[10:90, 10:130] = True  # 4 m x 6 m
    corridor = np.zeros((40, 400), dtype=bool)
    corridor[5:35, 5:395] = True  # 1.5 m x 19.5 m: thirteen squares of its width
    assert several(hall) and several(corridor) and several(room_row(6, 2.5))
    assert not several(room)
    speck = np.zeros((30, 30), dtype=bool)
    speck[10:16, 10:16] = True  # smaller than two rooms: one segment, nothing to say
    with warnings.catch_warnings():
        warnings.simplefilter("error", SegmentationWarning)
        assert segment_vrf(speck, 0.05).max() == 1


def test_collected_warnings_keep_other_warnings_and_return_the_result():
    def noisy() -> int:
        warnings.warn("unsplit", SegmentationWarning)
        warnings.warn("something else", DeprecationWarning)
        return 7

    with pytest.warns(DeprecationWarning, match="something else"):
        result, notes = collect_segmentation_warnings(noisy)
    assert result == 7 and notes == ["unsplit"]


def test_the_pipeline_puts_the_segmenter_warning_into_the_run_warnings():
    registry = default_registry()
    pipeline = Pipeline(segmenter=registry.create("segmenter", "vrf", MERGE_EVERYTHING),
                        interpreter=registry.create("interpreter", "room-info"),
                        merger=registry.create("merger", "adjacency"))
    result = pipeline.run(Scene(id="six-rooms", map=OccupancyMap.from_free(room_row(6, 2.5), 0.05)))
    assert any(warning.startswith("vrf returns the map as one segment") for warning in result.semantic.warnings)


def test_selros_segment_prints_the_warning_on_stderr(tmp_path, capsys):
    path = tmp_path / "rooms.png"
    cv2.imwrite(str(path), np.where(room_row(6, 2.5), 255, 0).astype(np.uint8))
    out = tmp_path / "labels.png"
    settings = [arg for key, value in MERGE_EVERYTHING.items() for arg in ("--set", f"{key}={value}")]
    assert main(["segment", str(path), "--algorithm", "vrf", "--resolution", "0.05", "--out", str(out),
                 *[arg.replace("None", "null") for arg in settings]]) == 0
    captured = capsys.readouterr()
    assert "1 segments" in captured.out
    assert "warning: vrf returns the map as one segment" in captured.err
    assert cv2.imread(str(out), cv2.IMREAD_UNCHANGED).max() == 1


def test_small_furnished_homes_on_the_release_lattice_are_split():
    # Like the release's small homes (21-30): rooms of 0.3-0.5 times the usual area, furniture and clutter, the
    # true 0.25 m lattice (not a shrunk one), so rooms are a few cells wide and doors one cell.
    ious = []
    for seed in range(6):
        scene = generate_home(500 + seed, rooms=4 + seed % 3, reachable=ReachableGrid(), room_scale=0.3 + 0.04 * seed,
                              clutter=4)
        free, resolution = scene.map.free, scene.map.resolution
        rooms = np.where(free, scene.ground_truth.labels, 0)
        with warnings.catch_warnings():
            warnings.simplefilter("error", SegmentationWarning)
            labels = segment_vrf(free, resolution)
        metrics = segmentation_metrics(rooms, labels, mask=free)
        assert metrics["gt_rooms"] >= 3
        assert metrics["segments"] >= 2
        ious.append(metrics["iou"])
    assert np.mean(ious) >= 0.5
