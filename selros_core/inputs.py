"""The scene a recipe's ``input:`` names: a map file or an environment, plus given stages."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import mapio
from .checks import object_label
from .errors import SelrosError, short_repr
from .limits import parse_json, read_input_text
from .recipe import InputConfig
from .registry import Registry, default_registry
from .types import GroundTruth, Scene


def load_scene(source: InputConfig, registry: Registry | None = None) -> Scene:
    """The scene a recipe's ``input:`` describes: a map file or an environment, plus given stages."""
    registry = registry or default_registry()
    if source.environment is not None:
        environment = registry.create("environment", source.environment.name, source.environment.params,
                                      where="input.environment.params")
        scene = environment.load()
        if not isinstance(scene, Scene):
            raise SelrosError(f"environment {source.environment.name!r} returned {type(scene).__name__}; an "
                              "environment's load() must return a selros_core.Scene")
    else:
        scene = Scene(id=Path(source.map.path).stem, map=mapio.load_map(source.map.path, source.map.resolution))
    if source.segmentation is not None:
        labels = mapio.read_label_image(source.segmentation)
        if labels.shape != scene.map.shape:
            raise SelrosError(f"input.segmentation {source.segmentation} is {labels.shape[1]}x{labels.shape[0]} "
                              f"pixels but the map is {scene.map.shape[1]}x{scene.map.shape[0]}")
        scene.segmentation = labels
    if source.objects is not None:
        scene.objects = read_objects(Path(source.objects), scene.skipped)
    if source.ground_truth is not None:
        gt = mapio.read_label_image(source.ground_truth.labels, min_pixels=source.ground_truth.min_pixels)
        if gt.shape != scene.map.shape:
            raise SelrosError(f"input.ground_truth {source.ground_truth.labels} is {gt.shape[1]}x{gt.shape[0]} "
                              f"pixels but the map is {scene.map.shape[1]}x{scene.map.shape[0]}")
        absent = sorted(set(source.ground_truth.types) - set(np.unique(gt).tolist()))
        if absent:
            scene.skipped.append(f"input.ground_truth.types: ignored the types of rooms {absent[:8]}, which "
                                 f"{source.ground_truth.labels} does not have")
        types = {room: kind for room, kind in source.ground_truth.types.items() if room not in absent}
        scene.ground_truth = GroundTruth(labels=gt, types=types)
    return scene


def read_objects(path: Path, ignored: list[str] | None = None) -> dict[int, list[str]]:
    """Read given object lists: JSON ``{"<segment id>": ["label", ...]}``.

    Entries that are not of this form are left out and described in ``ignored``: a key
    that is not a segment id, a value that is not a list, a list item that is not a
    non-empty string. A single string is read as a list of that one label.
    """
    where = f"object list {path}"
    data = parse_json(read_input_text(path, "object list"), where)
    if not isinstance(data, dict):
        raise SelrosError(f"{path} must be JSON of the form {{\"1\": [\"bed\", \"lamp\"], ...}} "
                          f"(segment id -> list of object labels), not a {type(data).__name__}")
    objects: dict[int, list[str]] = {}
    problems: list[str] = []
    notes: list[str] = []
    for key, labels in data.items():
        segment = int(key.strip()) if key.strip().isdecimal() and len(key.strip()) <= 9 else 0
        if segment < 1:
            problems.append(f"key {short_repr(key, 40)} (not a segment id)")
            continue
        if isinstance(labels, str):
            notes.append(f"segment {key}: {short_repr(labels, 40)} is a string, read as a list of one label")
            labels = [labels]
        if not isinstance(labels, list):
            problems.append(f"segment {key}: {short_repr(labels, 40)} (not a list of labels)")
            continue
        kept = [name for name in (object_label(label) for label in labels if isinstance(label, str)) if name]
        if len(kept) < len(labels):
            problems.append(f"segment {key}: {len(labels) - len(kept)} items that are not non-empty strings")
        objects.setdefault(segment, []).extend(kept)
    if ignored is not None:
        for lead, found in (("ignored ", problems), ("", notes)):
            if found:
                ignored.append(f"{where}: {lead}" + "; ".join(found[:5]) + (" ..." if len(found) > 5 else ""))
    return objects
