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

from selros_segmenters.vrf import segment_vrf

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


def test_a_single_room_stays_one_segment_and_says_so():
    free = np.zeros((100, 140), dtype=bool)
    free[10:90, 10:130] = True  # 4 m x 6 m at 0.05 m/px
    with pytest.warns(SegmentationWarning, match="one segment"):
        labels = segment_vrf(free, 0.05)
    assert labels.max() == 1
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


def one_room_map() -> np.ndarray:
    free = np.zeros((100, 140), dtype=bool)
    free[10:90, 10:130] = True
    return free


def test_the_pipeline_puts_the_segmenter_warning_into_the_run_warnings():
    registry = default_registry()
    pipeline = Pipeline(segmenter=registry.create("segmenter", "vrf"), interpreter=registry.create("interpreter", "room-info"),
                        merger=registry.create("merger", "adjacency"))
    result = pipeline.run(Scene(id="one-room", map=OccupancyMap.from_free(one_room_map(), 0.05)))
    assert any(warning.startswith("vrf returns the map as one segment") for warning in result.semantic.warnings)


def test_selros_segment_prints_the_warning_on_stderr(tmp_path, capsys):
    path = tmp_path / "room.png"
    cv2.imwrite(str(path), np.where(one_room_map(), 255, 0).astype(np.uint8))
    out = tmp_path / "labels.png"
    assert main(["segment", str(path), "--algorithm", "vrf", "--resolution", "0.05", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "1 segments" in captured.out
    assert "warning: vrf returns the map as one segment" in captured.err
    assert cv2.imread(str(out), cv2.IMREAD_UNCHANGED).max() == 1
