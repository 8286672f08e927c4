"""A picture of a results bag as RViz or Foxglove would show it, drawn from the bag's messages alone.

    python -m selros_ros.preview results.mcap preview.png

The map in grey, each room's cells of the labelled grid tinted, the outline markers in
the room's colour and the name markers at their positions; for a machine without RViz,
and to check what a bag holds.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from selros_core import SelrosError
from selros_core.mapio import label_colors
from selros_core.overview import draw_label

from .bags import open_bag
from .messages import Topics, yaw_of


def latest_messages(path: Path, topics: list[str]) -> dict[str, Any]:
    """The last message of each of ``topics`` in a bag (topics it lacks are left out)."""
    reader = open_bag(Path(path))
    try:
        connections = [c for c in reader.connections if c.topic in topics]
        latest: dict[str, Any] = {}
        for connection, _, raw in reader.messages(connections=connections):
            latest[connection.topic] = reader.deserialize(raw, connection.msgtype)
        return latest
    finally:
        reader.close()


def draw_results(path: Path, topics: Topics | None = None, size_px: int = 1000) -> np.ndarray:
    """BGR picture of the map, rooms, outlines and names of a results bag."""
    topics = topics or Topics()
    messages = latest_messages(path, [topics.map, topics.rooms, topics.names, topics.outlines])
    if topics.map not in messages or topics.rooms not in messages:
        raise SelrosError(f"{path} has no {topics.map} and {topics.rooms}; write one with `selros run ... --bag`")
    grid, rooms = messages[topics.map], messages[topics.rooms]
    height, width, resolution = grid.info.height, grid.info.width, grid.info.resolution
    cells = grid.data.reshape(height, width)[::-1]
    room_ids = rooms.data.reshape(height, width)[::-1].astype(np.int32)
    grey = np.where(cells < 0, 205, np.where(cells >= 65, 40, 250)).astype(np.uint8)
    image = cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR)
    colors = label_colors(int(room_ids.max(initial=0)))
    inside = room_ids > 0
    image[inside] = (0.55 * image[inside] + 0.45 * colors[room_ids[inside]]).astype(np.uint8)
    scale = max(1.0, size_px / max(height, width))
    image = cv2.resize(image, (int(width * scale), int(height * scale)), interpolation=cv2.INTER_NEAREST)
    origin = grid.info.origin
    yaw = yaw_of({axis: getattr(origin.orientation, axis) for axis in "xyzw"})

    def to_pixel(point) -> tuple[int, int]:
        dx, dy = point.x - origin.position.x, point.y - origin.position.y
        local_x = math.cos(yaw) * dx + math.sin(yaw) * dy
        local_y = -math.sin(yaw) * dx + math.cos(yaw) * dy
        return int(round(local_x / resolution * scale)), int(round((height - local_y / resolution) * scale))

    for marker in getattr(messages.get(topics.outlines), "markers", []):
        color = tuple(int(255 * c) for c in (marker.color.b, marker.color.g, marker.color.r))
        for start, end in zip(marker.points[::2], marker.points[1::2]):
            cv2.line(image, to_pixel(start), to_pixel(end), (30, 30, 30), 4, cv2.LINE_AA)
            cv2.line(image, to_pixel(start), to_pixel(end), color, 2, cv2.LINE_AA)
    font_scale = max(0.5, min(image.shape[:2]) / 1100)
    for marker in getattr(messages.get(topics.names), "markers", []):
        if marker.action != 0:
            continue
        draw_label(image, marker.text, *to_pixel(marker.pose.position), font_scale)
    return image


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m selros_ros.preview RESULTS_BAG OUT.png", file=sys.stderr)
        return 2
    try:
        image = draw_results(Path(args[0]))
    except SelrosError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if not cv2.imwrite(args[1], image):
        print(f"error: could not write {args[1]}", file=sys.stderr)
        return 2
    print(f"{args[0]} -> {args[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
