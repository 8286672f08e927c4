"""Voronoi Random Field segmentation (Friedman, Pasula & Fox, IJCAI 2007).

The free-space skeleton becomes a graph of nodes (:mod:`.vrf_features`); a
conditional random field over that graph labels every node room, hallway or
doorway from its geometric features (:mod:`.vrf_model`, weights shipped in
``data/vrf_weights.json``, trained by :mod:`.vrf_train`); loopy belief
propagation gives each node's doorway probability. Along every run of doorway
nodes the narrowest one closes its passage with a critical line (its two nearest
obstacle points on opposite sides); the pieces of free space are merged where
they are too small or share much border, then where a learned merge model (also in
the weights) scores two adjacent pieces as one room (furniture splits rooms of maps
without walls), and grown back over the lines, so every free pixel lies in one
segment. Small rooms open to an aisle across their whole width (rows of cells),
which no doorway closes, are then split off as in the other segmenters
(:func:`selros_segmenters.voronoi.split_open_cells`). VRF over-segments somewhat on
purpose: the semantic stage merges.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property, lru_cache
from importlib import resources
from pathlib import Path

import cv2
import numpy as np
from pydantic import Field

from selros_core.errors import SegmentationWarning, SelrosError
from selros_core.interfaces import Segmenter
from selros_core.types import OccupancyMap

from .common import (
    CLUTTER_AREA_M2,
    FREE_STANDING_AREA_M2,
    RoomAreaParams,
    area_limits_px,
    bounding_slices,
    coarse_free,
    complete_segmentation,
    fine_labels,
    free_space,
    relabel_sequential,
)
from .skeleton import (
    FreeSpaceSkeleton,
    SkeletonGraph,
    fill_small_obstacles,
    free_space_skeleton,
    skeleton_graph,
    working_factor,
)
from .voronoi import (
    CELL_OPENING_DESCRIPTION,
    CELL_TIP_RADIUS_M,
    JAMB_TIP_DESCRIPTION,
    cut_at_critical_points,
    merge_pieces,
    split_open_cells,
)
from .vrf_features import FEATURE_NAMES, PAIR_FEATURE_NAMES, VoronoiGraph, node_features, pair_features, voronoi_graph
from .vrf_model import DOORWAY, VRFModel

SHIPPED_WEIGHTS = "vrf_weights.json"
SMALL_OBSTACLE_M = 2.5  # the default of small_obstacle_m, and what the shipped weights were trained with


@lru_cache(maxsize=4)
def _load_model(path: str) -> VRFModel:
    return VRFModel.load(path)


def shipped_weights_path() -> Path:
    """Path of the weights shipped with the plugin."""
    return Path(str(resources.files("selros_segmenters") / "data" / SHIPPED_WEIGHTS))


def load_model(path: str | Path | None = None) -> VRFModel:
    """The VRF model from ``path``, or the shipped weights when None.

    Raises
    ------
    SelrosError
        If the file is missing or damaged, or was trained on other features than
        this version computes.
    """
    source = str(Path(path) if path else shipped_weights_path())
    model = _load_model(source)
    for trained, computed in ((model.feature_names, FEATURE_NAMES), (model.merge_feature_names, PAIR_FEATURE_NAMES)):
        if trained and trained != list(computed):
            raise SelrosError(f"VRF weights {source} were trained on features {trained}, but this version "
                              f"computes {list(computed)}; retrain them with python -m selros_segmenters.vrf_train")
    if not model.feature_names:
        raise SelrosError(f"VRF weights {source} name no node features; retrain them with "
                          "python -m selros_segmenters.vrf_train")
    return model


@dataclass
class VRFGraph:
    """What the VRF sees of one map: skeleton, node graph and node features, on the working grid."""

    skeleton: FreeSpaceSkeleton
    chains: SkeletonGraph
    nodes: VoronoiGraph
    features: np.ndarray


def build_vrf_graph(free: np.ndarray, resolution: float, node_spacing_m: float = 0.3,
                    spur_length_m: float = 0.3, small_obstacle_m: float = SMALL_OBSTACLE_M) -> VRFGraph:
    """Skeleton, Voronoi node graph and node features of a free-space mask.

    Parameters
    ----------
    free : (H, W) bool array, free space on the working grid
    resolution : float, metres per pixel of that grid
    node_spacing_m : float, distance between nodes along the skeleton
    spur_length_m : float, skeleton side branches shorter than this plus the clearance are pruned
    small_obstacle_m : float, isolated obstacles that fit in a square of this side are ignored
        (chairs would otherwise put loops and false doorways all over a furnished room)
    """
    skeleton = free_space_skeleton(fill_small_obstacles(free, small_obstacle_m / resolution), spur_length_m / resolution)
    chains = skeleton_graph(skeleton.skeleton)
    nodes = voronoi_graph(skeleton, chains, node_spacing_m / resolution)
    features = node_features(skeleton, chains, nodes, resolution)
    return VRFGraph(skeleton=skeleton, chains=chains, nodes=nodes, features=features)


def doorway_cuts(vrf: VRFGraph, doorway: np.ndarray, min_spacing_px: float) -> list[tuple[int, int]]:
    """Where to cut: the doorway nodes narrower than every doorway neighbour, narrowest first, spaced out.

    Parameters
    ----------
    vrf : VRFGraph
    doorway : (N,) bool array, nodes labelled doorway
    min_spacing_px : float
        Of two cuts closer than this only the narrower is kept.
    """
    nodes = vrf.nodes
    clearance = vrf.skeleton.clearance[nodes.rows, nodes.cols]
    is_minimum = doorway.copy()
    for a, b in nodes.edges:
        if doorway[a] and doorway[b]:
            if clearance[a] > clearance[b]:
                is_minimum[a] = False
            elif clearance[b] > clearance[a]:
                is_minimum[b] = False
    order = sorted(np.flatnonzero(is_minimum & ~nodes.is_junction), key=lambda i: (clearance[i], i))
    blocked = np.zeros(vrf.skeleton.free.shape, dtype=np.uint8)
    radius = max(0, int(np.ceil(min_spacing_px)) - 1)
    cuts = []
    for index in order:
        row, col = int(nodes.rows[index]), int(nodes.cols[index])
        if not blocked[row, col]:
            cuts.append((row, col))
            cv2.circle(blocked, (col, row), radius, 1, -1)
    return cuts


DOORWAY_REACH_M = 0.3  # a border takes the doorway marginal of graph nodes this close


def doorway_image(vrf: VRFGraph, doorway: np.ndarray, resolution: float) -> np.ndarray:
    """(H, W) float32: the largest doorway marginal of the graph nodes within ``DOORWAY_REACH_M`` of each pixel."""
    image = np.zeros(vrf.skeleton.free.shape, np.float32)
    image[vrf.nodes.rows, vrf.nodes.cols] = doorway
    reach = max(1, int(round(DOORWAY_REACH_M / resolution)))
    return cv2.dilate(image, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1)))


def learned_merge(pieces: np.ndarray, doorways: "VRFDoorways", threshold: float) -> np.ndarray:
    """Merge adjacent pieces whose learned merge score exceeds ``threshold``, best pairs first, until none does.

    Each round scores every pair of adjacent pieces (:func:`.vrf_features.pair_features`)
    and merges the best-scoring pairs that share no piece; scores are computed again
    on the merged pieces. Trained on generated maps where furniture splits rooms
    (:func:`.vrf_train.merge_examples`).
    """
    labels = relabel_sequential(pieces)
    clearance = doorways.vrf.skeleton.clearance
    while labels.max(initial=0) > 1:
        pairs, features = pair_features(labels, clearance, doorways.image, doorways.step)
        scores = doorways.model.merge_scores(features) if pairs else np.zeros(0)
        owner, merged = np.arange(int(labels.max()) + 1), set()
        for index in np.argsort(-scores, kind="stable"):
            a, b = pairs[index]
            if scores[index] <= threshold:
                break
            if a not in merged and b not in merged:
                owner[b] = a
                merged |= {a, b}
        if not merged:
            break
        labels = relabel_sequential(owner[labels])
    return labels


def segment_vrf(free: np.ndarray, resolution: float, model: VRFModel | None = None, *,
                doorway_threshold: float = 0.1, min_room_area_m2: float = 1.0, max_merge_area_m2: float = 40.0,
                merge_border_fraction: float = 0.3, merge_score_threshold: float | None = 1.5,
                node_spacing_m: float = 0.3, min_cut_spacing_m: float = 0.35,
                spur_length_m: float = 0.3, small_obstacle_m: float = SMALL_OBSTACLE_M, working_resolution_m: float = 0.05,
                bp_iterations: int = 30, max_cell_opening_m: float = 2.6, jamb_tip_radius_m: float = 0.35) -> np.ndarray:
    """VRF room segmentation of a free-space mask.

    Parameters
    ----------
    free : (H, W) bool array
        Free space (see :func:`selros_segmenters.common.free_space`).
    resolution : float
        Metres per pixel.
    model : VRFModel, optional
        Trained weights; the shipped ones when omitted.
    doorway_threshold : float
        A node is a doorway when its doorway marginal is at least this.
    min_room_area_m2 : float
        Pieces smaller than this merge into the neighbour with the longest shared border.
    max_merge_area_m2, merge_border_fraction : float
        A piece up to ``max_merge_area_m2`` sharing more than ``merge_border_fraction``
        of its perimeter with one neighbour merges into it.
    merge_score_threshold : float, optional
        Then adjacent pieces whose learned merge score (the weights' merge model)
        exceeds this merge (:func:`learned_merge`); None skips that step.
    node_spacing_m : float
        Distance between graph nodes along the skeleton.
    min_cut_spacing_m : float
        Of two doorway cuts closer than this only the narrower is kept.
    spur_length_m : float
        Skeleton side branches shorter than this plus the local clearance are pruned.
    small_obstacle_m : float
        Isolated obstacles that fit in a square of this side (chairs) are ignored
        when building the graph; they stay obstacles in the result.
    working_resolution_m : float
        The graph is built on a grid downsampled to about this resolution; labels
        are grown back at full resolution.
    bp_iterations : int
        Loopy belief propagation iterations.
    max_cell_opening_m : float
        A small room whose opening runs between two wall tips at most this far apart
        is split off (:func:`selros_segmenters.voronoi.split_open_cells`); 0 turns this off.
    jamb_tip_radius_m : float
        The smaller disc of :func:`selros_segmenters.voronoi.cell_wall_tips`; 0: one disc only.

    Returns
    -------
    (H, W) int32 array, segments 1..N on free pixels, 0 elsewhere.

    Raises
    ------
    SelrosError
        If the mask is empty, has no free pixel or more than 10000 x 10000 pixels, or
        the resolution is not positive or so coarse that the smallest room is less
        than one pixel.
    """
    doorways = vrf_doorways(free, resolution, model, node_spacing_m=node_spacing_m, spur_length_m=spur_length_m,
                            small_obstacle_m=small_obstacle_m, working_resolution_m=working_resolution_m,
                            bp_iterations=bp_iterations)
    return cut_at_doorways(doorways, doorway_threshold=doorway_threshold, min_room_area_m2=min_room_area_m2,
                           max_merge_area_m2=max_merge_area_m2, merge_border_fraction=merge_border_fraction,
                           merge_score_threshold=merge_score_threshold, min_cut_spacing_m=min_cut_spacing_m,
                           max_cell_opening_m=max_cell_opening_m, jamb_tip_radius_m=jamb_tip_radius_m)


@dataclass
class VRFDoorways:
    """What :func:`segment_vrf` finds before it cuts: the map, its working grid, the graph and doorway marginals.

    :func:`cut_at_doorways` turns it into segments, so the cut parameters can be
    tried without building the graph again.
    """

    free: np.ndarray
    window: tuple[slice, slice]
    factor: int
    step: float
    vrf: VRFGraph | None
    doorway: np.ndarray
    model: VRFModel

    @property
    def resolution(self) -> float:
        """Metres per pixel of ``free``."""
        return self.step / self.factor

    @cached_property
    def image(self) -> np.ndarray:
        """The :func:`doorway_image` of the graph (computed once, for every cut tried)."""
        return doorway_image(self.vrf, self.doorway, self.step)


def vrf_doorways(free: np.ndarray, resolution: float, model: VRFModel | None = None, *, node_spacing_m: float = 0.3,
                 spur_length_m: float = 0.3, small_obstacle_m: float = SMALL_OBSTACLE_M,
                 working_resolution_m: float = 0.05, bp_iterations: int = 30) -> VRFDoorways:
    """The graph of a free-space mask and every node's doorway marginal (parameters as :func:`segment_vrf`)."""
    free = free_space(free, resolution, min_area_m2=0.0)  # checks shape, resolution and that something is free
    model = model if model is not None else load_model()
    window = bounding_slices(free, margin=1)
    factor = working_factor(resolution, working_resolution_m, free[window].shape)
    coarse = coarse_free(free[window], factor)
    step = resolution * factor
    if not coarse.any():
        return VRFDoorways(free, window, factor, step, None, np.zeros(0), model)
    vrf = build_vrf_graph(coarse, step, node_spacing_m, spur_length_m, small_obstacle_m)
    doorway = (model.marginals(vrf.features, vrf.nodes.edges, iterations=bp_iterations)[:, DOORWAY]
               if vrf.nodes.size else np.zeros(0))
    return VRFDoorways(free, window, factor, step, vrf, doorway, model)


def cut_pieces(doorways: VRFDoorways, doorway_threshold: float, min_area_px: float, max_merge_px: float,
               merge_border_fraction: float, min_cut_spacing_m: float) -> np.ndarray:
    """Pieces of the working grid (``doorways.vrf`` set): cut at the doorways, merged by the rules of
    :func:`.voronoi.merge_pieces` (parameters as :func:`segment_vrf`, areas in working-grid pixels)."""
    vrf, step = doorways.vrf, doorways.step
    cuts = doorway_cuts(vrf, doorways.doorway >= doorway_threshold, min_cut_spacing_m / step)
    return merge_pieces(cut_at_critical_points(vrf.skeleton, cuts), min_area_px, max_merge_px, merge_border_fraction)


def cut_at_doorways(doorways: VRFDoorways, *, doorway_threshold: float = 0.1, min_room_area_m2: float = 1.0,
                    max_merge_area_m2: float = 40.0, merge_border_fraction: float = 0.3,
                    merge_score_threshold: float | None = 1.5, min_cut_spacing_m: float = 0.35,
                    max_cell_opening_m: float = 2.6, jamb_tip_radius_m: float = 0.35) -> np.ndarray:
    """Segments of :func:`vrf_doorways`'s result: cut, merge, grow, split off open cells (parameters as
    :func:`segment_vrf`)."""
    step, vrf, doorway = doorways.step, doorways.vrf, doorways.doorway
    if merge_score_threshold is not None and not doorways.model.merge_stumps:
        raise SelrosError("merge_score_threshold is set but the VRF weights have no merge model; unset it or "
                          "retrain the weights with python -m selros_segmenters.vrf_train")
    min_area_px, max_merge_px = area_limits_px(min_room_area_m2, max(max_merge_area_m2, min_room_area_m2 * 1.001),
                                               step)
    crop = doorways.free[doorways.window]
    labels = np.zeros(doorways.free.shape, dtype=np.int32)
    if vrf is None:
        labels[doorways.window] = complete_segmentation(np.zeros(crop.shape, np.int32), crop)
        return labels

    def split(threshold: float, max_merge_px: float = max_merge_px) -> np.ndarray:
        pieces = cut_pieces(doorways, threshold, min_area_px, max_merge_px, merge_border_fraction, min_cut_spacing_m)
        if merge_score_threshold is None:
            return pieces
        return learned_merge(pieces, doorways, merge_score_threshold)

    pieces = split(doorway_threshold)
    free_cells = int(vrf.skeleton.free.sum())
    if pieces.max(initial=0) == 1 and free_cells >= 2 * min_area_px:
        pieces = _split_at_strongest_doorways(split, doorway[~vrf.nodes.is_junction], doorway_threshold, pieces)
    labels[doorways.window] = complete_segmentation(
        np.where(crop, fine_labels(pieces, doorways.factor, crop.shape), 0), crop)
    labels = split_open_cells(labels, doorways.resolution, max_cell_opening_m, CLUTTER_AREA_M2,  # the other segmenters'
                              FREE_STANDING_AREA_M2, jamb_tip_radius_m)  # defaults: VRF's graph has small_obstacle_m
    if labels.max(initial=0) == 1 and free_cells >= 2 * min_area_px and likely_several_rooms(vrf.skeleton, step):
        warnings.warn(f"vrf returns the map as one segment ({free_cells * step ** 2:.1f} m² of free space, "
                      "larger or longer than one room): no doorway separates pieces of at least "
                      f"{min_room_area_m2} m² that the merge rules keep apart", SegmentationWarning, stacklevel=3)
    return labels


SEVERAL_ROOMS_AREA_M2 = 40.0  # free space beyond what one room of a home holds
SEVERAL_ROOMS_SQUARES = 4.0  # free space longer than this many squares as wide as its widest passage


def likely_several_rooms(skeleton: FreeSpaceSkeleton, resolution: float) -> bool:
    """Whether free space is too large or too long to be one room, so one segment for it is suspect.

    One room holds at most ``SEVERAL_ROOMS_AREA_M2`` of free space and at most
    ``SEVERAL_ROOMS_SQUARES`` squares whose side is twice its largest clearance (a
    4 m x 6 m room holds 1.5). Measured on the free space with small obstacles
    filled, so furniture standing free does not make a room look long. On the
    generated reachable-position maps (ProcTHOR houses, simulator homes) one room
    of the twenty met either bound, most maps of three or more rooms did.
    """
    area = float(skeleton.free.sum())
    width = 2.0 * float(skeleton.clearance.max(initial=0.0))
    return area * resolution ** 2 >= SEVERAL_ROOMS_AREA_M2 or area >= SEVERAL_ROOMS_SQUARES * width ** 2


def _split_at_strongest_doorways(split, doorway: np.ndarray, threshold: float, unsplit: np.ndarray) -> np.ndarray:
    """Pieces when the 1, 2, 4, ... nodes likeliest to be doorways are cut, up to the first split in two or more.

    The fallback of a map that the doorway threshold leaves in one piece: a map of
    small rooms without walls (reachable positions on a 0.25 m grid) can give every
    node a doorway marginal below the threshold, and one segment for several rooms
    is the worst answer. A piece sharing more than ``merge_border_fraction`` of its
    perimeter with a neighbour merges into it whatever its area, so a cut through
    open space (a single room) is undone and only doorway-like cuts stay.
    """
    candidates = np.sort(doorway[doorway < threshold])[::-1]
    counts = sorted({min(2 ** k, candidates.size) for k in range(int(np.log2(max(candidates.size, 1))) + 2)})
    pieces = unsplit
    for count in counts if candidates.size else ():
        pieces = split(float(candidates[count - 1]), np.inf)
        if pieces.max(initial=0) > 1:
            break
    return pieces


class VRFSegmenter(Segmenter):
    """Voronoi random field: learned room / hallway / doorway labels of Voronoi graph nodes cut the map."""

    class Params(RoomAreaParams):
        min_room_area_m2: float = Field(1.0, gt=0, description="pieces smaller than this merge into a neighbour, m²")
        max_room_area_m2: float = Field(1000.0, gt=0, description="not used for splitting: VRF has no upper area limit, m²")
        min_free_area_m2: float = Field(0.1, ge=0, description="free-space specks smaller than this are dropped, m²")
        weights: str | None = Field(None, description="path of a VRF weights JSON file; the shipped weights when unset")
        doorway_threshold: float = Field(0.1, gt=0, lt=1, description="a node is a doorway when its doorway marginal is at least this (low: cut generously, over-segment a little)")
        max_merge_area_m2: float = Field(40.0, gt=0, description="only pieces up to this area merge for sharing much border, m²")
        merge_border_fraction: float = Field(0.3, gt=0, le=1, description="a piece sharing more than this fraction of its perimeter with one neighbour merges into it")
        merge_score_threshold: float | None = Field(1.5, description="then adjacent pieces whose learned merge score exceeds this merge (furniture splits); unset skips that step")
        node_spacing_m: float = Field(0.3, gt=0, description="distance between Voronoi graph nodes along the skeleton, m")
        min_cut_spacing_m: float = Field(0.35, gt=0, description="of two doorway cuts closer than this only the narrower is kept, m")
        spur_length_m: float = Field(0.3, ge=0, description="skeleton side branches shorter than this plus the local clearance are pruned, m")
        small_obstacle_m: float = Field(SMALL_OBSTACLE_M, ge=0, description="isolated obstacles fitting in a square of this side (chairs) are ignored when building the graph, m")
        working_resolution_m: float = Field(0.05, gt=0, description="the graph is built on a grid downsampled to about this resolution, m/px")
        bp_iterations: int = Field(30, ge=1, le=500, description="loopy belief propagation iterations")
        max_cell_opening_m: float = Field(2.6, ge=0, description=CELL_OPENING_DESCRIPTION)
        jamb_tip_radius_m: float = Field(0.35, ge=0, le=CELL_TIP_RADIUS_M, description=JAMB_TIP_DESCRIPTION)

    def __init__(self, params=None) -> None:
        super().__init__(params)
        self.model = load_model(self.params.weights)

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        return self.cut(self.doorways(occupancy))

    def doorways(self, occupancy: OccupancyMap) -> VRFDoorways:
        """The graph and doorway marginals of a map (the part of :meth:`segment` the cut parameters do not change)."""
        p = self.params
        free = free_space(occupancy.cells, occupancy.resolution, p.min_free_area_m2)
        return vrf_doorways(free, occupancy.resolution, self.model, node_spacing_m=p.node_spacing_m,
                            spur_length_m=p.spur_length_m, small_obstacle_m=p.small_obstacle_m,
                            working_resolution_m=p.working_resolution_m, bp_iterations=p.bp_iterations)

    def cut(self, doorways: VRFDoorways) -> np.ndarray:
        """Segments of :meth:`doorways`'s result with this segmenter's cut parameters."""
        p = self.params
        return cut_at_doorways(doorways, doorway_threshold=p.doorway_threshold, min_room_area_m2=p.min_room_area_m2,
                               max_merge_area_m2=p.max_merge_area_m2, merge_border_fraction=p.merge_border_fraction,
                               merge_score_threshold=p.merge_score_threshold, min_cut_spacing_m=p.min_cut_spacing_m,
                               max_cell_opening_m=p.max_cell_opening_m, jamb_tip_radius_m=p.jamb_tip_radius_m)
