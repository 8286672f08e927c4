"""Release-like homes: the SeLRoS release's inputs, generated.

A home of the release is a ProcTHOR house whose map comes from AI2-THOR's
reachable positions, segmented by VRF, with a Detic list per segment. A
release-like home is a home of the simulator (or a ProcTHOR house) drawn the same
way (:mod:`.reachable`), segmented by this project's ``vrf`` segmenter, with
:mod:`.detic_like` lists. Two kinds, as in the release: ``02m`` like homes 01-10
(two to five rooms of usual size) and ``025m`` like homes 21-25 (four to seven small
rooms, corridors typed LivingRoom as ProcTHOR does). The room programs and sizes
of the kinds are chosen to match the dev homes' room counts and free areas, the vrf
params of each kind to match the authors' VRF on the dev homes (segments per room,
IoU and MSIoU of S).
"""

from __future__ import annotations

import copy
import zlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from selros_core import FREE, Scene, SelrosError
from selros_core.errors import collect_segmentation_warnings

from .detic_like import DeticLikeModel, model_of_kind, segment_lists
from .procthor import house_to_scene, iter_houses
from .reachable import ReachableGrid
from .simulator import generate_home

BASE_ROOMS = ("Kitchen", "LivingRoom", "Bedroom", "Bathroom")


@dataclass(frozen=True)
class HomeKind:
    """How the homes of one kind are drawn: room programs (weight, extra rooms) and the range of room scales."""

    programs: tuple[tuple[float, tuple[str, ...], tuple[str, ...]], ...]  # weight, rooms, rooms to drop
    extra_living: tuple[int, ...]  # further LivingRooms (corridors), drawn uniformly
    extra_other: tuple[str | None, ...]  # one further room, drawn uniformly
    room_scale: tuple[float, float]
    clutter: tuple[int, int]  # range of further small objects per room
    house_scale: tuple[float, float]  # range of the scale of a ProcTHOR house's floor plan (not its objects)
    # the vrf segmenter's params when the corpus uses it: all those that shape S, so that S keeps imitating the
    # authors' VRF when vrf's own defaults change (no learned merge: theirs over-segments; no split of open cells)
    vrf_params: dict[str, float | None]



HOME_KINDS: dict[str, HomeKind] = {
    "02m": HomeKind(programs=((0.6, (), ()), (0.2, (), ("Bedroom", "Bathroom")), (0.2, ("Bedroom",), ()),
                              (0.1, (), ("Bathroom",))),
                    extra_living=(0,), extra_other=(None,), room_scale=(0.55, 1.1), clutter=(0, 4), house_scale=(0.8, 1.0),
                    vrf_params={"min_room_area_m2": 0.5, "max_merge_area_m2": 2.0, "doorway_threshold": 0.05,
                                "min_cut_spacing_m": 0.4, "merge_border_fraction": 0.2, "merge_score_threshold": None,
                                "max_cell_opening_m": 0.0}),
    "025m": HomeKind(programs=((1.0, (), ()),), extra_living=(0, 1, 2, 2), extra_other=(None, "Bathroom", "Kitchen"),
                     room_scale=(0.3, 0.5), clutter=(4, 10), house_scale=(0.7, 0.85),
                     vrf_params={"min_room_area_m2": 0.4, "max_merge_area_m2": 1.5, "doorway_threshold": 0.04,
                                 "min_cut_spacing_m": 0.35, "merge_border_fraction": 0.35,
                                 "merge_score_threshold": None, "max_cell_opening_m": 0.0}),
}


def kind_of(name: str) -> HomeKind:
    """The :class:`HomeKind` named ``02m`` or ``025m``."""
    if name not in HOME_KINDS:
        raise SelrosError(f"release-like kind {name!r} is unknown; use one of {', '.join(HOME_KINDS)}")
    return HOME_KINDS[name]


def home_seed(seed: int, kind: str, index: int) -> int:
    """The simulator seed of home ``index`` of a corpus."""
    return zlib.crc32(f"release-like|{kind}|{seed}|{index}".encode())


def room_types(kind: HomeKind, rng: np.random.Generator) -> list[str]:
    """The room types of one home of a kind."""
    weights = np.array([weight for weight, _, _ in kind.programs])
    _, extra, dropped = kind.programs[int(rng.choice(len(weights), p=weights / weights.sum()))]
    rooms = [room for room in BASE_ROOMS if room not in dropped] + list(extra)
    rooms += ["LivingRoom"] * int(rng.choice(kind.extra_living))
    other = kind.extra_other[int(rng.integers(len(kind.extra_other)))]
    return rooms + ([other] if other else [])


SOURCES = ("simulator", "procthor", "mixed")
MIN_HOUSE_ROOMS = 2


@lru_cache(maxsize=4)
def house_pool(location: str) -> tuple[tuple[str, dict], ...]:
    """The ProcTHOR houses of a .json / .jsonl / .jsonl.gz file or a folder of them that have two rooms or more."""
    path = Path(location)
    if not path.exists():
        raise SelrosError(f"ProcTHOR houses {path} do not exist; give a .jsonl.gz file or a folder of house files")
    files = sorted(p for p in path.iterdir() if p.name.endswith((".json", ".jsonl", ".jsonl.gz"))) \
        if path.is_dir() else [path]
    pool = tuple((house_id, house) for file in files for house_id, house in iter_houses(file, on_bad_line=lambda *_: None)
                 if len(house.get("rooms") or []) >= MIN_HOUSE_ROOMS)
    if not pool:
        raise SelrosError(f"{path} holds no ProcTHOR house of {MIN_HOUSE_ROOMS} rooms or more")
    return pool


def transform_house(house: dict, swap: bool, flip_x: bool, flip_z: bool, scale: float,
                    shift: tuple[float, float]) -> dict:
    """A ProcTHOR house mirrored / turned (one of the eight symmetries of the square), its floor plan scaled
    and shifted; objects keep their sizes, doorways their widths.

    A point (x, z) becomes (z, x) with ``swap``, then is negated along x / z with
    ``flip_x`` / ``flip_z``, scaled by ``scale`` and shifted; object yaws follow.
    """
    def point(p: dict) -> None:
        x, z = (float(p["z"]), float(p["x"])) if swap else (float(p["x"]), float(p["z"]))
        x, z = -x if flip_x else x, -z if flip_z else z
        p["x"], p["z"] = x * scale + shift[0], z * scale + shift[1]

    def place(obj: dict) -> None:
        position, rotation = obj.get("position"), obj.get("rotation")
        if isinstance(position, dict) and "x" in position and "z" in position:
            point(position)
        if isinstance(rotation, dict) and "y" in rotation:
            yaw = 90.0 - float(rotation["y"]) if swap else float(rotation["y"])
            rotation["y"] = (-yaw if flip_x != flip_z else yaw) % 360.0
        for child in obj.get("children") or []:
            place(child)

    result = copy.deepcopy(house)
    for room in result.get("rooms") or []:
        for p in room.get("floorPolygon") or []:
            point(p)
    for wall in result.get("walls") or []:
        for p in wall.get("polygon") or []:
            point(p)
    for hole in (result.get("doors") or []) + (result.get("windows") or []):
        polygon = hole.get("holePolygon") or []
        if len(polygon) >= 2:  # along the wall from its first point: the centre scales, the width stays
            start, end = float(polygon[0]["x"]), float(polygon[1]["x"])
            offset = (start + end) / 2 * (scale - 1)
            polygon[0]["x"], polygon[1]["x"] = start + offset, end + offset
    for obj in result.get("objects") or []:
        place(obj)
    return result


def procthor_scene(index: int, kind: str, seed: int, location: str, resolution: float, grid: ReachableGrid,
                   furniture_in_map: bool) -> Scene:
    """Home ``index`` from a ProcTHOR house: the houses in turn, each time under another symmetry, scale and
    lattice offset."""
    pool = house_pool(location)
    house_id, house = pool[index % len(pool)]
    rng = np.random.default_rng(home_seed(seed, kind, index))
    symmetry = int(rng.integers(8))
    scale = float(rng.uniform(*kind_of(kind).house_scale))
    shift = tuple(float(v) for v in rng.integers(0, 2, 2) * grid.grid_size / 2)
    moved = transform_house(house, bool(symmetry & 1), bool(symmetry & 2), bool(symmetry & 4), scale, shift)
    scene = house_to_scene(moved, resolution=resolution, house_id=house_id, reachable=grid,
                           furniture_in_map=furniture_in_map)
    scene.meta["corpus_house"] = {"house": house_id, "symmetry": symmetry, "scale": round(scale, 3), "shift": shift}
    return scene


def home_source(source: str, index: int) -> str:
    """Where home ``index`` of a corpus of ``source`` comes from: mixed corpora take ProcTHOR houses for odd
    indices and simulator homes for even ones."""
    return "procthor" if source == "procthor" or (source == "mixed" and index % 2) else "simulator"


def simulated_home(kind: str, simulator_seed: int, resolution: float, grid: ReachableGrid,
                   furniture_in_map: bool) -> tuple[Scene, dict[str, Any]]:
    """A simulator home of a corpus kind (its room scale, clutter and room types drawn from ``simulator_seed``) and
    how it was drawn."""
    home_kind = kind_of(kind)
    rng = np.random.default_rng(simulator_seed)
    scale = float(rng.uniform(*home_kind.room_scale))
    clutter = int(rng.integers(home_kind.clutter[0], home_kind.clutter[1] + 1))
    scene = generate_home(simulator_seed, rooms=room_types(home_kind, rng), resolution=resolution,
                          reachable=grid, furniture_in_map=furniture_in_map, room_scale=scale, clutter=clutter)
    return scene, {"simulator_seed": simulator_seed, "room_scale": round(scale, 3), "clutter": clutter}


def corpus_home(index: int, kind: str = "025m", seed: int = 0, resolution: float = 0.02,
                segmenter: str = "vrf", segmenter_params: dict[str, Any] | None = None,
                detector: DeticLikeModel | None = None, furniture_in_map: bool = True,
                grid: ReachableGrid = ReachableGrid(), source: str = "simulator", houses: str = "") -> Scene:
    """Home ``index`` of a release-like corpus, with its segmentation S and a Detic-like list per segment.

    Parameters
    ----------
    index : int
        Which home; the same (index, kind, seed) gives the same home.
    kind : str
        ``02m`` or ``025m`` (see :data:`HOME_KINDS`).
    seed : int
        Seed of the corpus.
    resolution : float
        Metres per pixel of the map (the release: 0.02).
    segmenter, segmenter_params :
        The registered segmenter that gives S, and its params (default for ``vrf``: the
        kind's ``vrf_params``).
    detector : DeticLikeModel, optional
        Rates of the lists; default: the model fitted for ``kind``.
    furniture_in_map : bool
        Whether furniture blocks the reachable positions.
    grid : ReachableGrid
        Lattice and agent of the reachable-position map.
    source : str
        ``simulator``: a home of the simulator; ``procthor``: a house of ``houses`` (a
        ProcTHOR .jsonl.gz file or a folder of house files) under one of the eight
        symmetries, a scale of its floor plan and a lattice offset; ``mixed``: odd
        indices from ``houses``, even ones from the simulator.

    Returns
    -------
    Scene
        ``map`` (reachable cells), ``ground_truth``, ``world_objects``,
        ``segmentation`` (S) and ``objects`` (segment -> LVIS labels);
        ``meta["corpus"]`` names kind, seed, index and the simulator seed.
    """
    from selros_core import default_registry

    home_kind = kind_of(kind)
    if source not in SOURCES:
        raise SelrosError(f"release-like source {source!r} is unknown; use one of {', '.join(SOURCES)}")
    if home_source(source, index) == "procthor":
        if not houses:
            raise SelrosError(f"release-like source {source} needs the ProcTHOR houses: a .jsonl.gz file or a folder")
        scene = procthor_scene(index, kind, seed, houses, resolution, grid, furniture_in_map)
        origin = dict(scene.meta["corpus_house"])
    else:
        scene, origin = simulated_home(kind, home_seed(seed, kind, index), resolution, grid, furniture_in_map)
    scene.id = f"{kind}-{index:05d}"
    if segmenter_params is None:
        segmenter_params = dict(home_kind.vrf_params) if segmenter == "vrf" else {}
    plugin = default_registry().create("segmenter", segmenter, segmenter_params)
    labels, notes = collect_segmentation_warnings(plugin.segment, scene.map)
    labels = np.asarray(labels, dtype=np.int32)
    scene.skipped.extend(f"{segmenter}: {note}" for note in notes)
    labels[scene.map.cells != FREE] = 0
    scene.segmentation = labels
    scene.objects = segment_lists(scene, labels, detector or model_of_kind(kind), seed)
    scene.meta["corpus"] = {"kind": kind, "seed": seed, "index": index, "source": origin}
    return scene
