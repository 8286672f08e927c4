"""The scene a recipe's ``input:`` names: a map file or an environment, plus given stages."""

from __future__ import annotations

import json
from pathlib import Path

from . import mapio
from .errors import SelrosError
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
