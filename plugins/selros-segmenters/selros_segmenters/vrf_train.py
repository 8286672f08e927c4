"""Training of the VRF weights on maps with ground truth that the project generates itself.

Two sources, both deterministic from a seed:

* office-like floor plans drawn here (:func:`generate_office`): corridors with
  offices and halls on both sides, doors, optionally furniture; corridors are
  labelled hallway;
* homes of the embedded home simulator (``selros_environments.simulator.generate_home``,
  distribution ``selros-environments``), empty and furnished, at 0.02 m/px; every
  second one drawn as AI2-THOR-like reachable positions on a 0.25 m grid, like the
  SeLRoS release maps, and shrunk to a random scale (:func:`simulated_home`).

Node labels come from the ground truth (:func:`node_labels`): a node whose
neighbourhood reaches free space of two rooms is a doorway, else hallway or room
by the type of its room. Then boosting, then CRF weights (:mod:`.vrf_model`).
Then the merge model, on maps of another seed (:func:`merge_examples`): the
segmenter cuts them with the node model just trained, and every pair of adjacent
pieces is an example, positive when both pieces lie mostly in the same room.

Regenerate the shipped weights (from the repository root)::

    nice .venv/bin/python -m selros_segmenters.vrf_train \\
        --out plugins/selros-segmenters/selros_segmenters/data/vrf_weights.json
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import cv2
import numpy as np

from selros_core.errors import SelrosError

from .common import area_limits_px, bounding_slices, coarse_free, majority_rooms, relabel_sequential
from .skeleton import working_factor
from .vrf import SMALL_OBSTACLE_M, build_vrf_graph, cut_pieces, vrf_doorways
from .vrf_features import FEATURE_NAMES, PAIR_FEATURE_NAMES, pair_features
from .vrf_model import DOORWAY, HALLWAY, IGNORE, LABELS, ROOM, VRFModel, gentle_boost, train_boosting, train_crf

DOORWAY_MARGIN_M = 0.25
DOORWAY_MIN_SHARE = 0.15
# The rule-based cut and merge whose pieces the merge model is trained on: the segmenter's
# defaults before the learned merge. They leave pieces at least as split as the current
# defaults (which merge more by the rules), and keep the weights independent of the defaults
# that the cross-validation chooses with them.
MERGE_TRAINING_CUT = {"doorway_threshold": 0.1, "min_room_area_m2": 1.0, "max_merge_area_m2": 20.0,
                      "merge_border_fraction": 0.2, "min_cut_spacing_m": 0.35}


@dataclass
class TrainingMap:
    """Free space, ground-truth rooms (0 = none) and which room ids are hallways."""

    name: str
    free: np.ndarray
    rooms: np.ndarray
    resolution: float
    hallways: frozenset[int] = frozenset()


def _rect(image: np.ndarray, x0: float, y0: float, x1: float, y1: float, value, resolution: float) -> None:
    c0, r0 = int(round(x0 / resolution)), int(round(y0 / resolution))
    c1, r1 = int(round(x1 / resolution)), int(round(y1 / resolution))
    image[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)] = value


def generate_office(seed: int, resolution: float = 0.05, furnished: bool = True) -> TrainingMap:
    """An office-like floor plan: corridors with rooms on both sides, doors, optional furniture.

    Parameters
    ----------
    seed : int
        The same seed gives the same plan.
    resolution : float
        Metres per pixel.
    furnished : bool
        Place tables, desks and chairs in the rooms.

    Returns
    -------
    TrainingMap
        The corridors form one hallway room; every office or hall is one room.
    """
    rng = np.random.default_rng(seed)
    width, height = rng.uniform(16, 36), rng.uniform(12, 24)
    wall = rng.uniform(0.1, 0.25)
    margin = 1.0
    shape = (int(np.ceil((height + 2 * margin) / resolution)), int(np.ceil((width + 2 * margin) / resolution)))
    rooms = np.zeros(shape, dtype=np.int32)
    corridor_width = rng.uniform(1.2, 2.6)
    corridor_y = rng.uniform(0.3, 0.7) * (height - corridor_width)
    vertical = rng.random() < 0.5
    corridor_x = rng.uniform(0.3, 0.7) * (width - corridor_width)
    hallway_id = 1
    ox = oy = margin
    _rect(rooms, ox + wall / 2, oy + corridor_y + wall / 2, ox + width - wall / 2,
          oy + corridor_y + corridor_width - wall / 2, hallway_id, resolution)
    if vertical:
        _rect(rooms, ox + corridor_x + wall / 2, oy + wall / 2, ox + corridor_x + corridor_width - wall / 2,
              oy + height - wall / 2, hallway_id, resolution)
    # Blocks of rooms between the corridors and the outer walls: (x0, x1, y0, y1, side of the corridor).
    xs = [(0.0, corridor_x), (corridor_x + corridor_width, width)] if vertical else [(0.0, width)]
    blocks = []
    for x0, x1 in xs:
        blocks.append((x0, x1, 0.0, corridor_y, "below"))
        blocks.append((x0, x1, corridor_y + corridor_width, height, "above"))
    next_id = 2
    doors = []
    for x0, x1, y0, y1, side in blocks:
        if y1 - y0 < 2.0 or x1 - x0 < 2.0:
            continue
        cuts = [x0]
        while cuts[-1] < x1 - 2.5:
            cuts.append(min(cuts[-1] + rng.uniform(2.5, 7.0), x1))
        if x1 - cuts[-1] < 2.5:
            cuts[-1] = x1
        else:
            cuts.append(x1)
        previous = None
        for a, b in zip(cuts[:-1], cuts[1:]):
            room_id = next_id
            next_id += 1
            _rect(rooms, ox + a + wall / 2, oy + y0 + wall / 2, ox + b - wall / 2, oy + y1 - wall / 2, room_id,
                  resolution)
            door = rng.uniform(0.8, 1.3)
            position = rng.uniform(a + wall + 0.1, max(b - wall - 0.1 - door, a + wall + 0.1))
            wall_y = y1 if side == "below" else y0
            doors.append((room_id, ox + position, oy + wall_y - wall / 2 - 0.01, ox + position + door,
                          oy + wall_y + wall / 2 + 0.01))
            if previous is not None and rng.random() < 0.25:
                door_y = rng.uniform(y0 + wall + 0.1, max(y1 - wall - 1.2, y0 + wall + 0.1))
                doors.append((room_id, ox + a - wall / 2 - 0.01, oy + door_y, ox + a + wall / 2 + 0.01,
                              oy + door_y + rng.uniform(0.8, 1.1)))
            previous = room_id
            if furnished:
                _furnish(rooms, rng, ox + a + wall / 2, oy + y0 + wall / 2, ox + b - wall / 2, oy + y1 - wall / 2,
                         resolution, door_x=(ox + position, ox + position + door),
                         door_at_far_wall=(side == "below"))
    for room_id, x0, y0, x1, y1 in doors:
        _rect(rooms, x0, y0, x1, y1, room_id, resolution)
    free = rooms > 0
    return TrainingMap(name=f"office-{seed}", free=free, rooms=rooms, resolution=resolution,
                       hallways=frozenset({hallway_id}))


def _furnish(rooms: np.ndarray, rng: np.random.Generator, x0: float, y0: float, x1: float, y1: float,
             resolution: float, door_x: tuple[float, float], door_at_far_wall: bool) -> None:
    """Tables with chairs and desks against walls, keeping the door's approach clear."""
    keep_clear = (door_x[0] - 0.4, (y1 - 1.2) if door_at_far_wall else y0, door_x[1] + 0.4,
                  y1 if door_at_far_wall else y0 + 1.2)
    for _ in range(int(rng.integers(1, 6))):
        w, h = rng.uniform(0.6, 2.0), rng.uniform(0.5, 1.4)
        if x1 - x0 < w + 0.8 or y1 - y0 < h + 0.8:
            continue
        fx, fy = rng.uniform(x0 + 0.05, x1 - w - 0.05), rng.uniform(y0 + 0.05, y1 - h - 0.05)
        if fx < keep_clear[2] and fx + w > keep_clear[0] and fy < keep_clear[3] and fy + h > keep_clear[1]:
            continue
        _rect(rooms, fx, fy, fx + w, fy + h, 0, resolution)
        for _ in range(int(rng.integers(0, 5))):
            angle = rng.uniform(0, 2 * np.pi)
            cx = fx + w / 2 + np.cos(angle) * (w / 2 + 0.35)
            cy = fy + h / 2 + np.sin(angle) * (h / 2 + 0.35)
            inside_room = x0 + 0.25 < cx < x1 - 0.25 and y0 + 0.25 < cy < y1 - 0.25
            clear = not (keep_clear[0] < cx < keep_clear[2] and keep_clear[1] < cy < keep_clear[3])
            if inside_room and clear:
                cv2.circle(rooms, (int(round(cx / resolution)), int(round(cy / resolution))),
                           max(1, int(round(0.2 / resolution))), 0, -1)


def simulated_home(seed: int, furnished: bool, scale: float | None = None) -> TrainingMap:
    """A home of the embedded simulator (needs the ``selros-environments`` distribution).

    With ``scale``, the map is the home's AI2-THOR-like reachable positions (cells of
    0.25 m, agent radius 0.2 m, no walls drawn) as if every length of the home were
    ``scale`` times smaller: the lattice and the agent are made ``1 / scale`` times
    larger on the generated plan and the resolution is multiplied by ``scale``. So a
    home generated with ProcTHOR-like room sizes stands for the small homes of the
    SeLRoS release as well (``scale`` 0.6: rooms of a third of the area).
    """
    try:
        from selros_environments.reachable import AGENT_RADIUS_M, GRID_SIZE_M, ReachableGrid
        from selros_environments.simulator import generate_home
    except ImportError:
        raise SelrosError("training on simulated homes needs the selros-environments distribution "
                          "(pip install -e plugins/selros-environments), or pass --homes 0") from None
    reachable = None if scale is None else ReachableGrid(GRID_SIZE_M / scale, AGENT_RADIUS_M / scale)
    scene = generate_home(seed, furnish=furnished, reachable=reachable)
    free = scene.map.free
    rooms = np.where(free, scene.ground_truth.labels, 0).astype(np.int32)
    name = f"home-{seed}" if scale is None else f"home-{seed}-reachable-{scale:.2f}"
    return TrainingMap(name=name, free=free, rooms=rooms, resolution=scene.map.resolution * (scale or 1.0))


def node_labels(vrf, rooms: np.ndarray, hallways: frozenset[int], resolution: float) -> np.ndarray:
    """Training label of every node from the ground-truth rooms on the working grid.

    A node is a doorway when the free pixels connected to it within the disc of
    its clearance plus ``DOORWAY_MARGIN_M`` belong to at least two rooms, each at least ``DOORWAY_MIN_SHARE``
    of the disc's labelled pixels; otherwise hallway or room by the room under the
    node; IGNORE where the node lies in no room.
    """
    nodes = vrf.nodes
    height, width = rooms.shape
    margin = DOORWAY_MARGIN_M / resolution
    labels = np.full(nodes.size, IGNORE, dtype=np.int64)
    for index, (row, col) in enumerate(zip(nodes.rows, nodes.cols)):
        radius = int(np.ceil(vrf.skeleton.clearance[row, col] + margin))
        r0, r1 = max(row - radius, 0), min(row + radius + 1, height)
        c0, c1 = max(col - radius, 0), min(col + radius + 1, width)
        window = rooms[r0:r1, c0:c1]
        yy, xx = np.ogrid[r0 - row:r1 - row, c0 - col:c1 - col]
        disc = (yy ** 2 + xx ** 2 <= radius ** 2) & vrf.skeleton.free[r0:r1, c0:c1]
        _, parts = cv2.connectedComponents(disc.astype(np.uint8), connectivity=4)
        visible = parts == parts[row - r0, col - c0]
        values = window[visible & (window > 0)]
        if values.size == 0:
            continue
        ids, counts = np.unique(values, return_counts=True)
        if (counts >= DOORWAY_MIN_SHARE * values.size).sum() >= 2:
            labels[index] = DOORWAY
        elif rooms[row, col] > 0:
            labels[index] = HALLWAY if int(rooms[row, col]) in hallways else ROOM
    return labels


def coarse_rooms(sample: TrainingMap, window: tuple[slice, slice], factor: int, coarse: np.ndarray) -> np.ndarray:
    """The ground-truth rooms of ``sample`` on the working grid of ``coarse`` (0 where it is not free)."""
    rooms = sample.rooms[window]
    pad = ((0, coarse.shape[0] * factor - rooms.shape[0]), (0, coarse.shape[1] * factor - rooms.shape[1]))
    rooms = np.pad(rooms, pad)[factor // 2::factor, factor // 2::factor]
    return np.where(coarse, rooms, 0)


def map_examples(sample: TrainingMap, working_resolution_m: float = 0.05, node_spacing_m: float = 0.3,
                 spur_length_m: float = 0.3,
                 small_obstacle_m: float = SMALL_OBSTACLE_M) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Features, labels and edges of one training map, on the same working grid as inference."""
    window = bounding_slices(sample.free, margin=1)
    factor = working_factor(sample.resolution, working_resolution_m, sample.free[window].shape)
    coarse = coarse_free(sample.free[window], factor)
    rooms = coarse_rooms(sample, window, factor, coarse)
    step = sample.resolution * factor
    vrf = build_vrf_graph(coarse, step, node_spacing_m, spur_length_m, small_obstacle_m)
    return vrf.features, node_labels(vrf, rooms, sample.hallways, step), vrf.nodes.edges


def merge_examples(sample: TrainingMap, model: VRFModel, rng: np.random.Generator, rounds: int = 3,
                   small_obstacle_m: float = SMALL_OBSTACLE_M) -> tuple[np.ndarray, np.ndarray]:
    """Pair features and merge labels of one map, as the segmenter's learned merge will meet them.

    The map is cut and merged by the rules with ``MERGE_TRAINING_CUT``
    (:func:`.vrf.cut_pieces`); every pair of adjacent pieces is an example, positive
    when both pieces' majority room is the same. Then a random half of the positive
    pairs is merged and the pairs are taken again, ``rounds`` times, so the model also
    sees pieces that earlier merges have grown.
    """
    doorways = vrf_doorways(sample.free, sample.resolution, model, small_obstacle_m=small_obstacle_m)
    if doorways.vrf is None:
        return np.zeros((0, len(PAIR_FEATURE_NAMES))), np.zeros(0, dtype=bool)
    vrf, step = doorways.vrf, doorways.step
    rooms = coarse_rooms(sample, doorways.window, doorways.factor, vrf.skeleton.free)
    cut = MERGE_TRAINING_CUT
    labels = relabel_sequential(cut_pieces(doorways, cut["doorway_threshold"],
                                           *area_limits_px(cut["min_room_area_m2"], cut["max_merge_area_m2"], step),
                                           cut["merge_border_fraction"], cut["min_cut_spacing_m"]))
    features, targets = [], []
    for _ in range(rounds):
        pairs, x = pair_features(labels, vrf.skeleton.clearance, doorways.image, step)
        if not pairs:
            break
        count = int(labels.max())
        majority = majority_rooms(labels, rooms)
        same = np.array([majority[a] == majority[b] and majority[a] > 0 for a, b in pairs])
        features.append(x)
        targets.append(same)
        owner = np.arange(count + 1)
        for (a, b), positive in zip(pairs, same):
            if positive and rng.random() < 0.5:
                owner[owner == owner[b]] = owner[a]
        if (owner == np.arange(count + 1)).all():
            break
        labels = relabel_sequential(owner[labels])
    if not features:
        return np.zeros((0, len(PAIR_FEATURE_NAMES))), np.zeros(0, dtype=bool)
    return np.concatenate(features), np.concatenate(targets)


def train_merge(maps: list[TrainingMap], model: VRFModel, rounds: int = 80, seed: int = 0,
                small_obstacle_m: float = SMALL_OBSTACLE_M) -> None:
    """Train ``model``'s merge stumps (gentle AdaBoost, classes balanced) on the pairs of ``maps``, in place.

    Without pairs of both kinds (pieces of one room, pieces of two rooms) the model gets
    no merge stumps, and the segmenter refuses a ``merge_score_threshold``.
    """
    rng = np.random.default_rng(seed)
    examples = [merge_examples(sample, model, rng, small_obstacle_m=small_obstacle_m) for sample in maps]
    features = np.concatenate([e[0] for e in examples])
    same = np.concatenate([e[1] for e in examples])
    model.meta["merge"] = {"maps": [m.name for m in maps], "rounds": rounds, "pairs": int(same.size),
                           "same_room": int(same.sum())}
    if same.all() or not same.any():
        return
    weights = np.where(same, 0.5 / same.sum(), 0.5 / (~same).sum())
    model.merge_feature_names = list(PAIR_FEATURE_NAMES)
    model.merge_stumps = gentle_boost(features, np.where(same, 1.0, -1.0), weights, rounds)


def training_maps(offices: int, homes: int, seed: int,
                  reachable_scale: tuple[float, float] = (0.6, 1.0)) -> list[TrainingMap]:
    """The training set: ``offices`` office plans and ``homes`` simulated homes, seeds derived from ``seed``.

    Every second home is drawn as reachable positions (:func:`simulated_home`) at a
    scale drawn uniformly from ``reachable_scale``; the others are fine maps.
    """
    maps = [generate_office(seed * 1000 + i, furnished=i % 2 == 1) for i in range(offices)]
    rng = np.random.default_rng(seed)
    for i in range(homes):
        scale = rng.uniform(*reachable_scale) if i % 2 == 1 else None
        maps.append(simulated_home(seed * 1000 + i, furnished=i % 3 != 0, scale=scale))
    return maps


def train(maps: list[TrainingMap], rounds: int = 60, seed: int = 0,
          small_obstacle_m: float = SMALL_OBSTACLE_M) -> VRFModel:
    """Train boosting and CRF weights on ``maps``; the same maps and seed give the same model.

    Boosting is trained on all maps for the shipped model. The CRF weights are
    fitted on boosting outputs of held-out maps: the maps are split in two folds
    (seeded permutation), boosting is trained on each fold and evaluated on the other.
    """
    if not maps:
        raise SelrosError("VRF training needs at least one map with ground truth")
    examples = [map_examples(sample, small_obstacle_m=small_obstacle_m) for sample in maps]
    examples = [e for e in examples if e[0].shape[0] > 0]
    if len(examples) < 2:
        raise SelrosError("VRF training needs at least two maps whose free space has a skeleton")
    features = np.concatenate([e[0] for e in examples])
    labels = np.concatenate([e[1] for e in examples])
    if not (labels == DOORWAY).any() or not (labels == ROOM).any():
        raise SelrosError("VRF training maps need both rooms and doorways in their ground truth")
    order = np.random.default_rng(seed).permutation(len(examples))
    folds = [order[0::2], order[1::2]]
    held_out = []
    for fold, other in ((folds[0], folds[1]), (folds[1], folds[0])):
        train_x = np.concatenate([examples[i][0] for i in other])
        train_y = np.concatenate([examples[i][1] for i in other])
        stumps = train_boosting(train_x, train_y, rounds)
        partial = VRFModel(list(FEATURE_NAMES), stumps, np.ones(3), np.zeros(3), np.zeros((3, 3)))
        for i in fold:
            held_out.append((i, partial.boosted(examples[i][0])))
    held_out.sort(key=lambda item: item[0])
    offsets = np.cumsum([0] + [e[0].shape[0] for e in examples])
    boosted = np.concatenate([b for _, b in held_out])
    edges = np.concatenate([e[2] + offsets[i] for i, e in enumerate(examples)])
    counts = np.bincount(labels[labels != IGNORE], minlength=3).astype(float)
    class_weights = np.where(counts > 0, counts.sum() / np.maximum(counts, 1) / 3, 0.0) ** 0.5
    scale, bias, pair = train_crf(boosted, labels, edges, class_weights)
    stumps = train_boosting(features, labels, rounds)
    meta = {"maps": [m.name for m in maps], "rounds": rounds, "seed": seed, "small_obstacle_m": small_obstacle_m,
            "nodes": {LABELS[k]: int(counts[k]) for k in range(3)}}
    return VRFModel(list(FEATURE_NAMES), stumps, scale, bias, pair, meta)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Train the VRF weights on generated offices and simulated homes.")
    parser.add_argument("--out", required=True, help="where to write the weights JSON")
    parser.add_argument("--offices", type=int, default=40, help="number of generated office plans")
    parser.add_argument("--homes", type=int, default=100, help="number of simulated homes")
    parser.add_argument("--rounds", type=int, default=60, help="boosting rounds per label")
    parser.add_argument("--seed", type=int, default=7,
                        help="seed of the maps and of the folds (the merge model is trained on maps of seed + 1)")
    parser.add_argument("--merge-rounds", type=int, default=80, help="boosting rounds of the merge model")
    parser.add_argument("--small-obstacle", type=float, default=SMALL_OBSTACLE_M,
                        help="graph nodes are computed with isolated obstacles up to this size (m) filled, "
                             "as the segmenter's small_obstacle_m")
    parser.add_argument("--reachable-scale", type=float, nargs=2, default=(0.6, 1.0), metavar=("LOW", "HIGH"),
                        help="range of the scale of the homes drawn as reachable positions")
    args = parser.parse_args(argv)
    start = time.time()
    maps = training_maps(args.offices, args.homes, args.seed, tuple(args.reachable_scale))
    model = train(maps, rounds=args.rounds, seed=args.seed, small_obstacle_m=args.small_obstacle)
    merge_maps = training_maps(args.offices, args.homes, args.seed + 1, tuple(args.reachable_scale))
    train_merge(merge_maps, model, args.merge_rounds, args.seed, args.small_obstacle)
    model.meta["command"] = (f"python -m selros_segmenters.vrf_train --offices {args.offices} --homes {args.homes} "
                             f"--rounds {args.rounds} --seed {args.seed} --merge-rounds {args.merge_rounds} "
                             f"--reachable-scale {args.reachable_scale[0]} {args.reachable_scale[1]} "
                             f"--small-obstacle {args.small_obstacle}")
    model.save(args.out)
    print(f"trained on {len(maps)} maps ({model.meta['nodes']}), merge model on {len(merge_maps)} maps "
          f"({model.meta['merge']['pairs']} pairs) in {time.time() - start:.0f} s -> {args.out}")


if __name__ == "__main__":
    main()
