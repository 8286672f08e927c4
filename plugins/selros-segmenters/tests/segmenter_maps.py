"""Hand-made maps shared by the segmenters' tests."""

import numpy as np

from selros_core import FREE, OCCUPIED


def corridor_with_rooms(resolution: float) -> tuple[np.ndarray, np.ndarray]:
    """A 2 m x 15 m corridor above three 5 m x 4 m rooms, each with a 0.9 m door; 0.2 m walls.

    Returns the occupancy cells and the ground-truth rooms (1 = corridor, 2-4 = rooms).
    """
    def px(metres: float) -> int:
        return int(round(metres / resolution))

    rooms = np.zeros((px(6.6), px(15.6)), dtype=np.int32)
    rooms[px(0.2):px(2.2), px(0.2):px(15.4)] = 1
    for index in range(3):
        x0 = 0.2 + index * 5.1
        rooms[px(2.4):px(6.4), px(x0):px(x0 + 4.9)] = 2 + index
        rooms[px(2.2):px(2.4), px(x0 + 2.0):px(x0 + 2.9)] = 2 + index  # the door
    cells = np.where(rooms > 0, FREE, OCCUPIED).astype(np.uint8)
    return cells, rooms
