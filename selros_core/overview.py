"""The overview picture of a run: the final rooms in colour, each labelled at its viewpoint."""

from __future__ import annotations

from typing import TYPE_CHECKING

import cv2
import numpy as np

from . import mapio

if TYPE_CHECKING:
    from .pipeline import RunResult


def draw_overview(result: RunResult) -> np.ndarray:
    """Colour map of S' with each room's label written at its viewpoint."""
    image = mapio.colorize(result.improved.labels, result.scene.map)
    height, width = image.shape[:2]
    scale = max(1.0, 900.0 / max(height, width))
    if scale > 1.0:
        image = cv2.resize(image, (int(width * scale), int(height * scale)), interpolation=cv2.INTER_NEAREST)
    font_scale = max(0.45, min(image.shape[:2]) / 1000)
    for room, viewpoint in result.room_viewpoints.items():
        draw_label(image, result.improved.room_labels.get(room, str(room)), viewpoint.col * scale,
                   viewpoint.row * scale, font_scale)
    return image


def draw_label(image: np.ndarray, text: str, x: float, y: float, font_scale: float) -> None:
    """Write ``text`` centred on pixel (x, y) in white on a dark box, in place."""
    (tw, th), baseline = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, font_scale, 1)
    left, bottom = int(x - tw / 2), int(y + th / 2)
    cv2.rectangle(image, (left - 3, bottom - th - 3), (left + tw + 3, bottom + baseline + 1), (40, 40, 40), cv2.FILLED)
    cv2.putText(image, text, (left, bottom), cv2.FONT_HERSHEY_SIMPLEX, font_scale, (255, 255, 255), 1, cv2.LINE_AA)
