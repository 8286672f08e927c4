"""The SeLRoS pipeline (paper, Algorithm 1) as composable stages.

Reading a recipe's input is :mod:`selros_core.inputs`; writing a run's files is
:mod:`selros_core.outputs`.
"""

from __future__ import annotations

import logging
import os
import time
from typing import Any, Callable

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .checks import check_detections, check_labels, check_merge, check_semantic, object_label
from .errors import SelrosError, collect_segmentation_warnings, short_repr
from .interfaces import (
    LLMBackend,
    Merger,
    ObjectDetector,
    RoomInterpreter,
    Segmenter,
    SemanticLabeler,
    Transcript,
)
from .limits import check_map_pixels
from .metrics import segmentation_metrics, semantic_accuracy
from .recipe import Recipe, load_recipe, parse_recipe
from .registry import Registry, default_registry
from .types import (
    DetectedObject,
    GroundTruth,
    ImprovedSegmentation,
    OccupancyMap,
    Scene,
    Segmentation,
    SegmentFacts,
    SemanticInfo,
    View,
    Viewpoint,
)
from .viewpoints import choose_viewpoint, nearest_segment

log = logging.getLogger("selros")

STAGES = ("segment", "interpret", "observe", "label", "merge")
# a located object farther than this from every segment (outside the mapped home) belongs to none; furniture
# is an obstacle on the map, so the centre of a large bed or table can lie this far from the free floor
LOCATED_OBJECT_REACH_M = 1.5


class Observation(BaseModel):
    """The objects of one segment: labels, in how many views each was reported, best scores, and what its
    viewpoint saw standing in other segments (located detections)."""

    objects: list[str] = Field(default_factory=list)
    sightings: dict[str, int] = Field(default_factory=dict)
    best_score: dict[str, float] = Field(default_factory=dict)
    seen_elsewhere: dict[int, dict[str, int]] = Field(default_factory=dict)

    @classmethod
    def from_detections(cls, per_view: list[list[DetectedObject]],
                        elsewhere: dict[int, list[list[DetectedObject]]] | None = None) -> "Observation":
        """Sightings of each label over the views; ``elsewhere``: per other segment, the views' detections there."""
        sightings = _views_per_label(per_view)
        best_score: dict[str, float] = {}
        for detections in per_view:
            for d in detections:
                label = object_label(d.label)
                if label:
                    best_score[label] = max(best_score.get(label, 0.0), d.score)
        seen_elsewhere = {segment: _views_per_label(views) for segment, views in sorted((elsewhere or {}).items())}
        return cls(objects=sorted(sightings), sightings=sightings, best_score=best_score,
                   seen_elsewhere={segment: labels for segment, labels in seen_elsewhere.items() if labels})


def _views_per_label(per_view: list[list[DetectedObject]]) -> dict[str, int]:
    views: dict[str, int] = {}
    for detections in per_view:
        for label in {object_label(d.label) for d in detections} - {""}:
            views[label] = views.get(label, 0) + 1
    return views


class RunResult(BaseModel):
    """Everything one run produced."""

    model_config = ConfigDict(arbitrary_types_allowed=True)

    scene: Scene
    segmentation: Segmentation
    viewpoints: dict[int, Viewpoint]
    observations: dict[int, Observation]
    semantic: SemanticInfo
    improved: ImprovedSegmentation
    room_viewpoints: dict[int, Viewpoint]
    transcript: Transcript
    metrics: dict[str, Any] | None = None
    timings: dict[str, float] = Field(default_factory=dict)
    recipe: dict[str, Any] = Field(default_factory=dict)

    @property
    def objects(self) -> dict[int, list[str]]:
        """O_s: the object labels seen from each segment's viewpoint."""
        return {seg: observation.objects for seg, observation in self.observations.items()}


class Pipeline:
    """Segment, observe, interpret, label, merge. Each stage is a plugin instance.

    Build it from a recipe (:meth:`from_recipe`) or directly from plugin instances
    when embedding (``Pipeline(segmenter=VRFSegmenter(), ...)``).
    """

    def __init__(self, segmenter: Segmenter | None, interpreter: RoomInterpreter, merger: Merger,
                 detector: ObjectDetector | None = None, labeler: SemanticLabeler | None = None,
                 backend: LLMBackend | None = None, viewpoint_method: str = "inside",
                 headings: tuple[float, ...] = (0.0, 90.0, 180.0, 270.0), assign: str = "location",
                 recipe: Recipe | None = None) -> None:
        if labeler is not None and backend is None:
            raise SelrosError("a labeler needs a backend; set backend: {name: offline} or another backend")
        self.segmenter = segmenter
        self.interpreter = interpreter
        self.merger = merger
        self.detector = detector
        self.labeler = labeler
        self.backend = backend
        self.viewpoint_method = viewpoint_method
        self.headings = tuple(headings)
        self.assign = assign
        self.recipe = recipe

    @classmethod
    def from_recipe(cls, recipe: Recipe | dict | str | os.PathLike, registry: Registry | None = None) -> "Pipeline":
        """Instantiate every stage of a recipe (parameters validated now, not mid-run).

        ``recipe`` is a :class:`Recipe`, a recipe dict (validated by ``parse_recipe``) or the
        path of a recipe YAML file (read by ``load_recipe``).
        """
        if isinstance(recipe, dict):
            recipe = parse_recipe(recipe)
        elif isinstance(recipe, (str, os.PathLike)):
            recipe = load_recipe(recipe)
        elif not isinstance(recipe, Recipe):
            raise SelrosError(f"a pipeline is built from a Recipe, a recipe dict or a recipe file path, not "
                              f"{type(recipe).__name__}")
        registry = registry or default_registry()

        def build(kind: str, stage: str):
            config = getattr(recipe, stage)
            if config is None:
                return None
            return registry.create(kind, config.name, config.params, where=f"{stage}.params")

        return cls(
            segmenter=build("segmenter", "segmenter"),
            interpreter=build("interpreter", "interpreter"),
            merger=build("merger", "merger"),
            detector=build("detector", "detector"),
            labeler=build("labeler", "labeler"),
            backend=build("backend", "backend") if recipe.labeler is not None else None,
            viewpoint_method=recipe.viewpoint.method,
            headings=tuple(recipe.viewpoint.headings),
            assign=recipe.viewpoint.assign,
            recipe=recipe,
        )

    def segment(self, scene: Scene) -> np.ndarray:
        """Stage 1: S = f(M), or the scene's given segmentation."""
        if scene.segmentation is not None:
            return check_labels(scene.segmentation, scene.map.shape, f"the given segmentation of home {scene.id}")
        if self.segmenter is None:
            raise SelrosError(f"home {scene.id} has no given segmentation and the recipe has no segmenter")
        return check_labels(self._call("segmenter", "segment", scene.map), scene.map.shape, self._source("segmenter"))

    def _call(self, stage: str, method: str, *args: Any) -> Any:
        """A stage's plugin method; an error other than SelrosError is tagged with the plugin
        (``selros_source``) so that the command line names the plugin that raised it."""
        try:
            return getattr(getattr(self, stage), method)(*args)
        except SelrosError:
            raise
        except Exception as error:
            if not hasattr(error, "selros_source"):
                error.selros_source = self._source(stage)
            raise

    def _source(self, stage: str) -> str:
        """How errors name a stage's plugin: its recipe name, or its class when built directly."""
        config = getattr(self.recipe, stage, None) if self.recipe is not None else None
        name = config.name if config is not None else type(getattr(self, stage)).__name__
        return f"{stage} {name!r}"

    def observe(self, scene: Scene, labels: np.ndarray) -> tuple[dict[int, Viewpoint], dict[int, Observation]]:
        """Stage 2: a viewpoint per segment and the objects of each segment (O_s, with per-label sightings).

        With ``assign="location"`` a detection that carries a map position counts for the
        segment it stands in, whichever segment's viewpoint saw it; one that does not, and
        every detection with ``assign="viewpoint"``, counts for the segment it was seen from.
        """
        viewpoints = viewpoints_for(labels, scene, self.viewpoint_method)
        if scene.objects is not None:
            return viewpoints, {seg: Observation(objects=sorted({object_label(o) for o in scene.objects.get(seg, [])}
                                                                - {""})) for seg in viewpoints}
        if self.detector is None:
            return viewpoints, {seg: Observation() for seg in viewpoints}
        seen_per_view: dict[int, list[list[DetectedObject]]] = {seg: [] for seg in viewpoints}
        elsewhere: dict[int, dict[int, list[list[DetectedObject]]]] = {seg: {} for seg in viewpoints}
        owner: np.ndarray | None = None
        for seg, viewpoint in viewpoints.items():
            views = [View(x=viewpoint.x, y=viewpoint.y, heading=h) for h in self.headings]
            for detections in check_detections(self._call("detector", "detect", scene, views), len(views),
                                               self._source("detector")):
                by_segment: dict[int, list[DetectedObject]] = {}
                for detection in detections:
                    target = seg
                    if self.assign == "location" and detection.position is not None:
                        if owner is None:
                            owner = nearest_segment(labels, LOCATED_OBJECT_REACH_M / scene.map.resolution)
                        target = _segment_at(owner, scene.map, detection.position)
                    if target:
                        by_segment.setdefault(target, []).append(detection)
                for target, located in by_segment.items():
                    seen_per_view[target].append(located)
                    if target != seg:
                        elsewhere[seg].setdefault(target, []).append(located)
        return viewpoints, {seg: Observation.from_detections(seen_per_view[seg], elsewhere[seg])
                            for seg in viewpoints}

    def label(self, facts: list[SegmentFacts], transcript: Transcript) -> SemanticInfo:
        """Stage 4: semantic information I; every segment ends up with a label."""
        if self.labeler is None:
            return SemanticInfo(labels={f.info.id: f"Segment{f.info.id}" for f in facts})
        semantic = check_semantic(self._call("labeler", "label", facts, self.backend, transcript),
                                  [f.info.id for f in facts],
                                  self._source("labeler"))
        self._check_backend(transcript, semantic)
        missing = [f.info.id for f in facts if f.info.id not in semantic.labels]
        for seg in missing:
            semantic.labels[seg] = f"Unlabelled{seg}"
        if missing:
            semantic.warnings.append(f"labeler gave no label to segments {missing}; they are kept unmerged")
        return semantic

    def _interpret(self, labels: np.ndarray, resolution: float) -> dict:
        rooms = self._call("interpreter", "interpret", labels, resolution)
        segments = set(np.unique(labels).tolist()) - {0}
        if not isinstance(rooms, dict) or set(rooms) != segments:
            got = sorted(rooms)[:8] if isinstance(rooms, dict) else type(rooms).__name__
            raise SelrosError(f"{self._source('interpreter')} returned facts for segments {got}; it must return "
                              f"one RoomInfo for each segment of the label image {sorted(segments)[:8]}")
        return rooms

    def _check_backend(self, transcript: Transcript, semantic: SemanticInfo) -> None:
        """A backend that failed every request, or whose answers gave no segment a label, fails the run (unless
        the recipe allows fallback labels); failures of some requests become a warning."""
        failed = transcript.errors()
        source, total = self._source("backend"), len(transcript.entries)
        if failed and len(failed) == total:
            self._all_fallback(semantic, f"{source} failed every one of its {total} requests (first: {failed[0]})")
        elif semantic.labels and set(semantic.labels) <= set(semantic.fallback):
            answers = [e.completion.text for e in transcript.entries if e.completion is not None]
            last = f" (the last: {short_repr(answers[-1], 80)})" if answers else ""
            self._all_fallback(semantic, f"{source} gave no usable answer for any of the {len(semantic.labels)} "
                                         f"segments in its {total} answers{last}")
        elif failed:
            semantic.warnings.insert(0, f"{source} failed {len(failed)} of its {total} requests (first: {failed[0]})")

    def _all_fallback(self, semantic: SemanticInfo, what: str) -> None:
        if not (self.recipe is not None and self.recipe.fallback_labels):
            raise SelrosError(f"{what}; fix the backend, or set fallback_labels: true in the recipe to keep the "
                              "labeler's fallback labels")
        semantic.warnings.insert(0, f"{what}; every label is a fallback (fallback_labels: true)")

    def run(self, scene: Scene, on_stage: Callable[[str], None] | None = None) -> RunResult:
        """Run every stage on one scene."""
        timings: dict[str, float] = {}
        clock = time.perf_counter()

        def mark(stage: str) -> None:
            nonlocal clock
            now = time.perf_counter()
            timings[stage] = round(now - clock, 4)
            clock = now
            log.info("home %s: %s done in %.3f s", scene.id, stage, timings[stage])
            if on_stage:
                on_stage(stage)

        check_map_pixels(scene.map.shape[1], scene.map.shape[0], f"the map of home {scene.id}")
        resolution = scene.map.resolution
        labels, segment_notes = collect_segmentation_warnings(self.segment, scene)
        mark("segment")
        rooms = self._interpret(labels, resolution)
        mark("interpret")
        viewpoints, observations = self.observe(scene, labels)
        mark("observe")
        unknown = sorted(set(scene.objects or {}) - set(rooms))
        segments = sorted(rooms)
        notes = [f"the object lists of segments {unknown[:10]} were ignored: the segmentation has no such "
                 f"segment (its {len(segments)} segments: {short_repr(segments, 60)})"] if unknown else []
        if scene.objects is None and self.detector is not None and self.labeler is not None \
                and not any(o.objects for o in observations.values()):
            hint = (" (the scene has no world objects and no rendered views: give input.objects, an environment, "
                    "or a detector that reads the map)" if not scene.world_objects and scene.render is None else "")
            notes.append(f"{self._source('detector')} saw no object from any of the {len(segments)} viewpoints; the "
                         f"rooms are named from their geometry alone{hint}")
        elif scene.objects is None and self.detector is None and self.labeler is not None:
            notes.append("there is no detector and the input has no object lists, so the rooms are named from "
                         "their geometry alone (give input.objects or a detector)")
        facts = [SegmentFacts(info=rooms[seg], objects=observations[seg].objects,
                              sightings=observations[seg].sightings, best_score=observations[seg].best_score,
                              seen_elsewhere=observations[seg].seen_elsewhere,
                              viewpoint=viewpoints[seg]) for seg in rooms]
        transcript = Transcript()
        semantic = self.label(facts, transcript).with_object_lists(facts)
        semantic.warnings.extend(segment_notes + notes)
        mark("label")
        if self.labeler is None:
            merged, mapping = labels, {seg: seg for seg in rooms}
        else:
            merged, mapping = check_merge(self._call("merger", "merge", labels, semantic, rooms), list(rooms), labels.shape,
                                          self._source("merger"))
        merged_rooms = self._interpret(merged, resolution)
        room_labels = {}
        for seg, room in sorted(mapping.items()):
            room_labels.setdefault(room, semantic.labels[seg])
        improved = ImprovedSegmentation(labels=merged, mapping=mapping, rooms=merged_rooms, room_labels=room_labels)
        room_viewpoints = viewpoints_for(merged, scene, self.viewpoint_method)
        mark("merge")
        metrics = (score(scene.ground_truth, labels, semantic.labels, improved, labelled=self.labeler is not None)
                   if scene.ground_truth else None)
        recipe = self.recipe.model_dump(mode="json") if self.recipe else {}
        return RunResult(scene=scene, segmentation=Segmentation(labels=labels, rooms=rooms), viewpoints=viewpoints,
                         observations=observations, semantic=semantic, improved=improved, room_viewpoints=room_viewpoints,
                         transcript=transcript, metrics=metrics, timings=timings, recipe=recipe)


def _segment_at(owner: np.ndarray, occupancy: OccupancyMap, position: tuple[float, float]) -> int:
    """The segment a located object counts for (0: none, or off the map)."""
    row, col = occupancy.world_to_pixel(*position)
    if 0 <= row < owner.shape[0] and 0 <= col < owner.shape[1]:
        return int(owner[row, col])
    return 0


def viewpoints_for(labels: np.ndarray, scene: Scene, method: str) -> dict[int, Viewpoint]:
    """A viewpoint for every segment of a label image, in pixels and world metres."""
    from scipy import ndimage

    viewpoints = {}
    for index, window in enumerate(ndimage.find_objects(labels)):
        if window is None:
            continue
        seg = index + 1
        row, col = choose_viewpoint(labels[window] == seg, method)
        row, col = row + window[0].start, col + window[1].start
        x, y = scene.map.pixel_to_world(row, col)
        viewpoints[seg] = Viewpoint(x=round(x, 4), y=round(y, 4), row=row, col=col, method=method)
    return viewpoints


def score(ground_truth: GroundTruth, labels: np.ndarray, segment_labels: dict[int, str],
          improved: ImprovedSegmentation, labelled: bool = True) -> dict[str, Any]:
    """Metrics of S and S' against ground truth (SPEC.md section 3); accuracy is None without a labeler
    (``labelled`` false: the segments are only numbered) or with no segment to judge."""
    before = segmentation_metrics(ground_truth.labels, labels)
    after = segmentation_metrics(ground_truth.labels, improved.labels)
    accuracy_before = semantic_accuracy(ground_truth.labels, ground_truth.types, labels, segment_labels)
    accuracy_after = semantic_accuracy(ground_truth.labels, ground_truth.types, improved.labels,
                                       improved.room_labels)
    for accuracy in (accuracy_before, accuracy_after):
        if not labelled:
            accuracy.update(correct=0, judged=0, per_segment={})
        if not accuracy["judged"]:  # nothing named, or no segment lies mostly in a typed room: None, not 0
            accuracy["accuracy"] = None
    return {
        "iou": after["iou"], "msiou": after["msiou"],
        "accuracy": accuracy_before["accuracy"], "accuracy_improved": accuracy_after["accuracy"],
        "input": before, "improved": after,
        "semantic": {name: {k: v for k, v in acc.items() if k != "per_segment"} | {
            "per_segment": {str(k): v for k, v in acc["per_segment"].items()}}
            for name, acc in (("input", accuracy_before), ("improved", accuracy_after))},
    }
