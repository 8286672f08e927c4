"""Generated office and lab floor plans in the style of the Bormann et al. (ICRA 2016) maps.

Every plan comes twice from one seed: plain, and with furniture drawn the way the
Bormann ``*_furnitures.png`` maps draw it: legs of tables and chairs as small dots and
crosses (conference tables as rings of dots), round pillars and plants, cabinets and
desks as solid blocks standing against a wall. The layout is a corridor network (one
to three long corridors, up to two cross corridors crossing them) with rows of small offices or
larger labs and halls between the corridors and the outer walls; rows deeper than
one room get back rooms entered through the front room. ``kind="scan"`` plans also
get a few ragged wall pixels and specks, as a laser-scanned map may. ``kind="cells"`` (``CELLS``, not in the
``KINDS`` rotation of :func:`floorplan_corpus`) gives blocks of two back-to-back rows of small cells
(2.1-2.7 m) open to their aisle across most of their width, labs with doors and open halls between
1.0-1.8 m aisles, as the cubicle rows of a lab. The ground truth is one room per
office, lab or hall and one for the whole corridor network, as in the Bormann ground
truth; door openings belong to the room they open.

The plans serve cross-validation of the segmenters' thresholds (``benchmarks/
segmentation.py``) and the tests; :func:`floorplan_corpus` gives a deterministic set.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from selros_core.errors import SelrosError

KINDS = ("office", "lab", "scan")
# Rows of small cells open to an aisle across most of their width, back to back (as the cubicle rows of the
# dev map lab_a_scan: 26 of its 43 rooms under 30 m² are 4.6-5.1 m² with an opening as wide as their short
# side; lab_b_scan 14 of 20, 4.3-28 m²; the three other dev maps 2 of 27). Not in the KINDS rotation.
CELLS = "cells"
CELL_SIZE_M = (2.1, 2.7)  # cell width and depth between wall centres: 4.6-5.1 m² as in lab_a_scan
CELL_OPENING_SHARE = (0.7, 1.0)  # of the door wall between the side walls' jambs
CELL_BLOCK_PROBABILITY = 0.65  # the other blocks of a "cells" plan hold labs with doors
HALL_PROBABILITY = 0.15  # a block of a "cells" plan left open as a hall of the corridor network
# A cell gets fewer pillars and cabinets than an office (up to one cabinet, pillars at 0.4 times the rate):
# lab_a_scan has no free-standing blob of 0.25 m² or more and 2 % of its blobs are 0.25-1 m².
CELL_PILLAR_SHARE = 0.4
CORRIDOR = 1
# Furniture rates fitted to the dev maps' furniture statistics (benchmarks/segmentation.py prints both):
# one corridor cabinet per this many metres of corridor, a standing shelf in this share of the rooms,
# a cabinet or pillar beside this share of the doors.
CORRIDOR_CABINET_SPACING_M = 40.0
PARTITION_PROBABILITY = 0.005
BESIDE_DOOR_PROBABILITY = 0.1
# An open cell's opening gets a cabinet or pillar beside it at this share of BESIDE_DOOR_PROBABILITY: at 1 the cell
# plans had solid furniture (blobs of 0.1 m² or more) within 0.3 m of 9.2 % of their doorways
# (furniture_statistics "furnished_openings", pooled over the plans), the dev maps 2.0 % (3 of 151; lab_a_scan 0 of 45).
CELL_BESIDE_DOOR_SHARE = 0.15


@dataclass
class FloorPlan:
    """One generated plan.

    Attributes
    ----------
    name : str
    free : (H, W) bool array, free space of the plain plan
    furnished : (H, W) bool array, free space with furniture drawn in (a subset of ``free``)
    rooms : (H, W) int32 array, ground-truth room of every free pixel of ``free`` (0 elsewhere)
    resolution : float, metres per pixel
    hallways : frozenset of int, the room ids that are corridors
    """

    name: str
    free: np.ndarray
    furnished: np.ndarray
    rooms: np.ndarray
    resolution: float
    hallways: frozenset[int] = frozenset({CORRIDOR})


class _Canvas:
    """Room-id image drawn in metres (origin at the building's corner, ``margin`` m from the image edge)."""

    def __init__(self, width_m: float, height_m: float, resolution: float, margin_m: float = 1.0) -> None:
        self.resolution = resolution
        self.margin = margin_m
        self.rooms = np.zeros((self.px(height_m + 2 * margin_m), self.px(width_m + 2 * margin_m)), dtype=np.int32)
        self.furniture = np.zeros(self.rooms.shape, dtype=np.uint8)

    def px(self, metres: float) -> int:
        return int(round(metres / self.resolution))

    def rect(self, image: np.ndarray, x0: float, y0: float, x1: float, y1: float, value: int) -> None:
        c0, c1 = self.px(x0 + self.margin), self.px(x1 + self.margin)
        r0, r1 = self.px(y0 + self.margin), self.px(y1 + self.margin)
        image[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)] = value

    def disc(self, x: float, y: float, radius: float) -> None:
        centre = (self.px(x + self.margin), self.px(y + self.margin))
        cv2.circle(self.furniture, centre, max(0, self.px(radius)), 1, -1)


@dataclass
class _Room:
    """A room rectangle (metres, walls not yet taken off) and the side its door opens onto."""

    ident: int
    x0: float
    y0: float
    x1: float
    y1: float
    door_side: str  # "top", "bottom", "left" or "right": the wall holding the door
    open_cell: bool = False  # open to its aisle across most of the door wall's width


def _splits(rng: np.random.Generator, length: float, low: float, high: float) -> list[float]:
    """Cut positions 0 < ... < length into pieces of ``low``-``high`` m (the last piece absorbs the rest)."""
    cuts = [0.0]
    while length - cuts[-1] > high:
        cuts.append(cuts[-1] + rng.uniform(low, high))
    if length - cuts[-1] < low and len(cuts) > 1:
        cuts.pop()
    return cuts + [length]


def _corridor_positions(rng: np.random.Generator, extent: float, count: int, width: float,
                        min_block: float) -> list[float]:
    """Start positions of ``count`` corridors of ``width`` across ``extent`` m, blocks of at least ``min_block`` m."""
    positions: list[float] = []
    for _ in range(count * 20):
        if len(positions) == count:
            break
        at_edge = rng.random() < 0.2
        start = rng.choice([0.0, extent - width]) if at_edge else rng.uniform(min_block, extent - width - min_block)
        if all(abs(start - other) >= width + min_block for other in positions):
            positions.append(float(start))
    return sorted(positions)


def generate_floorplan(seed: int, kind: str | None = None, resolution: float = 0.05,
                       cell_beside_door_share: float = CELL_BESIDE_DOOR_SHARE) -> FloorPlan:
    """A Bormann-like office or lab floor plan, plain and furnished, with its ground truth.

    Parameters
    ----------
    seed : int
        The same seed (and kind and resolution) gives the same plan.
    kind : {"office", "lab", "scan", "cells"}, optional
        ``office``: rows of small offices (2.5-5 m wide); ``lab``: larger labs and
        halls (3-8 m), some rows left without rooms (solid); ``scan``: a lab with
        ragged, laser-scan-like wall edges; ``cells``: blocks of small cells open to
        their aisles. By default chosen from the seed among the first three.
    resolution : float
        Metres per pixel.
    cell_beside_door_share : float
        An open cell's opening gets a cabinet or pillar beside it at this share of the
        doors' rate (1 draws the harsher cell plans of an earlier round).

    Returns
    -------
    FloorPlan

    Raises
    ------
    SelrosError
        If ``kind`` is unknown or the resolution is not in (0, 0.2] m/px.
    """
    if kind is not None and kind not in KINDS + (CELLS,):
        raise SelrosError(f"floor-plan kind must be one of {', '.join(KINDS + (CELLS,))}, got {kind!r}")
    if not 0 < resolution <= 0.2:
        raise SelrosError(f"floor plans are drawn at 0 < resolution <= 0.2 m/px, got {resolution!r}")
    rng = np.random.default_rng(seed)
    kind = kind or str(rng.choice(KINDS))
    cells = kind == CELLS
    small_rooms = kind in ("office", CELLS)
    width, height = rng.uniform(22, 55), rng.uniform(14, 34)
    wall = rng.uniform(0.1, 0.3)
    corridor_width = rng.uniform(1.0, 1.8) if cells else rng.uniform(1.3, 2.6)
    canvas = _Canvas(width, height, resolution)
    if cells:  # aisles between blocks two cells deep
        depth = 2 * rng.uniform(*CELL_SIZE_M)
        horizontal = list(np.arange(rng.uniform(0.0, 2.0), height - corridor_width, depth + corridor_width))
    else:
        horizontal = _corridor_positions(rng, height, int(rng.integers(1, 4)), corridor_width, 3.0)
    # A cells plan's aisles are joined by one cross corridor at least.
    vertical = _corridor_positions(rng, width, int(rng.integers(1 if cells else 0, 3)), corridor_width, 3.0)
    if not horizontal:
        horizontal = [height / 2 - corridor_width / 2]
    corridors = [(0.0, y, width, y + corridor_width) for y in horizontal]
    corridors += [(x, 0.0, x + corridor_width, height) for x in vertical]
    xs = sorted({0.0, width} | {x for x in vertical} | {x + corridor_width for x in vertical})
    ys = sorted({0.0, height} | {y for y in horizontal} | {y + corridor_width for y in horizontal})
    blocks = [(bx0, by0, bx1, by1) for bx0, bx1 in zip(xs[:-1], xs[1:]) for by0, by1 in zip(ys[:-1], ys[1:])]
    for x0, y0, x1, y1 in corridors:
        canvas.rect(canvas.rooms, x0 + wall / 2, y0 + wall / 2, x1 - wall / 2, y1 - wall / 2, CORRIDOR)
    if cells:  # some blocks are open halls of the corridor network, without walls to it (cell rows open onto them)
        halls = [(x0, y0, x1, y1) for x0, y0, x1, y1 in blocks
                 if min(x1 - x0, y1 - y0) >= 3.0 and rng.random() < HALL_PROBABILITY]
        for x0, y0, x1, y1 in halls:
            canvas.rect(canvas.rooms, x0 - wall / 2, y0 - wall / 2, x1 + wall / 2, y1 + wall / 2, CORRIDOR)
        corridors += halls
    corridor_mask = canvas.rooms == CORRIDOR

    def touches_corridor(x0: float, y0: float, x1: float, y1: float, side: str) -> bool:
        """Whether the strip just outside the rectangle's ``side`` is corridor."""
        probe = {"top": (x0 + 0.5, y0 - 0.6, x1 - 0.5, y0 - 0.3), "bottom": (x0 + 0.5, y1 + 0.3, x1 - 0.5, y1 + 0.6),
                 "left": (x0 - 0.6, y0 + 0.5, x0 - 0.3, y1 - 0.5), "right": (x1 + 0.3, y0 + 0.5, x1 + 0.6, y1 - 0.5)}[side]
        c0, c1 = canvas.px(probe[0] + canvas.margin), canvas.px(probe[2] + canvas.margin)
        r0, r1 = canvas.px(probe[1] + canvas.margin), canvas.px(probe[3] + canvas.margin)
        strip = corridor_mask[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)]
        return strip.size > 0 and strip.mean() > 0.5

    rooms: list[_Room] = []
    next_id = CORRIDOR + 1
    for bx0, by0, bx1, by1 in blocks:
        cx, cy = (bx0 + bx1) / 2, (by0 + by1) / 2
        if corridor_mask[canvas.px(cy + canvas.margin), canvas.px(cx + canvas.margin)]:
            continue
        if bx1 - bx0 < 2.0 or by1 - by0 < 2.0:
            continue
        if kind != "office" and rng.random() < 0.08:
            continue  # a solid block (a closed area of the building)
        sides = [s for s in ("top", "bottom", "left", "right") if touches_corridor(bx0, by0, bx1, by1, s)]
        if not sides:
            continue  # cut off from the corridors: not part of the plan
        cell_block = cells and rng.random() < CELL_BLOCK_PROBABILITY
        along_x = any(s in ("top", "bottom") for s in sides)
        depth = (by1 - by0) if along_x else (bx1 - bx0)
        facing = [s for s in sides if (s in ("top", "bottom")) == along_x]
        rows = 2 if (len(facing) == 2 and depth > (4.0 if cell_block else 6.0)) or depth > (
            6.0 if small_rooms else 8.0) else 1
        row_edges = [0.0, depth / 2, depth] if rows == 2 else [0.0, depth]
        low, high = CELL_SIZE_M if cell_block else (2.5, 5.0) if kind == "office" else (3.0, 8.0)
        for row in range(rows):
            near, far = row_edges[row], row_edges[row + 1]
            length = (bx1 - bx0) if along_x else (by1 - by0)
            first_side = "top" if along_x else "left"
            second_side = "bottom" if along_x else "right"
            if rows == 2:
                side = first_side if row == 0 else second_side
            else:
                side = str(rng.choice(facing))
            if side not in facing:  # a back row: doors through the room in front
                side = first_side if row == 1 else second_side
            cuts = _splits(rng, length, low, high)
            for a, b in zip(cuts[:-1], cuts[1:]):
                if along_x:
                    rect = (bx0 + a, by0 + near, bx0 + b, by0 + far)
                else:
                    rect = (bx0 + near, by0 + a, bx0 + far, by0 + b)
                rooms.append(_Room(next_id, *rect, door_side=side, open_cell=cell_block))
                next_id += 1
    for room in rooms:
        canvas.rect(canvas.rooms, room.x0 + wall / 2, room.y0 + wall / 2, room.x1 - wall / 2, room.y1 - wall / 2,
                    room.ident)
    doors = _draw_doors(canvas, rng, rooms, wall)
    free = canvas.rooms > 0
    if kind == "scan":
        free = _ragged(free, rng)
    rooms_image = np.where(free, canvas.rooms, 0)
    _furnish(canvas, rng, rooms, wall, doors, corridors, cell_beside_door_share)
    furnished = free & (canvas.furniture == 0)
    return FloorPlan(name=f"{kind}-{seed}", free=free, furnished=furnished, rooms=rooms_image, resolution=resolution)


def _draw_doors(canvas: _Canvas, rng: np.random.Generator, rooms: list[_Room], wall: float) -> list[tuple]:
    """Open a door in every room's door wall (and some between side-by-side rooms); returns the door rectangles,
    each with whether it is an open cell's opening.

    An open cell's opening takes ``CELL_OPENING_SHARE`` of its door wall between the side walls.
    """
    doors = []
    reach = wall / 2 + 0.02
    for room in rooms:
        horizontal_wall = room.door_side in ("top", "bottom")
        low, high = (room.x0, room.x1) if horizontal_wall else (room.y0, room.y1)
        if room.open_cell:
            door = rng.uniform(*CELL_OPENING_SHARE) * (high - low - 2 * wall - 0.2)
        else:
            door = rng.uniform(0.8, 1.3)
        if high - low < door + 2 * wall + 0.2:
            continue
        start = rng.uniform(low + wall + 0.1, high - wall - 0.1 - door)
        at = {"top": room.y0, "bottom": room.y1, "left": room.x0, "right": room.x1}[room.door_side]
        if horizontal_wall:
            rect = (start, at - reach, start + door, at + reach)
        else:
            rect = (at - reach, start, at + reach, start + door)
        canvas.rect(canvas.rooms, *rect, room.ident)
        doors.append((rect, room.open_cell))
    for first, second in zip(rooms[:-1], rooms[1:]):
        side_by_side = abs(first.x1 - second.x0) < 1e-6 and abs(first.y0 - second.y0) < 1e-6
        if side_by_side and rng.random() < 0.2 and first.y1 - first.y0 > 2.5:
            start = rng.uniform(first.y0 + wall + 0.2, first.y1 - wall - 1.3)
            rect = (first.x1 - reach, start, first.x1 + reach, start + rng.uniform(0.8, 1.1))
            canvas.rect(canvas.rooms, *rect, second.ident)
            doors.append((rect, False))
    return doors


def _ragged(free: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Free space with laser-scan-like wall edges: a few pixels along walls not free, a few specks."""
    edge = free & ~cv2.erode(free.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    noisy = free & ~(edge & (rng.random(free.shape) < 0.05))
    specks = cv2.dilate((rng.random(free.shape) < 2e-5).astype(np.uint8), np.ones((2, 2), np.uint8)).astype(bool)
    return noisy & ~specks


def _furnish(canvas: _Canvas, rng: np.random.Generator, rooms: list[_Room], wall: float, doors: list[tuple],
             corridors: list[tuple], cell_beside_door_share: float) -> None:
    """Draw Bormann-style furniture into ``canvas.furniture``; door openings themselves stay clear.

    As in the Bormann maps, cabinets also stand right beside doors, along corridor walls and
    out from a wall like a partition, and pillars stand at door sides and corridor walls:
    the furniture that narrows passages and makes new clearance minima.
    """
    leg = rng.uniform(0.01, 0.06)  # one drawing style per plan: some maps draw legs as single pixels
    opening, approach = np.zeros(canvas.rooms.shape, dtype=np.uint8), np.zeros(canvas.rooms.shape, dtype=np.uint8)
    for (x0, y0, x1, y1), _ in doors:
        canvas.rect(opening, x0 - 0.05, y0 - 0.05, x1 + 0.05, y1 + 0.05, 1)
        canvas.rect(approach, x0 - 0.5, y0 - 0.5, x1 + 0.5, y1 + 0.5, 1)
    for room in rooms:
        if rng.random() < 0.08:
            continue  # an empty room
        x0, y0, x1, y1 = room.x0 + wall / 2, room.y0 + wall / 2, room.x1 - wall / 2, room.y1 - wall / 2
        for _ in range(int(rng.integers(0, 2 if room.open_cell else 3))):
            _cabinet(canvas, rng, x0, y0, x1, y1)
        if rng.random() < PARTITION_PROBABILITY:
            _partition(canvas, rng, x0, y0, x1, y1)
        if rng.random() < 0.35 * (CELL_PILLAR_SHARE if room.open_cell else 1.0):  # a pillar or plant, often in a corner
            radius = rng.uniform(0.2, 0.4)
            gap = rng.uniform(0.0, 0.3) if rng.random() < 0.3 else 0.0
            cx = x0 + radius + gap if rng.random() < 0.5 else x1 - radius - gap
            cy = y0 + radius + gap if rng.random() < 0.5 else y1 - radius - gap
            canvas.disc(cx, cy, radius)
        for _ in range(int(rng.integers(1, 5))):
            _table_with_chairs(canvas, rng, leg, x0, y0, x1, y1)
    for x0, y0, x1, y1 in corridors:  # cabinets, benches, plants and bins along the corridor walls
        along_x = x1 - x0 > y1 - y0
        length, width = (x1 - x0, y1 - y0) if along_x else (y1 - y0, x1 - x0)
        for _ in range(int(rng.poisson(length / CORRIDOR_CABINET_SPACING_M))):
            depth, size = rng.uniform(0.3, min(0.6, 0.3 * width)), rng.uniform(1.0, 3.0)
            t = rng.uniform(0, max(length - size, 0.0))
            near = wall / 2 if rng.random() < 0.5 else width - wall / 2 - depth
            if along_x:
                canvas.rect(canvas.furniture, x0 + t, y0 + near, x0 + t + size, y0 + near + depth, 1)
            else:
                canvas.rect(canvas.furniture, x0 + near, y0 + t, x0 + near + depth, y0 + t + size, 1)
        for _ in range(int(rng.integers(0, 3))):
            t, radius = rng.uniform(0.1, 0.9) * length, rng.uniform(0.1, 0.3)
            near = wall / 2 + radius if rng.random() < 0.5 else width - wall / 2 - radius
            canvas.disc(*((x0 + t, y0 + near) if along_x else (x0 + near, y0 + t)), radius)
    canvas.furniture &= approach == 0  # room and corridor furniture leaves the way to a door free
    for (x0, y0, x1, y1), open_cell in doors:  # cabinets and pillars beside doors, on either side of the wall
        if rng.random() < BESIDE_DOOR_PROBABILITY * (cell_beside_door_share if open_cell else 1.0):
            _beside_door(canvas, rng, x0, y0, x1, y1)
    canvas.furniture &= (canvas.rooms > 0) & (opening == 0)


def _beside_door(canvas: _Canvas, rng: np.random.Generator, x0: float, y0: float, x1: float, y1: float) -> None:
    """A pillar, or a cabinet along the wall, just beside the door opening ``x0..x1, y0..y1``."""
    horizontal = x1 - x0 > y1 - y0  # the opening runs along x: the wall is horizontal
    side = 1 if rng.random() < 0.5 else -1  # which face of the wall
    end = rng.random() < 0.5  # beside the opening's start or its end
    gap = rng.uniform(0.0, 0.15)
    low, high, face_low, face_high = (x0, x1, y0, y1) if horizontal else (y0, y1, x0, x1)
    if rng.random() < 0.5:
        radius = rng.uniform(0.15, 0.3)
        along = high + gap + radius if end else low - gap - radius
        across = (face_high if side > 0 else face_low) + side * radius
        canvas.disc(*((along, across) if horizontal else (across, along)), radius)
        return
    depth, length = rng.uniform(0.35, 0.7), rng.uniform(0.6, 1.8)
    a0 = high + gap if end else low - gap - length
    b0 = face_high if side > 0 else face_low - depth
    if horizontal:
        canvas.rect(canvas.furniture, a0, b0, a0 + length, b0 + depth, 1)
    else:
        canvas.rect(canvas.furniture, b0, a0, b0 + depth, a0 + length, 1)


def _partition(canvas: _Canvas, rng: np.random.Generator, x0: float, y0: float, x1: float, y1: float) -> None:
    """A cabinet or shelf standing out from one wall of the room ``x0..x1, y0..y1`` like a partition."""
    depth, length = rng.uniform(0.3, 0.6), rng.uniform(1.0, 2.2)
    side = rng.choice(["top", "bottom", "left", "right"])
    if side in ("top", "bottom"):
        if y1 - y0 < length + 1.0 or x1 - x0 < depth + 1.5:
            return
        a = rng.uniform(x0 + 0.7, x1 - 0.7 - depth)
        b0 = y0 if side == "top" else y1 - length
        canvas.rect(canvas.furniture, a, b0, a + depth, b0 + length, 1)
    else:
        if x1 - x0 < length + 1.0 or y1 - y0 < depth + 1.5:
            return
        a = rng.uniform(y0 + 0.7, y1 - 0.7 - depth)
        b0 = x0 if side == "left" else x1 - length
        canvas.rect(canvas.furniture, b0, a, b0 + length, a + depth, 1)


def _cabinet(canvas: _Canvas, rng: np.random.Generator, x0: float, y0: float, x1: float, y1: float) -> None:
    """A solid block (cabinet, shelf, desk) against one wall of the room ``x0..x1, y0..y1``."""
    depth, length = rng.uniform(0.3, 0.6), rng.uniform(0.8, 3.5)
    side = rng.choice(["top", "bottom", "left", "right"])
    if side in ("top", "bottom"):
        if x1 - x0 < length + 0.2:
            return
        a = rng.uniform(x0, x1 - length)
        b0 = y0 if side == "top" else y1 - depth
        canvas.rect(canvas.furniture, a, b0, a + length, b0 + depth, 1)
    else:
        if y1 - y0 < length + 0.2:
            return
        a = rng.uniform(y0, y1 - length)
        b0 = x0 if side == "left" else x1 - depth
        canvas.rect(canvas.furniture, b0, a, b0 + depth, a + length, 1)


def _table_with_chairs(canvas: _Canvas, rng: np.random.Generator, leg: float, x0: float, y0: float, x1: float,
                       y1: float) -> None:
    """Table legs as dots of radius ``leg``, chairs around as crosses of four dots; large tables as a ring of dots."""
    w, h = rng.uniform(0.8, 3.0), rng.uniform(0.6, 1.6)
    if x1 - x0 < w + 1.2 or y1 - y0 < h + 1.2:
        return
    tx, ty = rng.uniform(x0 + 0.6, x1 - w - 0.6), rng.uniform(y0 + 0.6, y1 - h - 0.6)
    spacing = 0.5 if w * h > 2.0 else max(w, h)
    for x in np.arange(tx, tx + w + 1e-6, spacing):
        for y in (ty, ty + h):
            canvas.disc(float(x), y, leg)
    for y in np.arange(ty, ty + h + 1e-6, spacing):
        for x in (tx, tx + w):
            canvas.disc(x, float(y), leg)
    chair = rng.uniform(0.15, 0.25)
    for _ in range(int(rng.integers(0, 7))):
        side = rng.integers(4)
        t = rng.uniform(0.15, 0.85)
        cx = tx + t * w if side < 2 else (tx - 0.4 if side == 2 else tx + w + 0.4)
        cy = ty + t * h if side >= 2 else (ty - 0.4 if side == 0 else ty + h + 0.4)
        for dx, dy in ((-1, -1), (-1, 1), (1, -1), (1, 1)):
            canvas.disc(cx + dx * chair, cy + dy * chair, min(leg, 0.03))


def floorplan_corpus(count: int, seed: int = 0, resolution: float = 0.05) -> list[FloorPlan]:
    """``count`` plans of all kinds in turn (office, lab, scan, office, ...), seeds derived from ``seed``."""
    return [generate_floorplan(seed * 10_000 + index, KINDS[index % len(KINDS)], resolution)
            for index in range(count)]
