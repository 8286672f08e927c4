"""YAML recipes: which plugin runs each stage, with which parameters, on which input."""

from __future__ import annotations

import copy
import math
import os
import re
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .errors import SelrosError
from .limits import check_document, parse_yaml, read_input_text
from .registry import describe_validation_error
from .types import ROOM_TYPES, room_type_of


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _shorthand(value: Any, key: str, model: type, expected: str) -> Any:
    """A plain string stands for ``{key: value}``; anything but a mapping is refused naming ``expected``."""
    if isinstance(value, str):
        return {key: value}
    if not isinstance(value, (dict, model)):
        raise ValueError(f"must be {expected}, got {value!r:.40}")
    return value


class StageConfig(_Strict):
    """A plugin by name and its parameters (validated against the plugin's own Params)."""

    name: str
    params: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="before")
    @classmethod
    def _name_alone(cls, value: Any) -> Any:
        """``segmenter: vrf`` is short for ``segmenter: {name: vrf}``."""
        return _shorthand(value, "name", cls, "a plugin name or {name: PLUGIN, params: {...}}")


class MapInput(_Strict):
    path: Path = Field(description="ROS map_server YAML, or PNG/PGM with a resolution")
    resolution: float | None = Field(default=None, gt=0, description="metres per pixel: needed for a PNG/PGM "
                                     "image; for a map YAML it replaces the YAML's resolution")

    @field_validator("path", mode="before")
    @classmethod
    def _named(cls, path: Any) -> Any:
        if isinstance(path, str) and not path.strip():
            raise ValueError("the map path is empty; give a map file (a map_server YAML, or a PNG/PGM with "
                             "input.map.resolution)")
        return path

    @model_validator(mode="before")
    @classmethod
    def _path_alone(cls, value: Any) -> Any:
        """``map: office.yaml`` is short for ``map: {path: office.yaml}``."""
        return _shorthand(value, "path", cls, "a map file path or {path: FILE, resolution: M}")


class GroundTruthInput(_Strict):
    labels: Path = Field(description="label or colour PNG of the true rooms")
    min_pixels: int = Field(300, ge=0, description="colours with fewer pixels are anti-aliasing noise")
    types: dict[int, str] = Field(default_factory=dict, description=f"room id -> type ({', '.join(ROOM_TYPES)})")

    @field_validator("types")
    @classmethod
    def _known_types(cls, types: dict[int, str]) -> dict[int, str]:
        unknown = {room: name for room, name in types.items() if room_type_of(name) not in ROOM_TYPES}
        if unknown:
            room, name = next(iter(unknown.items()))
            raise ValueError(f"room {room} has the type {name!r}; room types are {', '.join(ROOM_TYPES)}")
        return {room: room_type_of(name) for room, name in types.items()}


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
    headings: list[float] = Field(default_factory=lambda: [0.0, 90.0, 180.0, 270.0], min_length=1, max_length=360,
                                  description="view directions in degrees (at least one)")

    @field_validator("headings")
    @classmethod
    def _finite_headings(cls, headings: list[float]) -> list[float]:
        if not all(math.isfinite(h) for h in headings):
            raise ValueError("headings must be finite numbers of degrees")
        return headings
    assign: Literal["location", "viewpoint"] = Field(
        "location", description="location: a detection with a map position counts for the segment it stands in, "
                                "whichever viewpoint saw it (an object map); viewpoint: everything seen from a "
                                "segment's viewpoint counts for that segment (the paper's O_s). Detections without "
                                "a position always count for the segment they were seen from")


class Recipe(_Strict):
    """A whole pipeline. Stages set to null are skipped (no labeler: S' = S; no segmenter: the
    input must give the segmentation)."""

    name: str = Field("selros", description="names the output folder out/<name> (one folder name: letters, "
                                             "digits, '-', '_', '.', spaces)")
    description: str = ""
    input: InputConfig | None = None
    segmenter: StageConfig | None = Field(default_factory=lambda: StageConfig(name="vrf"))
    viewpoint: ViewpointConfig = Field(default_factory=ViewpointConfig)
    detector: StageConfig | None = Field(default_factory=lambda: StageConfig(name="visibility"))
    interpreter: StageConfig = Field(default_factory=lambda: StageConfig(name="room-info"))
    labeler: StageConfig | None = Field(default_factory=lambda: StageConfig(name="hierarchical"))
    backend: StageConfig = Field(default_factory=lambda: StageConfig(name="offline"))
    merger: StageConfig = Field(default_factory=lambda: StageConfig(name="adjacency"))
    fallback_labels: bool = Field(False, description="when the backend fails every request or none of its "
                                                     "answers labels a segment, keep the labeler's fallback labels "
                                                     "with a warning instead of failing the run")

    @field_validator("name")
    @classmethod
    def _folder_name(cls, name: str) -> str:
        if not FOLDER_NAME.fullmatch(name) or name.strip(".") == "":
            raise ValueError(f"{name!r} cannot name an output folder; use one folder name of letters, digits, "
                             "'-', '_', '.' or spaces, not starting with '.' or '-' (no '/', no '..')")
        return name


FOLDER_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\- ]{0,99}")


def _default_stage(key: str) -> StageConfig | None:
    """The stage a recipe runs when it leaves ``key`` out, if ``key`` is such a stage."""
    field = Recipe.model_fields.get(key)
    default = field.get_default(call_default_factory=True) if field is not None else None
    return default if isinstance(default, StageConfig) else None


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply ``dotted.key=value`` overrides (values parsed as YAML scalars) to a recipe dict."""
    for override in overrides:
        key, sep, raw = override.partition("=")
        shown = override if len(override) <= 80 else override[:77] + "..."
        if not sep or not key.strip():
            raise SelrosError(f"--set {shown!r} is not of the form dotted.key=value")
        try:
            value = yaml.safe_load(raw) if raw.strip() else ""
        except yaml.YAMLError:
            value = raw
        except RecursionError:
            raise SelrosError(f"--set {shown!r}: the value is nested too deeply") from None
        check_document(value, f"--set {key.strip()}")
        node = data
        parts = key.strip().split(".")
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part)
            stage = _default_stage(part) if depth == 0 else None
            if stage is not None and (part not in node or isinstance(child, str)):
                # a left-out stage runs its default plugin, and `segmenter: vrf` is short for {name: vrf}
                child = node[part] = {"name": child if isinstance(child, str) else stage.name}
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise SelrosError(f"--set {shown!r}: {'.'.join(parts[:depth + 1])} is a {type(child).__name__}, not a mapping")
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
    given = copy.deepcopy(data) if overrides else None
    data = apply_overrides(data, overrides or [])
    try:
        return Recipe.model_validate(data)
    except ValidationError as error:
        problems = describe_validation_error(error, model=Recipe).replace("\n", "\\n").replace("\r", "\\r")
        if len(problems) > 600:
            cut = problems.rfind("; ", 0, 600)
            problems = problems[:cut if cut > 0 else 600] + "; ... (and more; fix these first)"
        keys = [o.partition("=")[0].strip() for o in overrides or []]
        located = [(".".join(str(part) for part in item["loc"]), item) for item in error.errors()]
        overridden = [item for path, item in located for key in keys if path == key or path.startswith(key + ".")]
        if overridden or (overrides and _valid(given)):
            source += " with its --set overrides"
            if any(item["type"] == "string_type" for item in overridden):
                problems += " (--set values are read as YAML: quote a string, e.g. --set \"name='123'\")"
        raise SelrosError(f"{source} is invalid: {problems}") from None


def _valid(data: dict) -> bool:
    try:
        Recipe.model_validate(data)
    except ValidationError:
        return False
    return True


def load_recipe(path: str | os.PathLike, overrides: list[str] | None = None) -> Recipe:
    """Read and validate a recipe file; its name defaults to the file's stem."""
    path = Path(path)
    if not os.path.lexists(path):
        raise SelrosError(f"recipe {path} does not exist; give a YAML recipe file (see examples/)")
    data = parse_yaml(read_input_text(path, "recipe"), f"recipe {path}")
    if isinstance(data, dict):
        data.setdefault("name", path.stem)
    return parse_recipe(data, source=f"recipe {path}", overrides=overrides)
