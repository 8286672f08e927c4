"""Small hand-made maps and in-test plugins for the core's tests."""

from __future__ import annotations

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict

from selros_core import (
    DetectedObject,
    Environment,
    GroundTruth,
    LLMBackend,
    ObjectDetector,
    OccupancyMap,
    Scene,
    Segmenter,
    SemanticInfo,
    SemanticLabeler,
    TranscriptEntry,
)
from selros_core.interfaces import Completion, CompletionRequest, Message
from selros_core.registry import Registry


def two_rooms_with_sofa() -> np.ndarray:
    """100x200 free mask: two rooms joined by a door; the left room is split by a sofa wall."""
    free = np.zeros((100, 200), bool)
    free[10:90, 10:95] = True
    free[10:90, 105:190] = True
    free[45:55, 95:105] = True  # doorway
    free[10:80, 50:54] = False  # a long sofa that almost splits the left room
    return free


class ComponentSegmenter(Segmenter):
    """Connected components of free space after cutting at narrow places (test double of a real segmenter)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        erosion_px: int = 6

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        free = occupancy.free.astype(np.uint8)
        kernel = np.ones((2 * self.params.erosion_px + 1,) * 2, np.uint8)
        _, seeds = cv2.connectedComponents(cv2.erode(free, kernel))
        labels = seeds.copy()
        for _ in range(4 * self.params.erosion_px):
            grown = cv2.dilate(labels.astype(np.uint16), np.ones((3, 3), np.uint8)).astype(np.int32)
            labels = np.where((labels == 0) & (free > 0), grown, labels)
        return labels.astype(np.int32)


class FixedEnvironment(Environment):
    """The two-room map with ground truth and objects at known places."""

    def load(self) -> Scene:
        from selros_core import WorldObject

        free = two_rooms_with_sofa()
        gt = np.zeros(free.shape, np.int32)
        gt[10:90, 10:100] = 1
        gt[10:90, 100:190] = 2
        gt[~free] = 0
        occupancy = OccupancyMap.from_free(free, resolution=0.05)
        objects = [WorldObject(id="bed", type="Bed", x=4.0, y=2.5), WorldObject(id="stove", type="Stove", x=8.0, y=2.5)]
        return Scene(id="fixed", map=occupancy, ground_truth=GroundTruth(labels=gt, types={1: "Bedroom", 2: "Kitchen"}),
                     world_objects=objects)


class NearestObjectDetector(ObjectDetector):
    """Reports the world objects within ``range_m`` of the view, whatever the heading.

    ``located`` adds each object's position, and a "Ghost" standing far off the map.
    """

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        range_m: float = 3.0
        located: bool = False

    def detect(self, scene, views):
        p = self.params
        ghost = [DetectedObject(label="Ghost", position=(100.0, 100.0))] if p.located else []
        return [[DetectedObject(label=o.type, position=(o.x, o.y) if p.located else None)
                 for o in scene.world_objects if (o.x - v.x) ** 2 + (o.y - v.y) ** 2 < p.range_m ** 2] + ghost
                for v in views]


class EchoBackend(LLMBackend):
    """Answers with the objects' room type: Bed -> Bedroom1, Stove -> Kitchen1."""

    def complete(self, request: CompletionRequest) -> Completion:
        labels = {}
        for facts in request.query.segments:
            labels[facts.info.id] = "Bedroom1" if "Bed" in facts.objects else "Kitchen1"
        return Completion(text=";".join(f"{k}:{v}" for k, v in labels.items()), model="echo")


class OneShotLabeler(SemanticLabeler):
    """Asks the backend once, reading 'id:label;...' answers."""

    def label(self, segments, backend, transcript):
        from selros_core.interfaces import Query

        request = CompletionRequest(messages=[Message(role="user", content="label these")],
                                    query=Query(level="environment", mode="obj_info", segments=segments,
                                                room_types=["Bedroom", "Kitchen"]))
        completion = backend.complete(request)
        transcript.add(TranscriptEntry(stage="environment", request=request, completion=completion))
        pairs = dict(item.split(":") for item in completion.text.split(";"))
        return SemanticInfo(labels={int(k): v for k, v in pairs.items()})


TEST_PLUGINS = {
    ("segmenter", "test-components"): ComponentSegmenter,
    ("environment", "test-fixed"): FixedEnvironment,
    ("detector", "test-nearest"): NearestObjectDetector,
    ("backend", "test-echo"): EchoBackend,
    ("labeler", "test-oneshot"): OneShotLabeler,
}


def registry_with_test_plugins(*extra: tuple[str, str, type]) -> Registry:
    """A fresh registry of the installed plugins, the in-test stages and ``extra`` (kind, name, class) entries."""
    registry = Registry()
    for (kind, name), cls in TEST_PLUGINS.items():
        registry.add(kind, name, cls)
    for kind, name, cls in extra:
        registry.add(kind, name, cls)
    return registry


TEST_RECIPE = """
name: tiny
input:
  environment: {name: test-fixed}
segmenter: {name: test-components, params: {erosion_px: 6}}
detector: {name: test-nearest}
labeler: {name: test-oneshot}
backend: {name: test-echo}
"""


def job_that_may_kill_its_worker(job: dict) -> dict:
    """A process-pool task: kills its worker for a home named "dies", and for "dies-once" on its first run."""
    import os
    from pathlib import Path

    marker = Path(job.get("marker", "")) if job.get("marker") else None
    if job["home"] == "dies" or (job["home"] == "dies-once" and marker is not None and not marker.exists()):
        if marker is not None:
            marker.touch()
        os._exit(3)
    return {"key": job["key"], "home": job["home"], "summary": {"ok": True}}
