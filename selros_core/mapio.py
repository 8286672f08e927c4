"""Reading maps and label images, writing label images and colour previews."""

from __future__ import annotations

import difflib
import math
import numbers
import os
import re
from pathlib import Path

import cv2
import numpy as np
import yaml

from .errors import SelrosError, short_repr
from .limits import check_map_pixels, parse_yaml, read_input_bytes, read_input_text
from .types import FREE, OCCUPIED, UNKNOWN, OccupancyMap

ROS_UNKNOWN_GREY = 205
MIN_RESOLUTION, MAX_RESOLUTION = 1e-4, 10.0  # metres per pixel: 0.1 mm to 10 m
IMAGE_FORMATS = "PNG, PGM/PPM, BMP or JPEG"


def image_size(header: bytes) -> tuple[int, int] | None:
    """(width, height) from the header of a PNG, PNM, BMP or JPEG file; None for any other format."""
    if header.startswith(b"\x89PNG\r\n\x1a\n") and header[12:16] == b"IHDR":
        return int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    if header[:1] == b"P" and header[1:2] in b"123456" and len(header) > 2:
        tokens = []
        for line in header[2:4096].split(b"\n"):
            tokens += line.split(b"#")[0].split()
            if len(tokens) >= 2:
                return (int(tokens[0]), int(tokens[1])) if tokens[0].isdigit() and tokens[1].isdigit() else None
        return None
    if header.startswith(b"BM") and len(header) >= 26:
        return (abs(int.from_bytes(header[18:22], "little", signed=True)),
                abs(int.from_bytes(header[22:26], "little", signed=True)))
    if header.startswith(b"\xff\xd8"):
        return _jpeg_size(header)
    return None


def _jpeg_size(data: bytes) -> tuple[int, int] | None:
    index = 2
    while index + 9 < len(data):
        if data[index] != 0xFF:
            return None
        marker = data[index + 1]
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            index += 2
            continue
        if marker in (0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF):
            return int.from_bytes(data[index + 7:index + 9], "big"), int.from_bytes(data[index + 5:index + 7], "big")
        index += 2 + int.from_bytes(data[index + 2:index + 4], "big")
    return None


def read_image(path: str | os.PathLike, flags: int = cv2.IMREAD_UNCHANGED, what: str = "map file") -> np.ndarray:
    """Decode an image file within the limits: a regular file, its size checked in its header first.

    ``flags`` are OpenCV's ``IMREAD_*``; ``what`` names the file in errors ("map file", "label image").
    """
    path = Path(path)
    data = read_input_bytes(path, what)
    if not data:
        raise SelrosError(f"{path} is empty; expected an image file ({IMAGE_FORMATS})")
    size = image_size(data[:65536])
    if size is None:
        raise SelrosError(f"{path} is not a readable image; expected a {IMAGE_FORMATS} file")
    check_map_pixels(*size, str(path))
    image = _quiet_decode(data, flags)
    if image is None or image.size == 0:
        raise SelrosError(f"{path} is not a readable image; expected a {IMAGE_FORMATS} file")
    check_map_pixels(image.shape[1], image.shape[0], str(path))
    return image


def _quiet_decode(data: bytes, flags: int) -> np.ndarray | None:
    """``cv2.imdecode`` without OpenCV's own log line for a broken file: the caller's error says it once."""
    logging = cv2.utils.logging
    level = logging.getLogLevel()
    logging.setLogLevel(logging.LOG_LEVEL_SILENT)
    try:
        return cv2.imdecode(np.frombuffer(data, dtype=np.uint8), flags)
    finally:
        logging.setLogLevel(level)


def yaml_number(value: object) -> float | None:
    """A YAML value as a number: an int or float, or a string such as ``1e-2`` (a number in YAML 1.2,
    a string to PyYAML); None for anything else (booleans included)."""
    if isinstance(value, str) and NUMBER.fullmatch(value.strip()):
        return float(value)
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
        return float(value)
    return None


NUMBER = re.compile(r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")


def check_resolution(resolution: object, where: str) -> float:
    """A resolution as a float, or one clear error: a number of metres per pixel in the supported range."""
    number = yaml_number(resolution)
    if number is None:
        raise SelrosError(f"{where}: resolution must be a positive number of metres per pixel, got "
                          f"{short_repr(resolution, 60)}")
    if not MIN_RESOLUTION <= number <= MAX_RESOLUTION:
        raise SelrosError(f"{where}: resolution must be a positive number of metres per pixel from "
                          f"{MIN_RESOLUTION} to {MAX_RESOLUTION}, got {number}")
    return number


def _to_grey(image: np.ndarray) -> np.ndarray:
    if image.ndim == 3:
        image = cv2.cvtColor(image[..., :3], cv2.COLOR_BGR2GRAY)
    if image.dtype == np.uint16:
        image = (image >> 8).astype(np.uint8)
    return image


def cells_from_grey(grey: np.ndarray, negate: bool = False, occupied_thresh: float = 0.65,
                    free_thresh: float = 0.196, unknown_grey: int | None = ROS_UNKNOWN_GREY,
                    mode: str = "trinary") -> np.ndarray:
    """Classify grey pixels as ROS map_server does.

    Parameters
    ----------
    grey : (H, W) uint8 array
    negate : bool
        If true, white means occupied (not in ``raw`` mode).
    occupied_thresh, free_thresh : float
        Occupancy probability above / below which a pixel is occupied / free.
    unknown_grey : int or None
        A grey value that always means unknown (205 in map_server maps).
    mode : {"trinary", "scale", "raw"}
        map_server's modes. ``scale`` differs from ``trinary`` only in the values it gives
        partly occupied pixels, which are not free in either, so both classify alike; in
        ``raw`` the pixel value is the occupancy in percent (0..100, anything above unknown).

    Returns
    -------
    (H, W) uint8 array of FREE, OCCUPIED, UNKNOWN.
    """
    if mode == "raw":
        occupancy = grey.astype(np.float32) / 100.0
    else:
        value = grey.astype(np.float32) / 255.0
        occupancy = value if negate else 1.0 - value
    cells = np.full(grey.shape, UNKNOWN, dtype=np.uint8)
    cells[occupancy > occupied_thresh] = OCCUPIED
    cells[occupancy < free_thresh] = FREE
    if mode == "raw":
        cells[grey > 100] = UNKNOWN
    elif unknown_grey is not None:
        cells[grey == unknown_grey] = UNKNOWN
    return cells


MAP_MODES = ("trinary", "scale", "raw")


def load_map(path: str | os.PathLike, resolution: float | None = None,
             options: dict | None = None) -> OccupancyMap:
    """Load a map: a ROS map_server YAML, a PNG/PGM with a resolution in metres per pixel, or a file
    that a map-reader plugin reads (``options`` are that reader's parameters, e.g. a bag's topic)."""
    path = Path(path)
    reader = None if path.suffix.lower() in (".yaml", ".yml") else map_reader_for(path)
    if reader is not None:
        from .registry import default_registry

        if resolution is not None:
            raise SelrosError(f"{path} is read by the {reader} map reader, which takes the resolution from the "
                              "file; --resolution applies to images only")
        return default_registry().create("map-reader", reader, options, where="map reader").read(path)
    if options:
        raise SelrosError(f"{', '.join(options)} applies to files a map-reader plugin reads (see `selros plugins`), "
                          f"not to {path}")
    if path.suffix.lower() in (".yaml", ".yml"):
        return _load_map_yaml(path, resolution)
    if resolution is None:
        raise SelrosError(f"{path} is an image without a resolution; pass --resolution METRES_PER_PIXEL (in a "
                          "recipe: input.map.resolution) or give a ROS map_server YAML")
    resolution = check_resolution(resolution, str(path))
    grey = _to_grey(read_image(path))
    cells = cells_from_grey(grey, free_thresh=IMAGE_FREE_THRESH)
    return _checked(OccupancyMap(cells=cells, resolution=resolution), path)


# An image without a map YAML: free only where (nearly) white. map_saver writes free space as 254 and
# drawn plans such as Bormann et al.'s draw it white, with light-grey anti-aliased wall edges that
# map_server's default free_thresh (0.196: grey above 205) would count as floor.
IMAGE_FREE_THRESH = 0.0196


def map_reader_for(path: Path) -> str | None:
    """The map-reader plugin for a path: the one named by its suffix, or for a folder by a file it holds."""
    from .registry import default_registry

    names = default_registry().names("map-reader")
    if path.is_dir():
        return next((name for name in names if not name.startswith(".") and (path / name).is_file()), None)
    suffix = path.suffix.lower()
    return suffix if suffix in names else None


MAP_YAML_KEYS = "image, resolution (and optionally origin, negate, occupied_thresh, free_thresh, mode)"


def _load_map_yaml(path: Path, resolution_override: float | None) -> OccupancyMap:
    meta = parse_yaml(read_input_text(path, "map file"), str(path))
    if not isinstance(meta, dict) or "image" not in meta:
        raise SelrosError(f"{path} is not a map_server YAML; it needs keys {MAP_YAML_KEYS}")
    if not isinstance(meta["image"], str) or not meta["image"].strip():
        raise SelrosError(f"{path}: image must be the file name of the map image, "
                          f"got {short_repr(meta['image'], 60)}")
    if resolution_override is None and "resolution" not in meta:
        near = difflib.get_close_matches("resolution", [str(key) for key in meta], n=1)
        hint = f" (is {near[0]!r} a misspelling?)" if near else ""
        raise SelrosError(f"{path} has no resolution key{hint}; a map_server YAML needs keys {MAP_YAML_KEYS}")
    resolution = check_resolution(resolution_override if resolution_override is not None else meta["resolution"],
                                  str(path))
    origin = meta.get("origin", [0.0, 0.0, 0.0])
    origin = [yaml_number(v) for v in origin] if isinstance(origin, list) and len(origin) == 3 else None
    if origin is None or not all(v is not None and math.isfinite(v) for v in origin):
        raise SelrosError(f"{path}: origin must be a list of three finite numbers [x, y, yaw], got "
                          f"{short_repr(meta['origin'], 60)}")
    negate = meta.get("negate", 0)
    if negate not in (0, 1) or not isinstance(negate, (bool, int)):
        raise SelrosError(f"{path}: negate must be 0 or 1 (or false / true), got {short_repr(negate, 60)}")
    occupied = _threshold(meta, "occupied_thresh", 0.65, path)
    free = _threshold(meta, "free_thresh", 0.196, path)
    if not free < occupied:
        raise SelrosError(f"{path}: free_thresh ({free}) must be below occupied_thresh ({occupied}); "
                          "the defaults are 0.196 and 0.65")
    mode = meta.get("mode", "trinary")
    if mode not in MAP_MODES:
        raise SelrosError(f"{path}: mode must be one of map_server's modes {', '.join(MAP_MODES)}, got "
                          f"{short_repr(mode, 60)}")
    image_path = Path(meta["image"])
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    try:
        grey = _to_grey(read_image(image_path, what="its image"))
    except SelrosError as error:
        raise SelrosError(f"{path}: {error} (image paths are read beside the YAML)") from None
    cells = cells_from_grey(grey, negate=bool(negate), occupied_thresh=occupied, free_thresh=free, mode=mode)
    occupancy = OccupancyMap(cells=cells, resolution=resolution, origin=tuple(float(v) for v in origin))
    return _checked(occupancy, image_path)


def _threshold(meta: dict, key: str, default: float, path: Path) -> float:
    value = yaml_number(meta.get(key, default))
    if value is None or not 0 <= value <= 1:
        raise SelrosError(f"{path}: {key} must be an occupancy probability between 0 and 1, got "
                          f"{short_repr(meta[key], 60)}")
    return value


def _checked(occupancy: OccupancyMap, path: Path) -> OccupancyMap:
    if not occupancy.free.any():
        raise SelrosError(f"{path} has no free space (every pixel is occupied or unknown); "
                          "free space must be white pixels (grey above 250 in an image without a YAML; a "
                          "map_server YAML sets other thresholds with free_thresh)")
    return occupancy


def save_map(occupancy: OccupancyMap, yaml_path: str | os.PathLike) -> None:
    """Write a map as a map_server YAML and PGM beside it (free 254, occupied 0, unknown 205)."""
    yaml_path = Path(yaml_path)
    image_path = yaml_path.with_suffix(".pgm")
    grey = np.full(occupancy.shape, ROS_UNKNOWN_GREY, dtype=np.uint8)
    grey[occupancy.cells == FREE] = 254
    grey[occupancy.cells == OCCUPIED] = 0
    cv2.imwrite(str(image_path), grey)
    yaml_path.write_text(yaml.safe_dump({
        "image": image_path.name, "resolution": occupancy.resolution, "origin": list(occupancy.origin),
        "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196}, sort_keys=False))


def save_labels(labels: np.ndarray, path: str | os.PathLike) -> None:
    """Write a 16-bit single-channel label PNG and a colour preview ``<stem>_preview.png`` beside it."""
    path = Path(path)
    if labels.max(initial=0) > 65535:
        raise SelrosError(f"{labels.max()} segments do not fit a 16-bit label image (at most 65535)")
    write_image(path, labels.astype(np.uint16))
    try:
        write_image(path.with_name(path.stem + "_preview.png"), colorize(labels))
    except SelrosError:
        path.unlink(missing_ok=True)
        raise


def write_image(path: str | os.PathLike, image: np.ndarray) -> None:
    """Encode an image by its file suffix and write it; a failed write (a full disk) is one clear error."""
    path = Path(path)
    encoded, data = cv2.imencode(path.suffix or ".png", image)
    if not encoded:
        raise SelrosError(f"could not encode {path} as {path.suffix or '.png'}")
    try:
        path.write_bytes(data.tobytes())
    except OSError as error:
        path.unlink(missing_ok=True)
        raise SelrosError(f"could not write {path}: {error.strerror or error}") from None


def label_colors(count: int) -> np.ndarray:
    """``count + 1`` distinct BGR colours; index 0 (no room) is black."""
    if count < 1:
        return np.zeros((1, 3), dtype=np.uint8)
    rng = np.random.default_rng(12345)
    hues = (np.arange(count) * 0.618033988749895) % 1.0
    hsv = np.stack([hues * 179, rng.uniform(140, 230, count), rng.uniform(170, 250, count)], axis=1)
    bgr = cv2.cvtColor(hsv.astype(np.uint8)[None], cv2.COLOR_HSV2BGR)[0]
    return np.vstack([[0, 0, 0], bgr]).astype(np.uint8)


def colorize(labels: np.ndarray, occupancy: OccupancyMap | None = None) -> np.ndarray:
    """BGR preview of a label image; free pixels without a room are white when the map is given."""
    image = label_colors(int(labels.max(initial=0)))[labels]
    if occupancy is not None:
        image[(labels == 0) & occupancy.free] = 255
    return image


def read_label_image(path: str | os.PathLike, min_pixels: int = 50) -> np.ndarray:
    """Read a label image: a 16-bit / 8-bit single-channel label PNG, a colour PNG, or a drawn ground truth.

    In a colour image every colour is one segment; black (no room), white (free space
    left unsegmented) and pure blue BGR (255, 0, 0) centre dots are 0, and colours with
    fewer than ``min_pixels`` pixels are noise (anti-aliased edges) and become 0.
    Colour segments are numbered in order of first appearance in row-major order.
    An 8-bit grey image of which at least a tenth of the non-black pixels are white (above
    250) is a drawn ground truth (Bormann et al.'s layout, with grey outside the building and
    anti-aliased lines): its rooms are the 4-connected white regions separated by dark
    lines, those under ``min_pixels`` pixels dropped.
    """
    if isinstance(min_pixels, bool) or not isinstance(min_pixels, int) or min_pixels < 0:
        raise SelrosError(f"the minimum pixel count of a segment must be a whole number of at least 0, "
                          f"got {min_pixels!r}")
    image = read_image(Path(path), what="label image")
    if image.ndim == 3:
        bgr = image[..., :3].astype(np.int32)
        if not ((bgr[..., 0] == bgr[..., 1]).all() and (bgr[..., 1] == bgr[..., 2]).all()):
            return labels_from_colors(bgr, min_pixels)
        image = image[..., 0]
    if image.dtype == np.uint8 and _is_drawn_rooms(image):
        return rooms_from_white(image, min_pixels=min_pixels)
    return image.astype(np.int32)


def _is_drawn_rooms(grey: np.ndarray) -> bool:
    # A drawn ground truth's rooms are white, however much grey lies outside the building; in a label image
    # ids above 250 exist only with more than 250 segments, and then hold a small share of the pixels.
    lit = np.count_nonzero(grey)
    return lit > 0 and np.count_nonzero(grey > DRAWN_ROOM_GREY) >= DRAWN_WHITE_SHARE * lit


DRAWN_ROOM_GREY = 250
DRAWN_WHITE_SHARE = 0.1


def rooms_from_white(grey: np.ndarray, free_grey: int = DRAWN_ROOM_GREY, min_pixels: int = 1) -> np.ndarray:
    """Label the rooms of a drawn ground truth: white regions separated by dark lines.

    Parameters
    ----------
    grey : (H, W) uint8 image
    free_grey : int
        Pixels brighter than this are room pixels.
    min_pixels : int
        4-connected white components with fewer pixels are drawing noise (label 0).

    Returns
    -------
    (H, W) int32 labels, rooms numbered 1..N in row-major order of first appearance.
    """
    from scipy import ndimage

    components, count = ndimage.label(grey > free_grey)
    sizes = np.bincount(components.ravel(), minlength=count + 1)
    keep = sizes >= min_pixels
    keep[0] = False
    new_ids = np.zeros(count + 1, dtype=np.int32)
    new_ids[keep] = np.arange(1, int(keep.sum()) + 1)
    return new_ids[components]


def labels_from_colors(bgr: np.ndarray, min_pixels: int = 50) -> np.ndarray:
    """Number the colours of a BGR image as segments (see :func:`read_label_image`)."""
    keys = (bgr[..., 0] << 16) | (bgr[..., 1] << 8) | bgr[..., 2]
    ignored = {0, 0xFFFFFF, 0xFF0000}
    flat = keys.ravel()
    unique, first, counts = np.unique(flat, return_index=True, return_counts=True)
    keep = [(f, u) for u, f, c in zip(unique, first, counts) if c >= min_pixels and int(u) not in ignored]
    lookup = {int(u): i + 1 for i, (_, u) in enumerate(sorted(keep))}
    index = np.searchsorted(unique, flat)
    new_ids = np.array([lookup.get(int(u), 0) for u in unique], dtype=np.int32)
    labels = new_ids[index]
    return labels.reshape(keys.shape)


def color_of_labels(bgr: np.ndarray, labels: np.ndarray) -> dict[int, tuple[int, int, int]]:
    """The BGR colour of each label of a colour-read label image."""
    colors = {}
    for label in np.unique(labels):
        if label:
            row, col = np.argwhere(labels == label)[0]
            colors[int(label)] = tuple(int(v) for v in bgr[row, col, :3])
    return colors


def from_ros_occupancy_grid(data, width: int, height: int, resolution: float,
                            origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
                            occupied_threshold: int = 65, free_threshold: int = 20) -> OccupancyMap:
    """Build a map from the fields of a ROS ``nav_msgs/OccupancyGrid`` message.

    Parameters
    ----------
    data : sequence of int
        Row-major cell values starting at the origin (bottom-left): -1 unknown,
        0..100 occupancy probability in percent.
    width, height : int
        Grid size in cells.
    resolution : float
        Metres per cell.
    origin : (x, y, yaw)
        World pose of cell (0, 0); ``selros_ros.messages.grid_from_message`` turns a whole
        message, with its ``geometry_msgs/Pose`` origin, into a map.
    occupied_threshold, free_threshold : int
        Cells from ``occupied_threshold`` to 100 are occupied, from 0 to ``free_threshold``
        free, the rest unknown (-1, and values outside -1..100, which no map holds).

    Raises
    ------
    SelrosError
        If the size does not match the data, the resolution is outside the supported range
        or the origin is not three finite numbers.
    """
    resolution = check_resolution(resolution, "OccupancyGrid")
    try:
        origin = tuple(float(v) for v in origin)
        grid = np.asarray(data, dtype=np.int16)
    except (TypeError, ValueError) as error:
        raise SelrosError(f"OccupancyGrid: origin must be (x, y, yaw) numbers and data whole numbers ({error}); "
                          "selros_ros.messages.grid_from_message reads a whole message with its Pose") from None
    if len(origin) != 3:
        raise SelrosError(f"OccupancyGrid: origin must be (x, y, yaw), got {len(origin)} numbers")
    if not (isinstance(width, (int, np.integer)) and isinstance(height, (int, np.integer)) and width > 0
            and height > 0):
        raise SelrosError(f"OccupancyGrid: the grid is {width} x {height} cells; width and height must be positive "
                          "whole numbers")
    check_map_pixels(width, height, "OccupancyGrid")
    if grid.size != width * height:
        raise SelrosError(f"OccupancyGrid data has {grid.size} cells but width x height is {width * height}")
    grid = grid.reshape(height, width)[::-1]  # ROS rows start at the bottom; ours at the top
    cells = np.full(grid.shape, UNKNOWN, dtype=np.uint8)
    cells[(grid >= 0) & (grid <= free_threshold)] = FREE
    cells[(grid >= occupied_threshold) & (grid <= 100)] = OCCUPIED
    return OccupancyMap.checked(cells=cells, resolution=resolution, origin=origin)
