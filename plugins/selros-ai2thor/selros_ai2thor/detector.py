"""The ``ai2thor-metadata`` detector: what the simulator knows each frame shows, as ground-truth detections."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field
from selros_core import DetectedObject, ObjectDetector, Scene, SelrosError, View

from .metadata import detections_from_metadata
from .observer import ThorObserver

STRUCTURAL_TYPES = ["Floor", "Wall", "Ceiling", "Doorway", "Doorframe", "Window"]


class ThorMetadataDetector(ObjectDetector):
    """Ground-truth detector: AI2-THOR's own object metadata at each view (scenes of the ai2thor environment)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

        source: Literal["visible", "in_frame"] = Field(
            "in_frame", description="in_frame: every object the frame's instance segmentation shows, at any "
                                    "distance; visible: AI2-THOR's visible flag (within visibility_distance)")
        min_pixels: int = Field(100, ge=0, description="objects covering fewer frame pixels are not reported "
                                                       "(needs render_instance_segmentation)")
        ignore_types: list[str] = Field(default_factory=lambda: list(STRUCTURAL_TYPES),
                                        description="object types never reported")

    def detect(self, scene: Scene, views: list[View]) -> list[list[DetectedObject]]:
        observer = scene.render
        if not isinstance(observer, ThorObserver):
            raise SelrosError(f"detector ai2thor-metadata reads AI2-THOR's metadata and works only on scenes of the "
                              f"ai2thor environment; scene {scene.id} comes from elsewhere (use the visibility "
                              "detector or an image detector such as owlvit)")
        results = []
        for view in views:
            observation = observer.observe(view)
            results.append(detections_from_metadata(
                observation.objects, observation.boxes, observation.pixels, source=self.params.source,
                ignore_types=self.params.ignore_types, min_pixels=self.params.min_pixels))
        return results
