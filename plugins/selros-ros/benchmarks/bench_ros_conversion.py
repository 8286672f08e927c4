"""Time the ROS conversions on a large grid: message <-> map, bag write / read, the labelled grid.

    .venv/bin/python plugins/selros-ros/benchmarks/bench_ros_conversion.py [--cells 2000]

Prints one line of seconds per step for a CELLS x CELLS grid (0.05 m per cell).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from selros_core import OccupancyMap
from selros_ros.bags import read_grid, write_bag
from selros_ros.messages import GRID, default_frame, grid_from_message, map_message, rooms_message, to_json


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--cells", type=int, default=2000)
    n = parser.parse_args().cells
    free = np.ones((n, n), bool)
    free[::100, :] = False
    free[:, ::100] = False
    occupancy = OccupancyMap.from_free(free, 0.05)
    frame = default_frame(occupancy, {"sec": 1, "nanosec": 0})
    labels = (np.arange(n * n).reshape(n, n) % 100 + 1).astype(np.int32)
    times = {}
    clock = time.perf_counter()

    def mark(step: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        times[step] = now - clock
        clock = now

    message = map_message(occupancy, frame)
    mark("map_message")
    as_json = to_json(message)
    mark("to_json")
    grid_from_message(as_json)
    mark("grid_from_message(json)")
    with tempfile.TemporaryDirectory() as folder:
        bag = Path(folder) / "big.mcap"
        write_bag(bag, [("/map", GRID, message)], 10**9)
        mark("write_bag(.mcap)")
        read_grid(bag)
        mark("read_grid(.mcap)")
    rooms_message(labels, occupancy, frame)
    mark("rooms_message")
    print(f"{n}x{n} cells: " + ", ".join(f"{step} {seconds:.3f} s" for step, seconds in times.items()))


if __name__ == "__main__":
    main()
