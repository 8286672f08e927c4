"""A detector model whose object lists read like Detic's on the SeLRoS release.

Detic looks from a segment's viewpoint in four directions and lists LVIS names: many
of the objects of the viewer's room — the large, conspicuous ones (a bed, a toilet,
a sofa, a fridge) nearly always, hand-held things seldom — some of the rooms next to
it (through doorways and open plans), a few from farther away, a handful of labels
that every viewpoint of a home reports (fixtures, a small generic object of the home
seen in everything, a repeated false detection), parts of the house seen anywhere
(door knobs, handles) and a few things no home has. How conspicuous an object is
comes from its type (:func:`.lvis.salience_class`, knowledge); how much that
matters is a fitted rate. :func:`room_labels` draws such a list for
a viewer in one ground-truth room of a scene; the rates are a
:class:`DeticLikeModel`, fitted per kind of release home to the dev homes' lists by
:mod:`selros_environments.fit_detector` and shipped in ``detic_like.yaml``. Object
types become LVIS names through the knowledge of :mod:`.lvis`.
"""

from __future__ import annotations

import zlib
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from selros_core import DetectedObject, ObjectDetector, Scene, SelrosError, View

from .list_statistics import room_neighbours, segment_rooms
from .lvis import FIXTURES, HALLUCINATIONS, OBJECT_NAMES, visibility

MODELS_FILE = "detic_like.yaml"
KINDS = ("02m", "025m")
# where the labels that most viewpoints of a home report come from (fixed knowledge, not fitted)
HOME_WIDE_SOURCES = (("object", 0.5), ("fixture", 0.35), ("hallucination", 0.15))
SHARED_WORDS = 32  # fixtures and false detections a room's viewpoints can share; a viewpoint's later ones are its own


class DeticLikeModel(BaseModel):
    """Rates of the detector model for one kind of home (probabilities per viewpoint unless said otherwise)."""

    model_config = ConfigDict(extra="forbid")
    own_rate: float = Field(0.6, ge=0, le=1, description="an object of the viewer's room (of medium salience) "
                            "is reported")
    neighbour_rate: float = Field(0.25, ge=0, le=1, description="an object of a neighbouring room (of medium "
                                  "salience) is reported")
    far_rate: float = Field(0.05, ge=0, le=1, description="an object of any other room (of medium salience) is "
                            "reported")
    salience: float = Field(0.0, ge=0, le=4, description="how much more often a conspicuous object of the "
                            "viewer's room is reported: one of visibility v (lvis.SALIENCE_VISIBILITY) with "
                            "1 - (1 - own_rate) ** (v ** salience); 0: all alike")
    leak_salience: float = Field(0.0, ge=-4, le=4, description="the same for objects of other rooms (neighbour "
                                 "and far rates); negative: small things leak more than large ones")
    home_wide_labels: float = Field(6.0, ge=0, description="mean number of home-wide labels of a home")
    home_wide_rate: float = Field(0.8, ge=0, le=1, description="a home-wide label is reported")
    fixtures: float = Field(2.0, ge=0, description="mean number of fixture labels (door knobs, lamps, ...) per "
                            "viewpoint")
    hallucinations: float = Field(4.0, ge=0, description="mean number of labels from nowhere per viewpoint")
    room_agreement: float = Field(0.0, ge=0, le=1, description="the chance that a draw of a viewpoint (an object "
                                  "reported or not, a fixture, a false detection) is the one every viewpoint in its "
                                  "room shares: pieces of one room see the same things; 0: each draws alone")


class ModelsFile(BaseModel):
    """``detic_like.yaml``: a model per kind of home, and how it was fitted."""

    model_config = ConfigDict(extra="forbid")
    command: str = ""
    fitted_on: dict[str, list[str]] = Field(default_factory=dict)
    dev: dict[str, dict[str, float]] = Field(default_factory=dict)
    generated: dict[str, dict[str, float]] = Field(default_factory=dict)
    models: dict[str, DeticLikeModel]


@lru_cache(maxsize=8)
def load_models(path: str | None = None) -> ModelsFile:
    """The fitted models: ``path``, or the ``detic_like.yaml`` shipped with this package."""
    try:
        text = Path(path).read_text() if path else resources.files(__package__).joinpath(MODELS_FILE).read_text()
        return ModelsFile.model_validate(yaml.safe_load(text))
    except OSError as error:
        raise SelrosError(f"detector models file {path or MODELS_FILE} cannot be read ({error})") from None
    except (yaml.YAMLError, ValidationError) as error:
        raise SelrosError(f"detector models file {path or MODELS_FILE} is not a models file with 'models: "
                          f"{{kind: {{own_rate: ..., ...}}}}' ({error})") from None


def model_of_kind(kind: str, path: str | None = None) -> DeticLikeModel:
    """The fitted model of one kind of home ("02m" or "025m")."""
    models = load_models(path).models
    if kind not in models:
        raise SelrosError(f"the detector models file has no kind {kind!r}; its kinds are {', '.join(sorted(models))}")
    return models[kind]


def fitted_model(kind: str, path: str | None = None, overrides: dict[str, float] | None = None) -> DeticLikeModel:
    """The fitted model of a kind with some rates replaced.

    Raises
    ------
    SelrosError
        For an unknown kind or an override that is no valid rate.
    """
    fitted = model_of_kind(kind, path)
    try:
        return DeticLikeModel.model_validate({**fitted.model_dump(), **(overrides or {})})
    except ValidationError as error:
        raise SelrosError(f"detector overrides {overrides} are not valid rates of "
                          f"{', '.join(DeticLikeModel.model_fields)} ({error.errors()[0]['msg']})") from None


def object_types_by_room(scene: Scene) -> dict[int, list[str]]:
    """Ground-truth room id -> the types of the scene's objects standing in it (via ``meta["rooms"]``)."""
    room_ids = scene.meta.get("rooms") or {}
    by_room: dict[int, list[str]] = {}
    for obj in scene.world_objects:
        room = room_ids.get(obj.room or "", 0)
        if room:
            by_room.setdefault(room, []).append(obj.type)
    return by_room


def _names(object_type: str, rng: np.random.Generator) -> list[str]:
    """The LVIS names one report of an object includes."""
    _, names = OBJECT_NAMES.get(object_type, ((), ()))
    return [name for name, chance in names if rng.random() < chance]


def _report_and_names(rng: np.random.Generator, object_type: str) -> tuple[float, list[str]]:
    """One viewpoint's draw for an object: the number its report is decided by, and the names a report includes."""
    return rng.random(), _names(object_type, rng)


def report_rate(rate: float, object_type: str, salience: float) -> float:
    """The chance that one viewpoint reports an object: ``rate`` for a medium object, more for a conspicuous one."""
    return 1.0 - (1.0 - rate) ** (visibility(object_type) ** salience)


def draw_home_wide(types_by_room: dict[int, list[str]], model: DeticLikeModel, rng: np.random.Generator) -> list[str]:
    """The labels most viewpoints of one home report: object names of the home, fixtures, a false detection.

    An object's name becomes home-wide with a weight of one over its visibility: what a
    detector reports everywhere is a small generic thing, seldom a bed or a toilet.
    """
    count = int(rng.poisson(model.home_wide_labels))
    objects = [t for types in types_by_room.values() for t in types if t in OBJECT_NAMES]
    weights_of_objects = np.array([1.0 / visibility(t) for t in objects])
    sources, weights = zip(*HOME_WIDE_SOURCES)
    labels: list[str] = []
    for source in rng.choice(sources, size=count, p=np.array(weights) / sum(weights)):
        if source == "object" and objects:
            names = _names(str(rng.choice(objects, p=weights_of_objects / weights_of_objects.sum())), rng)
            if names:
                labels.append(names[0])
        elif source == "hallucination":
            labels.append(str(rng.choice(HALLUCINATIONS)))
        else:
            labels.append(str(rng.choice(FIXTURES)))
    return sorted(set(labels))


def room_labels(room: int, types_by_room: dict[int, list[str]], neighbours: dict[int, set[int]],
                home_wide: list[str], model: DeticLikeModel, rng: np.random.Generator,
                shared: np.random.Generator | None = None) -> list[str]:
    """One viewpoint's list: sorted LVIS names reported by a viewer standing in ground-truth room ``room``.

    Parameters
    ----------
    room : ground-truth room id of the viewer (0: in none)
    types_by_room : :func:`object_types_by_room` of the scene
    neighbours : ground-truth room id -> ids of the rooms next to it
    home_wide : :func:`draw_home_wide` of the home
    model : the rates
    rng : random numbers of this viewpoint (the list is reproducible from its state)
    shared : random numbers of the viewer's room, in the same state for every viewpoint of it
        (:func:`room_rng`); each draw is the room's with chance ``model.room_agreement``.
        None: every draw is the viewpoint's own.
    """
    def pick(draw, *args):
        # with shared draws the coin is thrown whatever the rates, so that one generator state gives the same
        # lists under any rates (fitting compares rates); without them the viewpoint's draws are as they were
        if shared is None:
            return draw(rng, *args)
        mine, theirs = draw(rng, *args), draw(shared, *args)
        return theirs if rng.random() < model.room_agreement else mine

    def words(pool: tuple[str, ...], mean: float) -> list[str]:
        count = int(rng.poisson(mean))
        if shared is None:
            return [str(word) for word in rng.choice(pool, size=count)]
        mine, theirs = rng.choice(pool, size=count), shared.choice(pool, size=SHARED_WORDS)
        return [str(theirs[i] if i < SHARED_WORDS and rng.random() < model.room_agreement else mine[i])
                for i in range(count)]

    near = neighbours.get(room, set())
    labels: set[str] = set()
    for other, types in sorted(types_by_room.items()):
        rate = model.own_rate if other == room else model.neighbour_rate if other in near else model.far_rate
        salience = model.salience if other == room else model.leak_salience
        for object_type in types:
            # the names are drawn whether or not the object is reported, so that the same
            # generator state gives the same draws under any rates (fitting compares rates)
            reported, names = pick(_report_and_names, object_type)
            if reported < report_rate(rate, object_type, salience):
                labels.update(names)
    labels.update(label for label in home_wide if pick(np.random.Generator.random) < model.home_wide_rate)
    labels.update(words(FIXTURES, model.fixtures))
    labels.update(words(HALLUCINATIONS, model.hallucinations))
    return sorted(labels)


def room_rng(seed: int, scene_id: str, room: int, model: DeticLikeModel | None = None) -> np.random.Generator | None:
    """The shared draws of the viewpoints in one ground-truth room.

    None for no room, and for a ``model`` whose viewpoints share nothing (its lists are then
    drawn as before room agreement existed); fitting passes no model, so that every rate is
    compared on the same draws.
    """
    if not room or (model is not None and model.room_agreement == 0):
        return None
    return scene_rng(seed, scene_id, "room", room)


def scene_rng(seed: int, scene_id: str, *keys: object) -> np.random.Generator:
    """A generator reproducible from a seed, a scene and further keys."""
    return np.random.default_rng(zlib.crc32("|".join(str(k) for k in (seed, scene_id, *keys)).encode()))


def segment_lists(scene: Scene, segmentation: np.ndarray, model: DeticLikeModel, seed: int = 0) -> dict[int, list[str]]:
    """A Detic-like list for every segment, seen from the ground-truth room the segment overlaps most.

    Raises
    ------
    SelrosError
        If the scene has no ground truth.
    """
    types_by_room, neighbours, home_wide = home_state(scene, model, seed)
    return {segment: room_labels(room, types_by_room, neighbours, home_wide, model,
                                 scene_rng(seed, scene.id, "segment", segment), room_rng(seed, scene.id, room, model))
            for segment, room in segment_rooms(segmentation, scene.ground_truth.labels).items()}


def home_state(scene: Scene, model: DeticLikeModel, seed: int) -> tuple[dict, dict, list[str]]:
    """What every list of a home draws from: object types per room, room neighbours, the home-wide labels.

    Raises
    ------
    SelrosError
        If the scene has no ground truth.
    """
    if scene.ground_truth is None:
        raise SelrosError(f"scene {scene.id!r} has no ground truth; the detic-like model needs its rooms")
    types_by_room = object_types_by_room(scene)
    neighbours = room_neighbours(scene.ground_truth.labels, scene.map.resolution)
    return types_by_room, neighbours, draw_home_wide(types_by_room, model, scene_rng(seed, scene.id, "home"))


class DeticLikeDetector(ObjectDetector):
    """Detic-like LVIS lists from the scene's objects: own room, neighbours, home-wide labels, false detections."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        kind: str = Field(default="025m", description="which fitted model: 02m (release homes 01-10) or 025m "
                          "(homes 21-25)")
        models: str = Field(default="", description="models file to use instead of the shipped detic_like.yaml")
        overrides: dict[str, float] = Field(default_factory=dict,
                                            description="rates replacing the fitted ones, e.g. {own_rate: 0.5}")
        seed: int = Field(default=0, description="seed of the model's draws")

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        self.model = fitted_model(self.params.kind, self.params.models or None, self.params.overrides)
        self._home: tuple[Scene, dict, dict, list[str]] | None = None  # the pipeline asks for one scene at a time

    def _home_state(self, scene: Scene) -> tuple[dict, dict, list[str]]:
        if self._home is None or self._home[0] is not scene:
            self._home = (scene, *home_state(scene, self.model, self.params.seed))
        return self._home[1], self._home[2], self._home[3]

    def detect(self, scene: Scene, views: list[View]) -> list[list[DetectedObject]]:
        """One list for the viewpoint of the views (their first position), spread over the views at random."""
        if not views:
            return []
        types_by_room, neighbours, home_wide = self._home_state(scene)
        view = views[0]
        rng = scene_rng(self.params.seed, scene.id, f"{view.x:.3f}", f"{view.y:.3f}")
        room = _room_at(scene, view.x, view.y)
        labels = room_labels(room, types_by_room, neighbours, home_wide, self.model, rng,
                             room_rng(self.params.seed, scene.id, room, self.model))
        per_view: list[list[DetectedObject]] = [[] for _ in views]
        for label in labels:
            per_view[int(rng.integers(len(views)))].append(DetectedObject(label=label))
        return per_view


def _room_at(scene: Scene, x: float, y: float, reach_m: float = 1.0) -> int:
    """Ground-truth room at a world point, or the nearest within ``reach_m``; 0 when none."""
    gt = scene.ground_truth.labels
    row, col = scene.map.world_to_pixel(x, y)
    reach = int(np.ceil(reach_m / scene.map.resolution))
    r0, c0 = max(row - reach, 0), max(col - reach, 0)
    window = gt[r0:row + reach + 1, c0:col + reach + 1]
    rows, cols = np.nonzero(window)
    if not len(rows):
        return 0
    nearest = np.argmin((rows + r0 - row) ** 2 + (cols + c0 - col) ** 2)
    return int(window[rows[nearest], cols[nearest]])
