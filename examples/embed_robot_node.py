"""Embedding SeLRoS in robot software: build the pipeline once, feed it maps as they arrive.

In a ROS node, call ``on_map`` from the ``/map`` subscriber with the fields of the
nav_msgs/OccupancyGrid message and the objects your detector has localised so far
(type and world position); here a synthetic grid and two objects stand in for them.
The `visibility` detector decides which of those objects each segment's viewpoint sees.

    .venv/bin/python examples/embed_robot_node.py
"""

from __future__ import annotations

import numpy as np

from selros_core.mapio import from_ros_occupancy_grid
from selros_core.pipeline import Pipeline
from selros_core.recipe import parse_recipe
from selros_core.types import Scene, WorldObject


class SemanticMapper:
    """Holds a ready pipeline; each map update returns named rooms."""

    def __init__(self) -> None:
        recipe = parse_recipe({"segmenter": {"name": "distance"}, "detector": {"name": "visibility"},
                               "labeler": {"name": "hierarchical"}, "backend": {"name": "offline"}})
        self.pipeline = Pipeline.from_recipe(recipe)

    def on_map(self, data, width: int, height: int, resolution: float, origin,
               objects: list[tuple[str, float, float, float]]) -> list[dict]:
        """Name the rooms of a map; ``objects`` are (type, x, y, size in metres) in world coordinates."""
        occupancy = from_ros_occupancy_grid(data, width, height, resolution, origin)
        seen = [WorldObject(id=f"{kind}-{n}", type=kind, x=x, y=y, obstacle=False,
                            footprint=[(x - size / 2, y - size / 2), (x + size / 2, y - size / 2),
                                       (x + size / 2, y + size / 2), (x - size / 2, y + size / 2)])
                for n, (kind, x, y, size) in enumerate(objects)]
        result = self.pipeline.run(Scene(id="live", map=occupancy, world_objects=seen))
        return [{"id": room, "label": result.improved.room_labels[room],
                 "area_m2": info.area_m2, "objects": sorted({o for seg, r in result.improved.mapping.items()
                                                             if r == room for o in result.objects[seg]})}
                for room, info in result.improved.rooms.items()]


def synthetic_grid() -> tuple[list[int], int, int]:
    """Two 4 m x 4 m rooms joined by a 1 m door, at 0.05 m per cell (ROS values 0 / 100)."""
    grid = np.full((90, 180), 100, dtype=np.int16)
    grid[5:85, 5:85] = 0
    grid[5:85, 95:175] = 0
    grid[40:60, 85:95] = 0
    return grid.ravel().tolist(), grid.shape[1], grid.shape[0]


if __name__ == "__main__":
    data, width, height = synthetic_grid()
    detections = [("Fridge", 0.6, 3.8, 0.7), ("StoveBurner", 2.0, 3.9, 0.6), ("Bed", 6.5, 2.2, 1.6)]
    for room in SemanticMapper().on_map(data, width, height, 0.05, (0.0, 0.0, 0.0), detections):
        print(room)
