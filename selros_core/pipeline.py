"""The SeLRoS pipeline (paper, Algorithm 1) as composable stages, and its outputs."""

from __future__ import annotations

import json
import logging
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import cv2
import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field

from . import mapio
from .errors import SelrosError
from .interfaces import (
    LLMBackend,
    Merger,
    ObjectDetector,
    RoomInterpreter,
    Segmenter,
    SemanticLabeler,
    Transcript,
)
from .metrics import segmentation_metrics, semantic_accuracy
from .recipe import InputConfig, Recipe
from .registry import Registry, default_registry
from .types import (
    DetectedObject,
    GroundTruth,
    ImprovedSegmentation,
    OccupancyMap,
    Scene,
    SegmentFacts,
    Segmentation,
    SemanticInfo,
    View,
    Viewpoint,
    room_type_of,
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
                best_score[d.label] = max(best_score.get(d.label, 0.0), d.score)
        seen_elsewhere = {segment: _views_per_label(views) for segment, views in sorted((elsewhere or {}).items())}
        return cls(objects=sorted(sightings), sightings=sightings, best_score=best_score,
                   seen_elsewhere={segment: labels for segment, labels in seen_elsewhere.items() if labels})


def _views_per_label(per_view: list[list[DetectedObject]]) -> dict[str, int]:
    views: dict[str, int] = {}
    for detections in per_view:
        for label in {d.label for d in detections}:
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
    def from_recipe(cls, recipe: Recipe, registry: Registry | None = None) -> "Pipeline":
        """Instantiate every stage of a recipe (parameters validated now, not mid-run)."""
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
            labels = scene.segmentation
        else:
            if self.segmenter is None:
                raise SelrosError(f"home {scene.id} has no given segmentation and the recipe has no segmenter")
            labels = self.segmenter.segment(scene.map)
        labels = np.asarray(labels)
        if labels.shape != scene.map.shape:
            raise SelrosError(f"segmentation of home {scene.id} is {labels.shape[1]}x{labels.shape[0]} pixels "
                              f"but its map is {scene.map.shape[1]}x{scene.map.shape[0]}")
        return labels.astype(np.int32)

    def observe(self, scene: Scene, labels: np.ndarray) -> tuple[dict[int, Viewpoint], dict[int, Observation]]:
        """Stage 2: a viewpoint per segment and the objects of each segment (O_s, with per-label sightings).

        With ``assign="location"`` a detection that carries a map position counts for the
        segment it stands in, whichever segment's viewpoint saw it; one that does not, and
        every detection with ``assign="viewpoint"``, counts for the segment it was seen from.
        """
        viewpoints = viewpoints_for(labels, scene, self.viewpoint_method)
        if scene.objects is not None:
            return viewpoints, {seg: Observation(objects=sorted(set(scene.objects.get(seg, []))))
                                for seg in viewpoints}
        if self.detector is None:
            return viewpoints, {seg: Observation() for seg in viewpoints}
        seen_per_view: dict[int, list[list[DetectedObject]]] = {seg: [] for seg in viewpoints}
        elsewhere: dict[int, dict[int, list[list[DetectedObject]]]] = {seg: {} for seg in viewpoints}
        owner: np.ndarray | None = None
        for seg, viewpoint in viewpoints.items():
            views = [View(x=viewpoint.x, y=viewpoint.y, heading=h) for h in self.headings]
            for detections in self.detector.detect(scene, views):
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
        semantic = self.labeler.label(facts, self.backend, transcript)
        missing = [f.info.id for f in facts if f.info.id not in semantic.labels]
        for seg in missing:
            semantic.labels[seg] = f"Unlabelled{seg}"
        if missing:
            semantic.warnings.append(f"labeler gave no label to segments {missing}; they are kept unmerged")
        return semantic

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

        resolution = scene.map.resolution
        labels = self.segment(scene)
        mark("segment")
        rooms = self.interpreter.interpret(labels, resolution)
        mark("interpret")
        viewpoints, observations = self.observe(scene, labels)
        mark("observe")
        facts = [SegmentFacts(info=rooms[seg], objects=observations[seg].objects,
                              sightings=observations[seg].sightings, best_score=observations[seg].best_score,
                              seen_elsewhere=observations[seg].seen_elsewhere,
                              viewpoint=viewpoints[seg]) for seg in rooms]
        transcript = Transcript()
        semantic = self.label(facts, transcript)
        mark("label")
        if self.labeler is None:
            merged, mapping = labels, {seg: seg for seg in rooms}
        else:
            merged, mapping = self.merger.merge(labels, semantic, rooms)
        merged_rooms = self.interpreter.interpret(merged, resolution)
        room_labels = {}
        for seg, room in sorted(mapping.items()):
            room_labels.setdefault(room, semantic.labels[seg])
        improved = ImprovedSegmentation(labels=merged, mapping=mapping, rooms=merged_rooms, room_labels=room_labels)
        room_viewpoints = viewpoints_for(merged, scene, self.viewpoint_method)
        mark("merge")
        metrics = score(scene.ground_truth, labels, semantic.labels, improved) if scene.ground_truth else None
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
          improved: ImprovedSegmentation) -> dict[str, Any]:
    """Metrics of S and S' against ground truth (SPEC.md section 3)."""
    before = segmentation_metrics(ground_truth.labels, labels)
    after = segmentation_metrics(ground_truth.labels, improved.labels)
    accuracy_before = semantic_accuracy(ground_truth.labels, ground_truth.types, labels, segment_labels)
    accuracy_after = semantic_accuracy(ground_truth.labels, ground_truth.types, improved.labels,
                                       improved.room_labels)
    return {
        "iou": after["iou"], "msiou": after["msiou"], "accuracy": accuracy_before["accuracy"],
        "accuracy_improved": accuracy_after["accuracy"],
        "input": before, "improved": after,
        "semantic": {name: {k: v for k, v in acc.items() if k != "per_segment"} | {
            "per_segment": {str(k): v for k, v in acc["per_segment"].items()}}
            for name, acc in (("input", accuracy_before), ("improved", accuracy_after))},
    }


def semantic_document(result: RunResult) -> dict[str, Any]:
    """The content of semantic.json: one entry per final room, and per input segment."""
    members: dict[int, list[int]] = {}
    for seg, room in sorted(result.improved.mapping.items()):
        members.setdefault(room, []).append(seg)
    rooms = []
    for room, info in sorted(result.improved.rooms.items()):
        label = result.improved.room_labels.get(room, f"Room{room}")
        segs = members.get(room, [])
        rooms.append({
            "id": room, "label": label, "type": room_type_of(label),
            "area_m2": info.area_m2, "area_pct": info.area_pct, "length_m": info.length_m, "width_m": info.width_m,
            "adjacent": info.adjacent,
            "objects": sorted({o for s in segs for o in result.observations[s].objects}),
            "merged_from": segs,
            "viewpoint": result.room_viewpoints[room].model_dump() if room in result.room_viewpoints else None,
        })
    segments = [{
        "id": seg, "label": result.semantic.labels.get(seg), "first_guess": result.semantic.first_guess.get(seg),
        "room": result.improved.mapping.get(seg), "objects": result.observations[seg].objects,
        "sightings": result.observations[seg].sightings,
        "seen_elsewhere": {str(holder): labels for holder, labels in result.observations[seg].seen_elsewhere.items()},
        "viewpoint": result.viewpoints[seg].model_dump(), **info.model_dump(exclude={"id"}),
    } for seg, info in sorted(result.segmentation.rooms.items())]
    return {
        "home": result.scene.id, "resolution": result.scene.map.resolution, "origin": list(result.scene.map.origin),
        "rooms": rooms, "segments": segments, "warnings": result.semantic.warnings,
        "skipped": result.scene.skipped, "timings_s": result.timings, "llm_usage": result.transcript.totals(),
    }


def draw_overview(result: RunResult) -> np.ndarray:
    """Colour map of S' with each room's label written at its viewpoint."""
    image = mapio.colorize(result.improved.labels, result.scene.map)
    height, width = image.shape[:2]
    scale = max(1.0, 900.0 / max(height, width))
    if scale > 1.0:
        image = cv2.resize(image, (int(width * scale), int(height * scale)), interpolation=cv2.INTER_NEAREST)
    font_scale = max(0.45, min(image.shape[:2]) / 1000)
    for room, viewpoint in result.room_viewpoints.items():
        text = result.improved.room_labels.get(room, str(room))
        (tw, th), baseline = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, font_scale, 1)
        x, y = int(viewpoint.col * scale - tw / 2), int(viewpoint.row * scale + th / 2)
        cv2.rectangle(image, (x - 3, y - th - 3), (x + tw + 3, y + baseline + 1), (40, 40, 40), cv2.FILLED)
        cv2.putText(image, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, font_scale, (255, 255, 255), 1, cv2.LINE_AA)
    return image


def check_writable(out_dir: Path) -> None:
    """Fail before any work if the output directory cannot be created or written."""
    target = out_dir
    while not target.exists():
        target = target.parent
    if not target.is_dir():
        raise SelrosError(f"output directory {out_dir} cannot be created: {target} is a file")
    try:
        with tempfile.TemporaryDirectory(dir=target, prefix=".selros-check-"):
            pass
    except OSError as error:
        raise SelrosError(f"output directory {out_dir} is not writable: {error.strerror}") from None


def write_outputs(result: RunResult, out_dir: str | Path) -> Path:
    """Write every output file of a run into ``out_dir``, all or nothing.

    Files are written to a temporary folder beside ``out_dir`` and moved in only once
    all of them are complete.
    """
    out_dir = Path(out_dir)
    check_writable(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    try:
        mapio.save_labels(result.segmentation.labels, staging / "segmentation.png")
        mapio.save_labels(result.improved.labels, staging / "improved.png")
        cv2.imwrite(str(staging / "overview.png"), draw_overview(result))
        _write_json(staging / "semantic.json", semantic_document(result))
        with open(staging / "transcript.jsonl", "w") as handle:
            for entry in result.transcript.entries:
                handle.write(entry.model_dump_json() + "\n")
        top_view = result.scene.meta.get("top_view")
        if isinstance(top_view, dict) and isinstance(top_view.get("image"), np.ndarray):
            cv2.imwrite(str(staging / "top_view.png"), cv2.cvtColor(top_view["image"], cv2.COLOR_RGB2BGR))
        if result.recipe:
            (staging / "recipe.yaml").write_text(yaml.safe_dump(result.recipe, sort_keys=False))
        if result.metrics is not None:
            _write_json(staging / "metrics.json", result.metrics)
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "metrics.json").unlink(missing_ok=True)
        for produced in staging.iterdir():
            produced.replace(out_dir / produced.name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return out_dir


def _write_json(path: Path, data: Any) -> None:
    path.write_text(json.dumps(data, indent=2, default=_json_default) + "\n")


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot serialise {type(value).__name__}")


def load_scene(source: InputConfig, registry: Registry | None = None) -> Scene:
    """The scene a recipe's ``input:`` describes: a map file or an environment, plus given stages."""
    registry = registry or default_registry()
    if source.environment is not None:
        environment = registry.create("environment", source.environment.name, source.environment.params,
                                      where="input.environment.params")
        scene = environment.load()
    else:
        scene = Scene(id=Path(source.map.path).stem, map=mapio.load_map(source.map.path, source.map.resolution))
    if source.segmentation is not None:
        labels = mapio.read_label_image(source.segmentation)
        if labels.shape != scene.map.shape:
            raise SelrosError(f"input.segmentation {source.segmentation} is {labels.shape[1]}x{labels.shape[0]} "
                              f"pixels but the map is {scene.map.shape[1]}x{scene.map.shape[0]}")
        scene.segmentation = labels
    if source.objects is not None:
        scene.objects = read_objects(Path(source.objects))
    if source.ground_truth is not None:
        gt = mapio.read_label_image(source.ground_truth.labels, min_pixels=source.ground_truth.min_pixels)
        if gt.shape != scene.map.shape:
            raise SelrosError(f"input.ground_truth {source.ground_truth.labels} is {gt.shape[1]}x{gt.shape[0]} "
                              f"pixels but the map is {scene.map.shape[1]}x{scene.map.shape[0]}")
        scene.ground_truth = GroundTruth(labels=gt, types=source.ground_truth.types)
    return scene


def read_objects(path: Path) -> dict[int, list[str]]:
    """Read given object lists: JSON ``{"<segment id>": ["label", ...]}``."""
    try:
        data = json.loads(path.read_text())
        return {int(seg): [str(label) for label in labels] for seg, labels in data.items()}
    except FileNotFoundError:
        raise SelrosError(f"object list file {path} does not exist") from None
    except (ValueError, TypeError, AttributeError):
        raise SelrosError(f"{path} must be JSON of the form {{\"1\": [\"bed\", \"lamp\"], ...}} "
                          "(segment id -> list of object labels)") from None
