"""Room information interpreter (paper's R_s): area, shape, adjacency and boundary kinds."""

from __future__ import annotations

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .checks import check_label_array
from .interfaces import RoomInterpreter
from .mapio import check_resolution
from .types import Boundary, OccupancyMap, RoomInfo


def segment_ids(labels: np.ndarray) -> list[int]:
    """The segment ids present in a label image, without 0."""
    return [int(v) for v in np.unique(labels) if v != 0]


def min_area_rectangle(mask: np.ndarray, resolution: float) -> tuple[float, float]:
    """Length and width in metres (length >= width) of the minimum-area rectangle around a mask."""
    points = cv2.findNonZero(mask.astype(np.uint8))
    (_, _), (w, h), _ = cv2.minAreaRect(points)
    # minAreaRect spans pixel centres; a pixel is one resolution wide.
    w, h = (w + 1) * resolution, (h + 1) * resolution
    return max(w, h), min(w, h)


def interpret_rooms(labels: np.ndarray, resolution: float, adjacency_m: float = 0.1,
                    corner_m: float = 0.3, passage_m: float = 1.3) -> dict[int, RoomInfo]:
    """Facts about every segment of a label image.

    Parameters
    ----------
    labels : (H, W) int array
        0 = no room, other values are segment ids.
    resolution : float
        Metres per pixel.
    adjacency_m : float
        Two segments are adjacent when one, dilated by this distance, overlaps the other.
    corner_m, passage_m : float
        A shared border shorter than ``corner_m`` is a corner contact; shorter than
        ``passage_m`` a narrow, doorway-like passage; longer, a wide opening.

    Returns
    -------
    dict of segment id -> :class:`RoomInfo`, with ``area_pct`` relative to all
    segmented area and ``centroid`` as (row, col) pixel coordinates.

    Raises
    ------
    SelrosError
        If ``labels`` is not a 2-D array of non-negative integers or ``resolution`` not a positive number.
    """
    resolution = check_resolution(resolution, "interpret_rooms")
    labels = check_label_array(labels, "the caller of interpret_rooms")
    ids = segment_ids(labels)
    if not ids:
        return {}
    counts = np.bincount(labels.ravel(), minlength=max(ids) + 1)
    total_area = float(counts[ids].sum())
    radius = max(1, int(round(adjacency_m / resolution)))
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))
    objects = _bounding_slices(labels, max(ids))
    contacts: dict[int, np.ndarray] = {}
    shapes: dict[int, tuple[float, float, tuple[float, float]]] = {}
    for seg in ids:
        rs, cs = objects[seg]
        r0, r1 = max(rs.start - radius, 0), min(rs.stop + radius, labels.shape[0])
        c0, c1 = max(cs.start - radius, 0), min(cs.stop + radius, labels.shape[1])
        window = labels[r0:r1, c0:c1]
        mask = window == seg
        ring = cv2.dilate(mask.astype(np.uint8), kernel).astype(bool) & ~mask
        contacts[seg] = np.bincount(window[ring], minlength=max(ids) + 1)
        rows, cols = np.nonzero(mask)
        shapes[seg] = (*min_area_rectangle(mask, resolution), (float(rows.mean() + r0), float(cols.mean() + c0)))
    rooms: dict[int, RoomInfo] = {}
    for seg in ids:
        boundaries = []
        for neighbour in np.nonzero(contacts[seg])[0]:
            if neighbour == 0 or neighbour == seg:
                continue
            # the ring on each side counts the other's pixels; their mean makes the border symmetric
            pixels = (contacts[seg][neighbour] + contacts[int(neighbour)][seg]) / 2
            length = pixels / radius * resolution
            kind = "corner" if length < corner_m else "passage" if length < passage_m else "opening"
            boundaries.append(Boundary(neighbour=int(neighbour), length_m=round(float(length), 3), kind=kind))
        length_m, width_m, centroid = shapes[seg]
        rooms[seg] = RoomInfo(
            id=seg,
            area_m2=round(float(counts[seg]) * resolution**2, 4),
            area_pct=round(100.0 * counts[seg] / total_area, 3),
            length_m=round(length_m, 3),
            width_m=round(width_m, 3),
            adjacent=[b.neighbour for b in boundaries],
            boundaries=boundaries,
            centroid=centroid,
        )
    return rooms


def room_outlines(labels: np.ndarray, occupancy: OccupancyMap) -> dict[int, list[list[tuple[float, float]]]]:
    """The boundary rings of every labelled region, in world metres.

    Parameters
    ----------
    labels : (H, W) int array
        Regions 1..N (0 = none), on the grid of ``occupancy``.
    occupancy : OccupancyMap
        The map, whose resolution and origin pose place the pixels in the world.

    Returns
    -------
    dict of int -> list of rings
        Per region, its outer boundaries and the boundaries of its holes, each a list of
        (x, y) points: the centres of the region's boundary pixels, in order (OpenCV's
        contours of the region, straight runs of pixels kept by their ends).
    """
    outlines: dict[int, list[list[tuple[float, float]]]] = {}
    for region, (rows, cols) in _bounding_slices(labels, int(labels.max(initial=0))).items():
        r0, c0 = max(rows.start - 1, 0), max(cols.start - 1, 0)  # one room's window, not the whole map
        crop = labels[r0:rows.stop + 1, c0:cols.stop + 1] == region
        contours, _ = cv2.findContours(crop.astype(np.uint8), cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE,
                                       offset=(c0, r0))
        rings = []
        for contour in contours:
            x, y = occupancy.pixel_to_world(contour[:, 0, 1], contour[:, 0, 0])
            rings.append([(round(float(a), 4), round(float(b), 4)) for a, b in zip(x, y)])
        outlines[region] = rings
    return outlines


def _bounding_slices(labels: np.ndarray, max_id: int) -> dict[int, tuple[slice, slice]]:
    from scipy import ndimage

    found = ndimage.find_objects(labels, max_label=max_id)
    return {i + 1: s for i, s in enumerate(found) if s is not None}


class RoomInfoInterpreter(RoomInterpreter):
    """The paper's room information interpreter plus boundary lengths and kinds."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        adjacency_m: float = Field(0.1, gt=0, description="dilation distance that makes two segments adjacent")
        corner_m: float = Field(0.3, ge=0, description="shared borders shorter than this are corner contacts")
        passage_m: float = Field(1.3, ge=0, description="shared borders shorter than this are doorway-like")

    def interpret(self, labels: np.ndarray, resolution: float) -> dict[int, RoomInfo]:
        p = self.params
        return interpret_rooms(labels, resolution, p.adjacency_m, p.corner_m, p.passage_m)
