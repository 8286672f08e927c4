"""Reading maps and label images, writing label images and colour previews."""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np
import yaml

from .errors import SelrosError
from .types import FREE, OCCUPIED, UNKNOWN, OccupancyMap

ROS_UNKNOWN_GREY = 205
MAX_PIXELS = 10_000 * 10_000


def _read_image(path: Path, flags: int = cv2.IMREAD_UNCHANGED) -> np.ndarray:
    if not path.exists():
        raise SelrosError(f"map file {path} does not exist")
    if path.is_dir():
        raise SelrosError(f"{path} is a directory; expected an image file (PNG or PGM)")
    if path.stat().st_size == 0:
        raise SelrosError(f"{path} is empty; expected an image file (PNG or PGM)")
    image = cv2.imread(str(path), flags)
    if image is None:
        raise SelrosError(f"{path} is not a readable image; expected a PNG or PGM file")
    if image.shape[0] * image.shape[1] > MAX_PIXELS:
        raise SelrosError(f"{path} has {image.shape[1]}x{image.shape[0]} pixels; at most 10000x10000 are supported")
    return image


def _to_grey(image: np.ndarray) -> np.ndarray:
    if image.ndim == 3:
        image = cv2.cvtColor(image[..., :3], cv2.COLOR_BGR2GRAY)
    if image.dtype == np.uint16:
        image = (image >> 8).astype(np.uint8)
    return image


def cells_from_grey(grey: np.ndarray, negate: bool = False, occupied_thresh: float = 0.65,
                    free_thresh: float = 0.196, unknown_grey: int | None = ROS_UNKNOWN_GREY) -> np.ndarray:
    """Classify grey pixels as in ROS map_server (trinary mode).

    Parameters
    ----------
    grey : (H, W) uint8 array
    negate : bool
        If true, white means occupied.
    occupied_thresh, free_thresh : float
        Occupancy probability above / below which a pixel is occupied / free.
    unknown_grey : int or None
        A grey value that always means unknown (205 in map_server maps).

    Returns
    -------
    (H, W) uint8 array of FREE, OCCUPIED, UNKNOWN.
    """
    value = grey.astype(np.float32) / 255.0
    occupancy = value if negate else 1.0 - value
    cells = np.full(grey.shape, UNKNOWN, dtype=np.uint8)
    cells[occupancy > occupied_thresh] = OCCUPIED
    cells[occupancy < free_thresh] = FREE
    if unknown_grey is not None:
        cells[grey == unknown_grey] = UNKNOWN
    return cells


def load_map(path: str | os.PathLike, resolution: float | None = None) -> OccupancyMap:
    """Load a map: a ROS map_server YAML, or a PNG/PGM with a resolution in metres per pixel."""
    path = Path(path)
    if path.suffix.lower() in (".yaml", ".yml"):
        return _load_map_yaml(path, resolution)
    if resolution is None:
        raise SelrosError(f"{path} is an image without a resolution; pass --resolution METRES_PER_PIXEL "
                          "or give a ROS map_server YAML")
    if not resolution > 0:
        raise SelrosError(f"resolution must be a positive number of metres per pixel, got {resolution}")
    grey = _to_grey(_read_image(path))
    return _checked(OccupancyMap(cells=cells_from_grey(grey), resolution=resolution), path)


def _load_map_yaml(path: Path, resolution_override: float | None) -> OccupancyMap:
    if not path.exists():
        raise SelrosError(f"map file {path} does not exist")
    try:
        meta = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise SelrosError(f"{path} is not valid YAML: {error}") from None
    if not isinstance(meta, dict) or "image" not in meta:
        raise SelrosError(f"{path} is not a map_server YAML; it needs keys image, resolution "
                          "(and optionally origin, negate, occupied_thresh, free_thresh)")
    resolution = resolution_override if resolution_override is not None else meta.get("resolution")
    try:
        resolution = float(resolution)
    except (TypeError, ValueError):
        raise SelrosError(f"{path}: resolution must be a positive number of metres per pixel, got {resolution!r}") from None
    if not resolution > 0:
        raise SelrosError(f"{path}: resolution must be a positive number of metres per pixel, got {resolution}")
    origin = meta.get("origin", [0.0, 0.0, 0.0])
    if not (isinstance(origin, (list, tuple)) and len(origin) == 3):
        raise SelrosError(f"{path}: origin must be a list [x, y, yaw], got {origin!r}")
    image_path = Path(meta["image"])
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    grey = _to_grey(_read_image(image_path))
    cells = cells_from_grey(grey, negate=bool(meta.get("negate", 0)),
                            occupied_thresh=float(meta.get("occupied_thresh", 0.65)),
                            free_thresh=float(meta.get("free_thresh", 0.196)))
    occupancy = OccupancyMap(cells=cells, resolution=resolution, origin=tuple(float(v) for v in origin))
    return _checked(occupancy, image_path)


def _checked(occupancy: OccupancyMap, path: Path) -> OccupancyMap:
    if not occupancy.free.any():
        raise SelrosError(f"{path} has no free space (every pixel is occupied or unknown); "
                          "free space must be light (white) pixels")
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
    if not cv2.imwrite(str(path), labels.astype(np.uint16)):
        raise SelrosError(f"could not write {path}")
    cv2.imwrite(str(path.with_name(path.stem + "_preview.png")), colorize(labels))


def label_colors(count: int) -> np.ndarray:
    """``count + 1`` distinct BGR colours; index 0 (no room) is black."""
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
    """Read a label image: a 16-bit / 8-bit single-channel label PNG or a colour PNG.

    In a colour image every colour is one segment; black (no room), white (free space
    left unsegmented) and pure blue BGR (255, 0, 0) centre dots are 0, and colours with
    fewer than ``min_pixels`` pixels are noise (anti-aliased edges) and become 0.
    Colour segments are numbered in order of first appearance in row-major order.
    """
    image = _read_image(Path(path))
    if image.ndim == 2:
        return image.astype(np.int32)
    bgr = image[..., :3].astype(np.int32)
    if (bgr[..., 0] == bgr[..., 1]).all() and (bgr[..., 1] == bgr[..., 2]).all():
        return bgr[..., 0]
    return labels_from_colors(bgr, min_pixels)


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
        World pose of cell (0, 0).
    occupied_threshold, free_threshold : int
        Cells at or above ``occupied_threshold`` are occupied, at or below
        ``free_threshold`` free, the rest unknown.
    """
    grid = np.asarray(data, dtype=np.int16)
    if grid.size != width * height:
        raise SelrosError(f"OccupancyGrid data has {grid.size} cells but width x height is {width * height}")
    grid = grid.reshape(height, width)[::-1]  # ROS rows start at the bottom; ours at the top
    cells = np.full(grid.shape, UNKNOWN, dtype=np.uint8)
    cells[(grid >= 0) & (grid <= free_threshold)] = FREE
    cells[grid >= occupied_threshold] = OCCUPIED
    return OccupancyMap(cells=cells, resolution=resolution, origin=tuple(float(v) for v in origin))
