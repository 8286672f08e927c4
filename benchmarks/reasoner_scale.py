"""CPU time of the offline reasoner's grouping of segments into rooms, by the number of segments.

Synthetic grid homes (:func:`grid_home`): rooms of random types laid out on a grid, each cut
into one to three segments, with objects of the room's type from the packaged
``knowledge/objects.yaml``. For each size, the environment-level labeling of one home
(:func:`selros_semantic.reasoner.group_rooms`, with both kinds of join log-odds) is timed
in process CPU seconds; 500 segments is the core's limit (``SELROS_MAX_SEGMENTS``).

    nice .venv/bin/python benchmarks/reasoner_scale.py [--sizes 50 100 250 500] [--seed 0]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from selros_core import ROOM_TYPES, Boundary, RoomInfo, SegmentFacts
from selros_semantic.knowledge import Knowledge, load_knowledge
from selros_semantic.reasoner import ReasonerSettings, group_rooms


def grid_home(segments: int, seed: int, knowledge: Knowledge) -> list[SegmentFacts]:
    """A home of ``segments`` segments on a square grid of cells, one segment per cell.

    Walking the cells row by row, each room takes a run of one to three cells of a row and a
    random type; its area (log-normal about the type's typical area) is shared out at
    random among its cells. Cells of one room border by an opening; cells of different
    rooms by a passage or, one time in three, by a corner only. Each cell holds two to five
    objects whose strongest evidence is for its room's type, sometimes one of another type,
    and a chair; each object is reported in one to three views.
    """
    rng = np.random.default_rng(seed)
    width = math.ceil(math.sqrt(segments))
    by_type = {t: sorted(name for name, entry in knowledge.objects.objects.items() if max(entry, key=entry.get) == t)
               for t in ROOM_TYPES}
    room_of, room_types, areas = [], [], []
    while len(room_of) < segments:
        cells = min(int(rng.integers(1, 4)), segments - len(room_of), width - len(room_of) % width)
        room_type = ROOM_TYPES[int(rng.integers(len(ROOM_TYPES)))]
        area = knowledge.rooms.typical_area_m2[room_type] * math.exp(rng.normal(0, 0.4))
        shares = rng.dirichlet(np.full(cells, 2.0))
        room_of += [len(room_types)] * cells
        room_types.append(room_type)
        areas += (area * shares).tolist()
    total = sum(areas)
    home = []
    for cell in range(segments):
        row, col = divmod(cell, width)
        neighbours = [n for n, ok in ((cell - width, row > 0), (cell + width, cell + width < segments),
                                      (cell - 1, col > 0), (cell + 1, col + 1 < width and cell + 1 < segments)) if ok]
        boundaries = []
        for n in neighbours:
            kind = ("opening" if room_of[n] == room_of[cell]
                    else "corner" if rng.random() < 1 / 3 else "passage")
            boundaries.append(Boundary(neighbour=n + 1, kind=kind, length_m=float(rng.uniform(0.8, 3.0))))
        room_type = room_types[room_of[cell]]
        objects = list(rng.choice(by_type[room_type], size=int(rng.integers(2, 6)), replace=False))
        if rng.random() < 0.3:
            other = ROOM_TYPES[int(rng.integers(len(ROOM_TYPES)))]
            objects.append(str(rng.choice(by_type[other])))
        objects = sorted(set(objects) | {"chair"})
        side = math.sqrt(areas[cell])
        info = RoomInfo(id=cell + 1, area_m2=areas[cell], area_pct=100 * areas[cell] / total, length_m=side,
                        width_m=side, adjacent=[b.neighbour for b in boundaries], boundaries=boundaries,
                        centroid=(float(col * 4), float(row * 4)))
        home.append(SegmentFacts(info=info, objects=objects,
                                 sightings={name: int(rng.integers(1, 4)) for name in objects}))
    return home


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 250, 500])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    knowledge = load_knowledge()
    print("| segments | rooms formed (border joins) | CPU s, border joins | CPU s, learned joins |")
    print("|---:|---:|---:|---:|")
    for size in args.sizes:
        home = grid_home(size, args.seed, knowledge)
        seconds, rooms = [], 0
        for joins in ("border", "model"):
            start = time.process_time()
            grouped, _ = group_rooms(home, knowledge, ReasonerSettings(joins=joins))
            seconds.append(time.process_time() - start)
            rooms = rooms or len(grouped)
        print(f"| {size} | {rooms} | {seconds[0]:.2f} | {seconds[1]:.2f} |", flush=True)


if __name__ == "__main__":
    main()
