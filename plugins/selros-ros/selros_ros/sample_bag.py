"""A bag to try the ROS ways in without a robot: a generated home's map as /map.

    python -m selros_ros.sample_bag run.mcap --seed 7

The map of the embedded home simulator's home SEED, as a nav_msgs/OccupancyGrid (0 free,
100 occupied, -1 unknown) in frame ``map``, recorded in a .mcap, .bag or rosbag2 folder.
"""

from __future__ import annotations

import argparse
import sys
import time

from selros_core import SelrosError
from selros_core.registry import default_registry

from .bags import write_bag
from .messages import GRID, default_frame, map_message


def record_generated_home(path: str, seed: int, topic: str = "/map") -> str:
    scene = default_registry().create("environment", "home-simulator", {"seed": seed}).load()
    now = time.time_ns()
    frame = default_frame(scene.map, {"sec": now // 10**9, "nanosec": now % 10**9})
    write_bag(path, [(topic, GRID, map_message(scene.map, frame))], now)
    return f"{scene.id}: {scene.map.shape[1]} x {scene.map.shape[0]} cells at {scene.map.resolution} m -> {path}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m selros_ros.sample_bag", description=__doc__.splitlines()[0])
    parser.add_argument("bag", help="OUT.mcap, OUT.bag or a new folder name")
    parser.add_argument("--seed", type=int, default=7, help="home of the embedded simulator")
    parser.add_argument("--topic", default="/map")
    args = parser.parse_args(argv)
    try:
        print(record_generated_home(args.bag, args.seed, args.topic))
    except SelrosError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
