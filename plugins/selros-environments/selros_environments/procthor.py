"""ProcTHOR houses read without AI2-THOR: house JSON -> occupancy map, ground truth and world objects.

A house (ProcTHOR house schema 1.0.0) has ``rooms`` (``roomType``, ``floorPolygon``
of x/z points in metres), ``walls`` (vertical polygons), ``doors`` (a hole in
``wall0``), and ``objects`` with ``assetId``, ``position``, ``rotation`` and
``children``. Footprints come from the assets' bounding boxes in the asset database
of the ``procthor`` distribution (``procthor/databases/asset-database.json``).
ProcTHOR's x/z floor plane becomes the map's x/y.
"""

from __future__ import annotations

import gzip
import importlib.util
import json
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np
from pydantic import Field
from selros_core import ROOM_TYPES, Environment, Scene, SelrosError, WorldObject

from .floorplan import FloorPlan, PlanRoom, plan_to_scene, polygon_problem, rectangle_footprint
from .reachable import MapRasterParams, ReachableGrid

ASSET_DATABASE_ENV = "SELROS_PROCTHOR_ASSET_DATABASE"
FALLBACK_SIZE_M = (0.5, 0.5, 0.5)


@dataclass(frozen=True)
class Asset:
    """What the reader needs of an asset: its object type and bounding-box size (x, y, z) in metres."""

    object_type: str
    size: tuple[float, float, float]


class AssetDatabase:
    """Asset id -> :class:`Asset`, with a guess for ids the database does not know."""

    def __init__(self, assets: dict[str, Asset]) -> None:
        self.assets = assets
        self._types_by_key = {t.lower(): t for t in {a.object_type for a in assets.values()}}
        sizes: dict[str, list[tuple[float, float, float]]] = {}
        for asset in assets.values():
            sizes.setdefault(asset.object_type, []).append(asset.size)
        self._typical_size = {t: tuple(float(v) for v in np.median(np.array(s), axis=0)) for t, s in sizes.items()}

    @classmethod
    def from_json(cls, data: Any) -> "AssetDatabase":
        """Build from the asset database's JSON: {object type: [{assetId, objectType, boundingBox}, ...]}."""
        assets: dict[str, Asset] = {}
        for entries in data.values():
            for entry in entries:
                box = entry["boundingBox"]
                size = (float(box["x"]), float(box["y"]), float(box["z"]))
                assets[entry["assetId"]] = Asset(entry["objectType"], size)
        return cls(assets)

    def lookup(self, asset_id: str) -> tuple[Asset, bool]:
        """The asset of an id, and whether the database knew it.

        An unknown id gets the object type guessed from its name ("Fancy_Sofa_3" ->
        "Sofa" when "Sofa" is a known type, else "FancySofa") and the typical size of
        that type, or 0.5 m each way.
        """
        known = self.assets.get(asset_id)
        if known is not None:
            return known, True
        object_type = self.guess_type(asset_id)
        return Asset(object_type, self._typical_size.get(object_type, FALLBACK_SIZE_M)), False

    def guess_type(self, asset_id: str) -> str:
        words = [w for w in re.split(r"[_\s\-|]+", asset_id) if w and not w.isdigit()]
        words = [w for w in words if w.lower() not in ("robothor", "procthor", "ithor")]
        for start in range(len(words)):
            for end in range(len(words), start, -1):
                key = "".join(words[start:end]).lower()
                if key in self._types_by_key:
                    return self._types_by_key[key]
        name = "".join(w[:1].upper() + w[1:] for w in words[:2])
        return name or "Object"


def find_asset_database() -> Path:
    """Where the ProcTHOR asset database is: ``$SELROS_PROCTHOR_ASSET_DATABASE``, else the installed ``procthor``."""
    override = os.environ.get(ASSET_DATABASE_ENV)
    if override:
        return Path(override)
    spec = importlib.util.find_spec("procthor")
    if spec is None or not spec.submodule_search_locations:
        raise SelrosError("the ProcTHOR asset database was not found: install the 'procthor' package "
                          f"(pip install procthor==0.0.1.dev2) or set {ASSET_DATABASE_ENV} to an asset-database.json")
    return Path(list(spec.submodule_search_locations)[0]) / "databases" / "asset-database.json"


@lru_cache(maxsize=4)
def load_asset_database(path: str | None = None) -> AssetDatabase:
    """Read an asset database (default: :func:`find_asset_database`)."""
    location = Path(path) if path else find_asset_database()
    try:
        data = json.loads(location.read_text())
    except FileNotFoundError:
        raise SelrosError(f"the ProcTHOR asset database {location} does not exist; expected the "
                          "procthor package's databases/asset-database.json") from None
    except (OSError, ValueError) as error:
        raise SelrosError(f"the ProcTHOR asset database {location} is not readable JSON ({error})") from None
    try:
        return AssetDatabase.from_json(data)
    except (AttributeError, KeyError, TypeError, ValueError) as error:
        raise SelrosError(f"{location} is not a ProcTHOR asset database: expected {{object type: [{{assetId, "
                          f"objectType, boundingBox}}]}} ({type(error).__name__}: {error})") from None


UNREADABLE = (KeyError, TypeError, ValueError, AttributeError, IndexError)


def _xz(point: Any) -> tuple[float, float]:
    x, z = float(point["x"]), float(point["z"])
    if not (np.isfinite(x) and np.isfinite(z)):
        raise ValueError("non-finite coordinate")
    return x, z


def _entries(container: Any, key: str, where: str, skipped: list[str]) -> list:
    """``container[key]`` when it is a list; an absent key is an empty list, anything else is reported."""
    value = container.get(key) if isinstance(container, dict) else None
    if value is None:
        return []
    if not isinstance(value, list):
        skipped.append(f"{where}{key} is a {type(value).__name__}, not a list; left out")
        return []
    return value


def _floor_segment(wall: dict) -> np.ndarray:
    """The wall's segment on the floor: its lowest two distinct points, in polygon order."""
    points = wall["polygon"]
    floor_y = min(float(p["y"]) for p in points)
    if not np.isfinite(floor_y):
        raise ValueError("non-finite height")
    ends: list[tuple[float, float]] = []
    for point in points:
        if abs(float(point["y"]) - floor_y) < 1e-6 and _xz(point) not in ends:
            ends.append(_xz(point))
    if len(ends) < 2:
        raise ValueError("its polygon has fewer than two distinct floor points")
    return np.array(ends[:2])


def _read_rooms(house: dict, skipped: list[str]) -> list[PlanRoom]:
    rooms = []
    for index, room in enumerate(_entries(house, "rooms", "", skipped)):
        key = str(room.get("id", f"room#{index}")) if isinstance(room, dict) else f"room#{index}"
        if not isinstance(room, dict) or not room.get("floorPolygon"):
            skipped.append(f"{key}: no floorPolygon; room left out")
            continue
        try:
            polygon = np.array([_xz(p) for p in room["floorPolygon"]], dtype=float)
        except UNREADABLE:
            skipped.append(f"{key}: floorPolygon points need numeric x and z; room left out")
            continue
        problem = polygon_problem(polygon)
        if problem:
            skipped.append(f"{key}: floorPolygon {problem}; room left out")
            continue
        room_type = str(room.get("roomType", ""))
        if room_type not in ROOM_TYPES:
            skipped.append(f"{key}: room type {room_type!r} is none of {', '.join(ROOM_TYPES)}; its floor is in "
                           "the map but not in the ground truth")
        rooms.append(PlanRoom(key, room_type, polygon))
    return rooms


def _read_walls(house: dict, rooms: list[PlanRoom],
                skipped: list[str]) -> tuple[list[np.ndarray], dict[str, np.ndarray]]:
    walls: list[np.ndarray] = []
    by_id: dict[str, np.ndarray] = {}
    for wall in _entries(house, "walls", "", skipped):
        wall_id = str(wall.get("id", "?")) if isinstance(wall, dict) else "?"
        try:
            segment = _floor_segment(wall)
        except UNREADABLE as error:
            skipped.append(f"wall {wall_id}: unreadable polygon ({error}); wall left out")
            continue
        walls.append(segment)
        by_id[wall_id] = segment
    if not walls:
        walls = [np.array([room.polygon[i], room.polygon[(i + 1) % len(room.polygon)]])
                 for room in rooms for i in range(len(room.polygon))]
    return walls, by_id


def _read_doors(house: dict, walls: dict[str, np.ndarray], skipped: list[str]) -> list[np.ndarray]:
    openings = []
    for door in _entries(house, "doors", "", skipped):
        door_id = str(door.get("id", "?")) if isinstance(door, dict) else "?"
        if isinstance(door, dict) and door.get("openness") == 0:
            continue  # a closed door (ProcTHOR's front doors): the wall stays
        try:
            segment = walls.get(str(door["wall0"]))
            if segment is None:
                skipped.append(f"door {door_id}: its wall0 {door['wall0']!r} is not among the walls; door left out")
                continue
            start, end = sorted(float(p["x"]) for p in door["holePolygon"][:2])
        except UNREADABLE:
            skipped.append(f"door {door_id}: needs wall0 and a holePolygon of two points; door left out")
            continue
        direction = segment[1] - segment[0]
        length = float(np.hypot(*direction))
        if length == 0 or not start < end:
            skipped.append(f"door {door_id}: empty hole; door left out")
            continue
        unit = direction / length
        openings.append(np.array([segment[0] + unit * max(start, 0.0), segment[0] + unit * min(end, length)]))
    return openings


def _read_objects(entries: list, assets: AssetDatabase, robot_height: float, skipped: list[str],
                  on_floor: bool = True) -> list[WorldObject]:
    objects: list[WorldObject] = []
    for entry in entries:
        if not isinstance(entry, dict):
            skipped.append(f"object entry {entry!r} is not an object; left out")
            continue
        object_id = str(entry.get("id", "?"))
        asset_id = str(entry.get("assetId", ""))
        try:
            x, y_up, z = (float(entry["position"][k]) for k in ("x", "y", "z"))
            yaw = float((entry.get("rotation") or {}).get("y", 0.0))
            if not np.isfinite([x, y_up, z, yaw]).all():
                raise ValueError("non-finite")
        except UNREADABLE:
            skipped.append(f"object {object_id} ({asset_id}): no numeric position and rotation; left out with its "
                           "children")
            continue
        asset, known = assets.lookup(asset_id)
        if not known:
            skipped.append(f"object {object_id}: unknown asset id {asset_id!r}; guessed type {asset.object_type!r} "
                           f"and a {asset.size[0]:.2f} x {asset.size[2]:.2f} m footprint")
        size_x, size_y, size_z = asset.size
        bottom = y_up - size_y / 2.0
        footprint = rectangle_footprint(x, z, size_x, size_z, yaw)
        objects.append(WorldObject(
            id=object_id, type=asset.object_type, x=x, y=z,
            footprint=[tuple(p) for p in footprint.round(4).tolist()], height=size_y,
            obstacle=on_floor and bottom < robot_height))
        children = _entries(entry, "children", f"object {object_id}: ", skipped)
        objects.extend(_read_objects(children, assets, robot_height, skipped, on_floor=False))
    return objects


def house_to_scene(house: dict, resolution: float = 0.02, house_id: str = "house", wall_thickness: float = 0.1,
                   robot_height: float = 0.5, assets: AssetDatabase | None = None,
                   reachable: ReachableGrid | None = None, furniture_in_map: bool = True) -> Scene:
    """Convert one ProcTHOR house into a Scene.

    Parameters
    ----------
    house : dict
        A parsed ProcTHOR house.
    resolution : float
        Metres per pixel of the map (the paper uses 0.02).
    house_id : str
        The scene's id.
    wall_thickness : float
        Walls are drawn this thick, in metres (ProcTHOR walls are planes).
    robot_height : float
        Top-level objects whose underside is lower than this are obstacles (furniture);
        higher ones (paintings, wall-mounted televisions) and objects standing on
        other objects are not.
    assets : AssetDatabase, optional
        Default: the installed ProcTHOR asset database.
    reachable : ReachableGrid, optional
        Draw the map from AI2-THOR-like reachable positions (see :func:`.floorplan.plan_to_scene`).
    furniture_in_map : bool
        Whether furniture blocks the map (the objects are in the scene either way).

    Returns
    -------
    Scene
        Map, ground truth (rooms of the four types), every object and child as a
        world object with its room; ``skipped`` lists what could not be used (rooms
        without a usable floor polygon, rooms of other types, unknown assets,
        objects outside every room, unreadable walls or doors).

    Raises
    ------
    SelrosError
        If ``house`` is not a house or has no usable room at all.
    """
    if not isinstance(house, dict):
        raise SelrosError(f"house {house_id!r} is a {type(house).__name__}, not a ProcTHOR house object "
                          "(a JSON object with rooms, walls, doors and objects)")
    assets = assets or load_asset_database()
    skipped: list[str] = []
    rooms = _read_rooms(house, skipped)
    walls, walls_by_id = _read_walls(house, rooms, skipped)
    openings = _read_doors(house, walls_by_id, skipped)
    objects = _read_objects(_entries(house, "objects", "", skipped), assets, robot_height, skipped)
    plan = FloorPlan(rooms=rooms, walls=walls, openings=openings, objects=objects, skipped=skipped)
    metadata = house.get("metadata")
    meta = {"source": "procthor", "room_spec": metadata.get("roomSpecId") if isinstance(metadata, dict) else None}
    return plan_to_scene(plan, house_id, resolution=resolution, wall_thickness=wall_thickness, meta=meta,
                         reachable=reachable, furniture_in_map=furniture_in_map)


def _stem(path: Path) -> str:
    name = path.name
    for suffix in (".jsonl.gz", ".json.gz", ".jsonl", ".json"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return path.stem


def iter_houses(path: str | os.PathLike,
                on_bad_line: Callable[[str, SelrosError], None] | None = None) -> Iterator[tuple[str, dict]]:
    """Yield ``(house id, house)`` for a house JSON file (one house) or a JSONL / JSONL.gz file (one per line).

    Ids are the file's stem for a JSON file and ``<stem>-<line index from 0>`` for JSONL.
    With ``on_bad_line``, a JSONL line that is not a JSON object is passed to it (house id,
    error) and skipped, and the other houses are still read.

    Raises
    ------
    SelrosError
        If the file is missing or (without ``on_bad_line``) a line is not JSON.
    """
    location = Path(path)
    if not location.is_file():
        raise SelrosError(f"ProcTHOR house file {location} does not exist; expected a .json, .jsonl or .jsonl.gz file")
    stem = _stem(location)
    opener = gzip.open if location.name.endswith(".gz") else open
    try:
        with opener(location, "rt", encoding="utf-8") as handle:
            if location.name.endswith((".jsonl", ".jsonl.gz")):
                for index, line in enumerate(handle):
                    if not line.strip():
                        continue
                    try:
                        house = _parse(line, f"{location} line {index + 1}")
                    except SelrosError as error:
                        if on_bad_line is None:
                            raise
                        on_bad_line(f"{stem}-{index}", error)
                        continue
                    yield f"{stem}-{index}", house
            else:
                yield stem, _parse(handle.read(), str(location))
    except (OSError, EOFError, UnicodeDecodeError) as error:
        raise SelrosError(f"{location} could not be read ({error}); expected UTF-8 JSON, optionally gzipped") from None


def _parse(text: str, where: str) -> dict:
    try:
        return json.loads(text)
    except (ValueError, RecursionError) as error:
        raise SelrosError(f"{where} is not valid JSON ({error}); expected one ProcTHOR house object") from None


def load_house(path: str | os.PathLike, index: int = 0, **options: Any) -> Scene:
    """The Scene of the house at line ``index`` (0-based) of a JSONL file, or of a JSON file (index 0)."""
    count = 0
    for house_id, house in iter_houses(path):
        if count == index:
            return house_to_scene(house, house_id=house_id, **options)
        count += 1
    raise SelrosError(f"{path} has {count} house(s); index {index} is not among 0 to {count - 1}")


class ProcthorHouse(Environment):
    """One ProcTHOR house from a JSON / JSONL / JSONL.gz file, read without AI2-THOR."""

    class Params(MapRasterParams):
        path: str = Field(default="", description="house file: .json (one house), .jsonl or .jsonl.gz (one per line)")
        index: int = Field(default=0, ge=0, description="0-based house (line) index in a JSONL file")
        resolution: float = Field(default=0.02, gt=0, description="metres per pixel of the map")
        wall_thickness: float = Field(default=0.1, gt=0, le=0.5, description="wall thickness in metres")
        robot_height: float = Field(
            default=0.5, gt=0, description="objects whose underside is higher than this (metres) are not obstacles")
        asset_database: str = Field(
            default="", description="asset-database.json to use; default: the installed procthor package's")

    def load(self) -> Scene:
        p = self.params
        if not p.path:
            raise SelrosError("the procthor environment needs params.path: a ProcTHOR .json, .jsonl or .jsonl.gz file")
        assets = load_asset_database(p.asset_database or None)
        return load_house(p.path, p.index, resolution=p.resolution, wall_thickness=p.wall_thickness,
                          robot_height=p.robot_height, assets=assets, reachable=p.reachable_grid(),
                          furniture_in_map=p.furniture_in_map)
