"""YAML recipes: which plugin runs each stage, with which parameters, on which input."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from .errors import SelrosError
from .registry import describe_validation_error


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class StageConfig(_Strict):
    """A plugin by name and its parameters (validated against the plugin's own Params)."""

    name: str
    params: dict[str, Any] = Field(default_factory=dict)


class MapInput(_Strict):
    path: Path = Field(description="ROS map_server YAML, or PNG/PGM with a resolution")
    resolution: float | None = Field(default=None, gt=0, description="metres per pixel (images only)")


class GroundTruthInput(_Strict):
    labels: Path = Field(description="label or colour PNG of the true rooms")
    min_pixels: int = Field(300, ge=0, description="colours with fewer pixels are anti-aliasing noise")
    types: dict[int, str] = Field(default_factory=dict, description="room id -> type")


class InputConfig(_Strict):
    """Where the home comes from: a map file or an environment plugin, plus optional given stages."""

    map: MapInput | None = None
    environment: StageConfig | None = None
    segmentation: Path | None = Field(default=None, description="start from this label image S")
    objects: Path | None = Field(default=None, description="JSON {segment id: [object labels]}")
    ground_truth: GroundTruthInput | None = None

    @model_validator(mode="after")
    def _one_source(self) -> "InputConfig":
        if (self.map is None) == (self.environment is None):
            raise ValueError("give exactly one of input.map or input.environment")
        return self


class ViewpointConfig(_Strict):
    method: Literal["inside", "mean"] = Field(
        "inside", description="inside: distance-transform maximum (always in the segment); mean: paper's pixel mean")
    headings: list[float] = Field(default_factory=lambda: [0.0, 90.0, 180.0, 270.0],
                                  description="view directions in degrees")
    assign: Literal["location", "viewpoint"] = Field(
        "location", description="location: a detection with a map position counts for the segment it stands in, "
                                "whichever viewpoint saw it (an object map); viewpoint: everything seen from a "
                                "segment's viewpoint counts for that segment (the paper's O_s). Detections without "
                                "a position always count for the segment they were seen from")


class Recipe(_Strict):
    """A whole pipeline. Stages set to null are skipped (no labeler: S' = S; no segmenter: the
    input must give the segmentation)."""

    name: str = "selros"
    description: str = ""
    input: InputConfig | None = None
    segmenter: StageConfig | None = Field(default_factory=lambda: StageConfig(name="vrf"))
    viewpoint: ViewpointConfig = Field(default_factory=ViewpointConfig)
    detector: StageConfig | None = Field(default_factory=lambda: StageConfig(name="visibility"))
    interpreter: StageConfig = Field(default_factory=lambda: StageConfig(name="room-info"))
    labeler: StageConfig | None = Field(default_factory=lambda: StageConfig(name="hierarchical"))
    backend: StageConfig = Field(default_factory=lambda: StageConfig(name="offline"))
    merger: StageConfig = Field(default_factory=lambda: StageConfig(name="adjacency"))


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply ``dotted.key=value`` overrides (values parsed as YAML scalars) to a recipe dict."""
    for override in overrides:
        key, sep, raw = override.partition("=")
        if not sep or not key.strip():
            raise SelrosError(f"--set {override!r} is not of the form dotted.key=value")
        try:
            value = yaml.safe_load(raw) if raw.strip() else ""
        except yaml.YAMLError:
            value = raw
        node = data
        parts = key.strip().split(".")
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise SelrosError(f"--set {override!r}: {'.'.join(parts[:depth + 1])} is {child!r}, not a mapping")
            node = child
        node[parts[-1]] = value
    return data


def parse_recipe(data: Any, source: str = "recipe", overrides: list[str] | None = None) -> Recipe:
    """Validate a recipe dict; errors name the dotted path of every bad field."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise SelrosError(f"{source} must be a YAML mapping of stages (segmenter, detector, ...), "
                          f"got {type(data).__name__}")
    data = apply_overrides(data, overrides or [])
    try:
        return Recipe.model_validate(data)
    except ValidationError as error:
        raise SelrosError(f"{source} is invalid: {describe_validation_error(error, model=Recipe)}") from None


def load_recipe(path: str | os.PathLike, overrides: list[str] | None = None) -> Recipe:
    """Read and validate a recipe file; its name defaults to the file's stem."""
    path = Path(path)
    if not path.is_file():
        raise SelrosError(f"recipe {path} does not exist; give a YAML recipe file (see examples/)")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise SelrosError(f"recipe {path} is not valid YAML: {error}") from None
    if isinstance(data, dict):
        data.setdefault("name", path.stem)
    return parse_recipe(data, source=f"recipe {path}", overrides=overrides)
