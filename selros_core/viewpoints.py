"""Where to observe a segment from, and which segment a located object belongs to."""

from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage

VIEWPOINT_METHODS = ("inside", "mean")


def choose_viewpoint(mask: np.ndarray, method: str = "inside") -> tuple[int, int]:
    """Pick the pixel from which a segment is observed.

    Parameters
    ----------
    mask : (H, W) bool array
        The segment's pixels.
    method : {"inside", "mean"}
        ``"mean"`` is the paper's choice, the mean of the segment's pixels, which can
        fall outside a non-convex segment. ``"inside"`` is the pixel farthest from the
        segment's border (maximum of the distance transform), ties broken by closeness
        to the mean; it always lies inside the segment.

    Returns
    -------
    (row, col) of the viewpoint.
    """
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        raise ValueError("cannot choose a viewpoint for an empty segment")
    mean_row, mean_col = rows.mean(), cols.mean()
    if method == "mean":
        return int(round(mean_row)), int(round(mean_col))
    if method != "inside":
        raise ValueError(f"unknown viewpoint method {method!r}; valid: {', '.join(VIEWPOINT_METHODS)}")
    r0, r1, c0, c1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
    crop = np.pad(mask[r0:r1, c0:c1], 1).astype(np.uint8)
    distance = cv2.distanceTransform(crop, cv2.DIST_L2, 5)[1:-1, 1:-1]
    best = np.argwhere(distance >= distance.max() - 1e-6)
    nearest = best[np.argmin((best[:, 0] + r0 - mean_row) ** 2 + (best[:, 1] + c0 - mean_col) ** 2)]
    return int(nearest[0] + r0), int(nearest[1] + c0)


def nearest_segment(labels: np.ndarray, max_distance_px: float) -> np.ndarray:
    """The segment each pixel belongs to or lies next to: where an object standing there is counted.

    Parameters
    ----------
    labels : (H, W) int array
        Segment labels, 0 where there is no segment (walls, furniture, outside).
    max_distance_px : float
        Pixels farther than this from every segment belong to none.

    Returns
    -------
    (H, W) int array: the label of the nearest segment pixel (a pixel of a segment is its
    own), 0 beyond ``max_distance_px``. Furniture is an obstacle on the map, so the centre
    of a bed lies outside every segment; it is counted for the segment beside it.
    """
    outside = labels == 0
    if not outside.any() or outside.all():
        return labels.copy()
    distance, (rows, cols) = ndimage.distance_transform_edt(outside, return_indices=True)
    owner = labels[rows, cols]
    owner[distance > max_distance_px] = 0
    return owner
