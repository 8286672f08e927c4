"""The offline reasoner's commonsense knowledge: object evidence and room priors from YAML files."""

from __future__ import annotations

import re
from functools import cached_property, lru_cache
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from selros_core import ROOM_TYPES, SelrosError
from selros_core.registry import describe_validation_error

RoomType = str


class ObjectKnowledge(BaseModel):
    """``objects``: name -> {room type: weight}; ``aliases``: other spelling -> entry name."""

    model_config = ConfigDict(extra="forbid")
    objects: dict[str, dict[RoomType, float]]
    aliases: dict[str, str] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check(self) -> "ObjectKnowledge":
        for name, weights in self.objects.items():
            unknown = set(weights) - set(ROOM_TYPES)
            if unknown:
                raise ValueError(f"object {name!r} names unknown room types {sorted(unknown)}; "
                                 f"valid: {', '.join(ROOM_TYPES)}")
        for alias, target in self.aliases.items():
            if target not in self.objects:
                raise ValueError(f"alias {alias!r} points to {target!r}, which is not an object entry")
        return self


class RoomKnowledge(BaseModel):
    """Priors about whole rooms: type shares, typical areas, counts per home, boundary kinds."""

    model_config = ConfigDict(extra="forbid")
    type_prior: dict[RoomType, float]
    typical_area_m2: dict[RoomType, float]
    area_log_sd: float = Field(gt=0)
    minimum_room_area_m2: float = Field(ge=0)
    count_probabilities: dict[RoomType, list[float]]
    boundary_log_odds: dict[str, float]

    @model_validator(mode="after")
    def _check(self) -> "RoomKnowledge":
        for field in ("type_prior", "typical_area_m2", "count_probabilities"):
            if set(getattr(self, field)) != set(ROOM_TYPES):
                raise ValueError(f"{field} must give exactly the room types {', '.join(ROOM_TYPES)}")
        missing = {"opening", "passage", "corner"} - set(self.boundary_log_odds)
        if missing:
            raise ValueError(f"boundary_log_odds lacks {sorted(missing)}")
        return self


class Knowledge:
    """Object evidence and room priors, with a cache of object-name lookups."""

    def __init__(self, objects: ObjectKnowledge, rooms: RoomKnowledge) -> None:
        self.objects = objects
        self.rooms = rooms
        self._lookups: dict[str, np.ndarray | None] = {}

    def weights(self, name: str) -> np.ndarray | None:
        """Evidence vector (in ROOM_TYPES order) of an object label, or None when it carries none."""
        if name not in self._lookups:
            self._lookups[name] = _weights_of(self.objects, normalise_object_name(name))
        return self._lookups[name]

    @cached_property
    def mean_weights(self) -> np.ndarray:
        """Mean evidence vector (ROOM_TYPES order) of the object entries: what a label drawn at random gives."""
        entries = self.objects.objects.values()
        return np.array([[entry.get(t, 0.0) for t in ROOM_TYPES] for entry in entries]).mean(axis=0)

    @cached_property
    def expected_home_area_m2(self) -> float:
        """Typical room areas times the expected number of rooms of each type: the area of a typical home."""
        rooms = self.rooms
        return float(sum(rooms.typical_area_m2[t] * sum(n * p for n, p in enumerate(rooms.count_probabilities[t]))
                         / sum(rooms.count_probabilities[t]) for t in ROOM_TYPES))

    def log_count_probability(self, room_type: str, count: int) -> float:
        """``log P(count rooms of this type)``; past the end of the list the probability keeps falling.

        Each count past the last listed one is less likely than the one before by the ratio of
        the list's last two entries (at most 1), so a home of ten kitchens is not as likely as
        one of three.
        """
        probabilities = self.rooms.count_probabilities[room_type]
        last = len(probabilities) - 1
        if count <= last or last == 0:
            return float(np.log(max(probabilities[min(count, last)], 1e-9)))
        fall = min(1.0, probabilities[last] / max(probabilities[last - 1], 1e-9))
        return float(np.log(max(probabilities[last] * fall ** (count - last), 1e-9)))


def normalise_object_name(name: str) -> str:
    """``'StoveBurner'`` -> ``'stove_burner'``, ``'Bath Mat'`` -> ``'bath_mat'``; LVIS names are kept."""
    name = name.strip()
    name = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name)
    name = re.sub(r"[\s\-]+", "_", name.lower())
    return name


def _weights_of(knowledge: ObjectKnowledge, key: str) -> np.ndarray | None:
    for candidate in (key, re.sub(r"_\(.*\)$", "", key)):
        candidate = knowledge.aliases.get(candidate, candidate)
        entry = knowledge.objects.get(candidate)
        if entry is not None:
            return np.array([entry.get(t, 0.0) for t in ROOM_TYPES], dtype=float)
    return None


def _read_yaml(paths: tuple[Path, ...], model: type[BaseModel]) -> BaseModel:
    """The model of the first file with each further file's fields laid over it (mappings updated)."""
    data = _yaml_mapping(paths[0])
    for path in paths[1:]:
        for key, value in _yaml_mapping(path).items():
            data[key] = {**data[key], **value} if isinstance(data.get(key), dict) and isinstance(value, dict) else value
    path = paths[-1]
    try:
        return model.model_validate(data)
    except ValidationError as error:
        raise SelrosError(f"knowledge file {path} is invalid: "
                          f"{describe_validation_error(error, model=model)}") from None


def _yaml_mapping(path: Path) -> dict:
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as error:
        raise SelrosError(f"cannot read knowledge file {path}: {error}") from None
    if not isinstance(data, dict):
        raise SelrosError(f"knowledge file {path} must be a mapping of fields, not {type(data).__name__}")
    return data


@lru_cache(maxsize=8)
def load_knowledge(objects_path: str = "", rooms_path: str = "") -> Knowledge:
    """The packaged knowledge files, or replacements given by path or by the name of a packaged variant.

    A path replaces the packaged file. A name without a path separator or suffix
    (``procthor``) lays the packaged ``knowledge/objects-<name>.yaml`` or
    ``knowledge/rooms-<name>.yaml``, which gives only what differs, over the packaged file.
    """
    return Knowledge(objects=_read_yaml(_knowledge_files("objects", objects_path), ObjectKnowledge),
                     rooms=_read_yaml(_knowledge_files("rooms", rooms_path), RoomKnowledge))


def _knowledge_files(kind: str, given: str) -> tuple[Path, ...]:
    """(file,) for the packaged file or a path; (packaged file, variant) for a named variant."""
    packaged = Path(str(resources.files("selros_semantic") / "knowledge"))
    base = packaged / f"{kind}.yaml"
    if not given:
        return (base,)
    if re.fullmatch(r"[A-Za-z0-9_-]+", given) and not Path(given).exists():
        variant = packaged / f"{kind}-{given}.yaml"
        if not variant.is_file():
            names = sorted(p.stem.removeprefix(f"{kind}-") for p in packaged.glob(f"{kind}-*.yaml"))
            raise SelrosError(f"no packaged {kind} knowledge named {given!r}; packaged variants: "
                              f"{', '.join(names) or 'none'} (or give the path of a YAML file)")
        return base, variant
    return (Path(given),)
