"""Reader of the SeLRoS authors' release layout (the 30 ProcTHOR homes of the paper).

Layout of a release directory (``NN`` is a two-digit home id)::

    vrf/NN_segmented.png                          VRF segmentation, one BGR colour per segment
    vrf/NN_bgr_centers.txt                        centre (metres) and colour of each segment
    object_information/NN_segmented_with_object_list.txt
    ground_truth/NN_ground_truth.png              one colour per real room, anti-aliased edges
    selros/NN_output.png                          the authors' SeLRoS output (optional)
    room_types.json                               {"NN": [{"rgb": [r, g, b], "type": ...}]} (optional)

In the VRF image black is not free space, white is free space no segment covers
and small pure-blue (BGR 255, 0, 0) dots mark segment centres. ``Room 00k`` of the
object list is the k-th colour of the centres file that occurs in the image.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage

from selros_core import DatasetReader, GroundTruth, OccupancyMap, Scene, SelrosError
from selros_core import mapio
from selros_core.mapio import color_of_labels, labels_from_colors

CENTRE_DOT_BGR = (255, 0, 0)
WHITE_BGR = (255, 255, 255)

_ROOM_LINE = re.compile(
    r"^Room\s+(?P<number>\d+)\s*-\s*Area:\s*(?P<area>[\d.]+)\s*%.*?"
    r"length and width:\s*\((?P<length>[\d.]+),\s*(?P<width>[\d.]+)\)\s*,\s*"
    r"Adjacent to:\s*(?P<adjacent>.*?)\s*,\s*Observed Object\s*=\s*\{(?P<objects>[^}]*)\}?\s*$")
# homes 01-20 write ``color [B: 134, G: 137, R: 28]``, homes 21-30 ``color [[B: 43, G: 149, R: 214]]``
_CENTRE_LINE = re.compile(
    r"^Room\s*#\s*(?P<number>\d+)\s*,\s*center\s*\[\s*(?P<x>-?[\d.]+)\s*,\s*(?P<y>-?[\d.]+)\s*\]\s*,\s*"
    r"color\s*(?P<open>\[\s*\[?)\s*B:\s*(?P<b>\d+)\s*,\s*G:\s*(?P<g>\d+)\s*,\s*R:\s*(?P<r>\d+)\s*"
    r"(?P<close>\]\s*\]?)\s*$")
_MAP_SIZE_LINE = re.compile(r"^Entire Map's size is\s*\(\s*(?P<a>[\d.]+)\s*,\s*(?P<b>[\d.]+)\s*\)\s*$")


@dataclass
class ListedRoom:
    """One ``Room 00k`` line of an object-list file."""

    number: int
    area_pct: float
    length_m: float
    width_m: float
    adjacent: list[int] = field(default_factory=list)
    objects: list[str] = field(default_factory=list)


@dataclass
class ObjectList:
    """An object-list file: its rooms and the map size of its first line.

    ``map_size_m`` is the two figures as written; the release gives width, height
    in some homes and height, width in others (see :func:`map_size_matches`).
    """

    rooms: dict[int, ListedRoom]
    map_size_m: tuple[float, float] | None = None


@dataclass
class Centre:
    """One line of a ``NN_bgr_centers.txt`` file."""

    number: int
    x: float
    y: float
    bgr: tuple[int, int, int]


def parse_object_list(path: str | Path) -> ObjectList:
    """Parse an object-list file of the release.

    Copes with the release's quirks: a line whose closing brace is missing,
    ``Adjacent to: No adjacent rooms`` and a map size written in either order.

    Parameters
    ----------
    path : path of ``NN_segmented_with_object_list.txt``

    Returns
    -------
    :class:`ObjectList`: room number (the ``k`` of ``Room 00k``) -> :class:`ListedRoom`,
    and the map size of the ``Entire Map's size is (a, b)`` line when there is one.

    Raises
    ------
    SelrosError
        If the file is missing, a ``Room`` or map-size line cannot be read, or a room is listed
        twice (naming the line).
    """
    path = Path(path)
    if not path.is_file():
        raise SelrosError(f"object list {path} does not exist")
    listed = ObjectList(rooms={})
    first_line: dict[int, int] = {}
    for line_number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
        line = line.strip()
        if line.startswith("Entire"):
            size = _MAP_SIZE_LINE.match(line)
            if size is None:
                raise SelrosError(f"{path} line {line_number} is not a map-size line of the form "
                                  "\"Entire Map's size is (14.1, 10.1)\"")
            listed.map_size_m = (float(size["a"]), float(size["b"]))
            continue
        if not line.startswith("Room"):
            continue
        match = _ROOM_LINE.match(line)
        if match is None:
            raise SelrosError(f"{path} line {line_number} is not a room line of the form 'Room 001 - Area: "
                              "9.5 % in entire map, Approximate length and width: (5.4, 1.8), Adjacent to: "
                              "Room 007, Observed Object = {bed, ...}'")
        adjacent = [int(n) for n in re.findall(r"Room\s+(\d+)", match["adjacent"])]
        objects = [name.strip() for name in match["objects"].split(",") if name.strip()]
        number = int(match["number"])
        if number in listed.rooms:
            raise SelrosError(f"{path} line {line_number} lists Room {number:03d} a second time (line "
                              f"{first_line[number]}); each room of an object list must have one line")
        first_line[number] = line_number
        listed.rooms[number] = ListedRoom(number, float(match["area"]), float(match["length"]),
                                          float(match["width"]), adjacent, objects)
    return listed


def map_size_matches(map_size_m: tuple[float, float], shape: tuple[int, int], resolution: float,
                     tolerance_m: float = 0.1) -> bool:
    """Whether a written map size is the image's, as width, height or as height, width."""
    height, width = shape[0] * resolution, shape[1] * resolution
    a, b = map_size_m
    return any(abs(a - x) <= tolerance_m and abs(b - y) <= tolerance_m for x, y in ((width, height), (height, width)))


def parse_centres(path: str | Path) -> list[Centre]:
    """Parse a ``NN_bgr_centers.txt`` file: one ``Room #k, center [x, y], color [B: b, G: g, R: r]`` per line.

    The colour may also be written in double brackets, ``color [[B: b, G: g, R: r]]`` (homes 21-30).
    """
    path = Path(path)
    if not path.is_file():
        raise SelrosError(f"centres file {path} does not exist")
    centres = []
    for line_number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
        if not line.strip():
            continue
        match = _CENTRE_LINE.match(line.strip())
        if match is None or match["open"].count("[") != match["close"].count("]"):
            raise SelrosError(f"{path} line {line_number} is not of the form "
                              "'Room #1, center [11.68, 5.06], color [B: 134, G: 137, R: 28]' "
                              "(or with the colour in double brackets, color [[B: 134, G: 137, R: 28]])")
        centres.append(Centre(int(match["number"]), float(match["x"]), float(match["y"]),
                              (int(match["b"]), int(match["g"]), int(match["r"]))))
    return centres


def _colour_keys(bgr: np.ndarray) -> np.ndarray:
    bgr = bgr.astype(np.int64)
    return (bgr[..., 0] << 16) | (bgr[..., 1] << 8) | bgr[..., 2]


def _key(bgr: tuple[int, int, int]) -> int:
    return (bgr[0] << 16) | (bgr[1] << 8) | bgr[2]


def read_image(path: Path, what: str, colour: bool = True) -> np.ndarray:
    """Read a dataset image (BGR, or grey when ``colour`` is false); a clear error names what is missing."""
    return mapio.read_image(path, cv2.IMREAD_COLOR if colour else cv2.IMREAD_GRAYSCALE, what)


def release_segmentation(bgr: np.ndarray, centres: list[Centre], min_segment_pixels: int = 50,
                         fill_centre_dots: bool = True) -> tuple[np.ndarray, dict[int, Centre]]:
    """Label image of a release colour segmentation, numbered like the object list.

    Parameters
    ----------
    bgr : (H, W, 3) uint8 colour segmentation
    centres : the parsed centres file
    min_segment_pixels : int
        Colours that are not in the centres file and have fewer pixels are noise (0).
    fill_centre_dots : bool
        Give each pure-blue centre-dot pixel the label of the nearest segment pixel
        (the dots are drawn on top of their segment); otherwise dots stay 0.

    Returns
    -------
    labels : (H, W) int32; segment ``k`` is the k-th colour of the centres file
        that occurs in the image (``Room 00k``), colours missing from the centres
        file follow in order of first appearance; black, white and unfilled dots are 0.
    centre_of : segment id -> its :class:`Centre`
    """
    image_keys = _colour_keys(bgr)
    keys = image_keys.ravel()
    unique, first, counts = np.unique(keys, return_index=True, return_counts=True)
    present = dict(zip(unique.tolist(), counts.tolist()))
    ignored = {0, _key(WHITE_BGR), _key(CENTRE_DOT_BGR)}
    order: list[int] = []
    centre_of: dict[int, Centre] = {}
    for centre in centres:
        key = _key(centre.bgr)
        if key in present and key not in ignored and key not in order:
            order.append(key)
            centre_of[len(order)] = centre
    extra = sorted((f, u) for u, f, c in zip(unique.tolist(), first.tolist(), counts.tolist())
                   if u not in ignored and u not in order and c >= min_segment_pixels)
    order.extend(u for _, u in extra)
    new_ids = np.zeros(len(unique), dtype=np.int32)
    position = {u: i for i, u in enumerate(unique.tolist())}
    for segment, key in enumerate(order, start=1):
        new_ids[position[key]] = segment
    labels = new_ids[np.searchsorted(unique, keys)].reshape(bgr.shape[:2])
    if fill_centre_dots and labels.any():
        dots = image_keys == _key(CENTRE_DOT_BGR)
        if dots.any():
            _, (rows, cols) = ndimage.distance_transform_edt(labels == 0, return_indices=True)
            labels[dots] = labels[rows[dots], cols[dots]]
    return labels, centre_of


def _room_types(directory: Path, home_id: str) -> tuple[dict[tuple[int, int, int], str] | None, str | None]:
    """Room types of one home by RGB colour, or None and the reason when there are none."""
    path = directory / "room_types.json"
    if not path.is_file():
        return None, f"no room_types.json in {directory}: ground-truth rooms have no types"
    try:
        table = json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise SelrosError(f"{path} is not valid JSON: {error}") from None
    if not isinstance(table, dict):
        raise SelrosError(f'{path} must map home ids to lists of {{"rgb": [r, g, b], "type": ...}}')
    entries = table.get(home_id)
    if entries is None:
        return None, f"{path} has no entry for home {home_id}: ground-truth rooms have no types"
    types = {}
    for entry in entries:
        try:
            types[tuple(int(v) for v in entry["rgb"])] = str(entry["type"])
        except (KeyError, TypeError, ValueError):
            raise SelrosError(f'{path} home {home_id}: every entry needs "rgb": [r, g, b] and "type"') from None
    return types, None


def release_home_ids(directory: str | Path) -> list[str]:
    """Ids of the homes of a release directory (from ``vrf/NN_segmented.png``), sorted."""
    directory = Path(directory)
    if not directory.exists():
        raise SelrosError(f"dataset directory {directory} does not exist")
    if not directory.is_dir():
        raise SelrosError(f"{directory} is not a directory; the selros-release dataset is a directory "
                          "with vrf/NN_segmented.png, ground_truth/NN_ground_truth.png, ...")
    ids = sorted(p.name[: -len("_segmented.png")] for p in (directory / "vrf").glob("*_segmented.png"))
    if not ids:
        raise SelrosError(f"{directory} holds no vrf/NN_segmented.png files; it is not a SeLRoS release "
                          "directory (vrf/, object_information/, ground_truth/)")
    return ids


def read_release_home(directory: str | Path, home_id: str, resolution: float = 0.02,
                      min_segment_pixels: int = 50, min_gt_pixels: int = 300,
                      fill_centre_dots: bool = True, segmentation: str = "vrf") -> Scene:
    """Read one home of a release directory.

    Parameters
    ----------
    directory : the release directory
    home_id : e.g. ``"01"``
    resolution : metres per pixel of the VRF and ground-truth images (the release uses 50 px/m)
    min_segment_pixels : colours of the VRF image outside the centres file with fewer pixels are noise
    min_gt_pixels : ground-truth colours with fewer pixels are anti-aliasing noise
    fill_centre_dots : see :func:`release_segmentation`
    segmentation : which segmentation the scene is given
        ``vrf``: the VRF segmentation with the object lists (the paper's input);
        ``selros-output``: the authors' final SeLRoS output, to score it (no object
        lists: they describe the VRF segments); ``none``: no segmentation and no
        objects, so the recipe's segmenter runs on the map.

    Returns
    -------
    Scene with ``map`` (free = every non-black VRF pixel, dots and white included),
    ``segmentation`` (VRF segments numbered as ``Room 00k``), ``objects`` (the
    object list per segment), ``ground_truth`` (types from ``room_types.json`` when
    present) and ``meta`` (``selros_output``: the authors' SeLRoS output image;
    ``centres``: segment id -> centre [x, y] in metres of the release). What
    could not be used is listed in ``skipped``.

    Raises
    ------
    SelrosError
        If a required file is missing or unreadable, or the ground truth has another size.
    """
    directory = Path(directory)
    known = release_home_ids(directory)
    if home_id not in known:
        raise SelrosError(f"home {home_id!r} is not in {directory}; its homes are {', '.join(known)}")
    vrf_path = directory / "vrf" / f"{home_id}_segmented.png"
    bgr = read_image(vrf_path, "VRF segmentation")
    centres = parse_centres(directory / "vrf" / f"{home_id}_bgr_centers.txt")
    labels, centre_of = release_segmentation(bgr, centres, min_segment_pixels, fill_centre_dots)
    if not labels.any():
        raise SelrosError(f"{vrf_path} has no segment (no colour other than black, white and the blue dots)")
    skipped: list[str] = []

    objects: dict[int, list[str]] | None = None
    listed_path = directory / "object_information" / f"{home_id}_segmented_with_object_list.txt"
    if listed_path.is_file():
        listed = parse_object_list(listed_path)
        if listed.map_size_m and not map_size_matches(listed.map_size_m, bgr.shape[:2], resolution):
            skipped.append(f"{listed_path.name}: the map size {listed.map_size_m} m is not the size of "
                           f"{vrf_path.name} at {resolution} m per pixel in either order")
        objects = {segment: [] for segment in centre_of}
        unlisted = sorted(set(centre_of) - set(listed.rooms))
        if unlisted:
            skipped.append(f"{listed_path.name} has no 'Room 00k - Area: ...' line for "
                           f"{'any segment' if len(unlisted) == len(centre_of) else f'segments {unlisted}'}; "
                           "those segments have no objects")
        for number, room in listed.rooms.items():
            if number in centre_of:
                objects[number] = room.objects
            else:
                skipped.append(f"{listed_path.name}: Room {number:03d} has no colour of the centres file "
                               "in the image; its objects are not used")
    else:
        skipped.append(f"no object list {listed_path}: objects must come from a detector")

    ground_truth = None
    gt_path = directory / "ground_truth" / f"{home_id}_ground_truth.png"
    if gt_path.is_file():
        gt_bgr = read_image(gt_path, "ground truth")
        if gt_bgr.shape != bgr.shape:
            raise SelrosError(f"ground truth {gt_path} is {gt_bgr.shape[1]}x{gt_bgr.shape[0]} pixels but the VRF "
                              f"segmentation {vrf_path} is {bgr.shape[1]}x{bgr.shape[0]}; they must have the same size")
        gt_labels = labels_from_colors(gt_bgr.astype(np.int32), min_gt_pixels)
        if not gt_labels.any():
            skipped.append(f"ground truth {gt_path} has no room (no colour with at least {min_gt_pixels} pixels)")
        else:
            by_rgb, reason = _room_types(directory, home_id)
            types: dict[int, str] = {}
            if reason:
                skipped.append(reason)
            else:
                for room, (b, g, r) in color_of_labels(gt_bgr, gt_labels).items():
                    if (r, g, b) in by_rgb:
                        types[room] = by_rgb[(r, g, b)]
                    else:
                        skipped.append(f"ground-truth room of colour RGB ({r}, {g}, {b}) has no type in room_types.json")
            ground_truth = GroundTruth(labels=gt_labels, types=types)
    else:
        skipped.append(f"no ground truth {gt_path}: the home cannot be scored")

    meta: dict = {"source": str(vrf_path), "resolution_m": resolution,
                  "centres": {segment: [c.x, c.y] for segment, c in centre_of.items()}}
    output_path = directory / "selros" / f"{home_id}_output.png"
    if output_path.is_file():
        meta["selros_output"] = str(output_path)
    if segmentation == "selros-output":
        output = read_image(output_path, "the authors' SeLRoS output")
        if output.shape != bgr.shape:
            raise SelrosError(f"{output_path} is {output.shape[1]}x{output.shape[0]} pixels but the VRF segmentation "
                              f"{vrf_path} is {bgr.shape[1]}x{bgr.shape[0]}; they must have the same size")
        labels, _ = release_segmentation(output, [], min_segment_pixels, fill_centre_dots)
        objects = None
    elif segmentation == "none":
        labels, objects = None, None
    elif segmentation != "vrf":
        raise SelrosError(f"segmentation must be vrf, selros-output or none, not {segmentation!r}")
    free = bgr.any(axis=2)
    return Scene(id=home_id, map=OccupancyMap.from_free(free, resolution), ground_truth=ground_truth,
                 segmentation=labels, objects=objects, skipped=skipped, meta=meta)


class SelrosReleaseReader(DatasetReader):
    """The SeLRoS release layout: VRF segmentations, object lists and colour ground truth."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        resolution: float = Field(0.02, gt=0, description="metres per pixel of the images (the release uses 50 px/m)")
        min_segment_pixels: int = Field(50, ge=1, description="VRF colours outside the centres file with fewer "
                                        "pixels are noise")
        min_gt_pixels: int = Field(300, ge=1, description="ground-truth colours with fewer pixels are "
                                   "anti-aliasing noise")
        fill_centre_dots: bool = Field(True, description="give the blue centre-dot pixels the label of the nearest "
                                       "segment pixel (false: they stay unlabelled)")
        segmentation: Literal["vrf", "selros-output", "none"] = Field(
            "vrf", description="given segmentation: vrf (with the object lists), selros-output (the authors' "
            "result, to score it) or none (the recipe's segmenter runs on the map)")

    def home_ids(self, location: str) -> list[str]:
        return release_home_ids(location)

    def load(self, location: str, home_id: str) -> Scene:
        p = self.params
        return read_release_home(location, home_id, p.resolution, p.min_segment_pixels, p.min_gt_pixels,
                                 p.fill_centre_dots, p.segmentation)
