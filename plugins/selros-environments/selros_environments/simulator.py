"""The embedded home simulator: furnished homes with ground truth, generated deterministically from a seed.

A home is a rectangle (sometimes with a corner left out) sliced into 1-10
rectangular rooms of the four ProcTHOR types (rooms share walls), connected by
doors along a spanning tree of the shared walls (kitchen and living room are
sometimes open to each other), then furnished room by room: large furniture along
the walls, tables with chairs in the middle, small objects on the furniture,
paintings on the walls.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import cv2
import numpy as np
from pydantic import Field
from selros_core import ROOM_TYPES, Environment, Scene, SelrosError, WorldObject

from .floorplan import FloorPlan, PlanRoom, plan_to_scene
from .furniture import CATALOGUE, CHAIR, SMALL_OBJECT_SIZE, Furniture
from .reachable import MapRasterParams, ReachableGrid

ROOM_AREA_M2 = {"Kitchen": (12.0, 32.0), "LivingRoom": (16.0, 42.0), "Bedroom": (11.0, 28.0), "Bathroom": (5.0, 14.0)}
MIN_SIDE_M = {"Kitchen": 2.4, "LivingRoom": 3.0, "Bedroom": 2.6, "Bathroom": 1.7}
MAX_ASPECT = 2.6
MAX_ROOMS = 10
LAYOUT_ATTEMPTS = 40
PUBLIC = ("LivingRoom", "Kitchen")  # rooms the doors preferably lead from
MIN_DOOR_WALL_M = 1.0  # shared walls shorter than this get no door
DOOR_WIDTHS_M = (0.8, 0.9, 1.0)  # single doors
DOUBLE_DOOR_WIDTHS_M = (1.4, 1.9)  # range of double doorways, which most ProcTHOR houses have
DOUBLE_DOOR_SHARE = 0.5
DOOR_CLEARANCE_M = 1.0  # depth in front of a door that furniture leaves free
CENTER_CLEARANCE_M = 0.65  # passage kept around furniture in the middle of a room
NARROW_GAP_M = 0.45  # furniture stands touching its neighbour or at least this far from it, leaving no pockets
CHECK_GRID_M = 0.1  # cell of the grid on which a room's free space is kept in one piece
PLACEMENT_ATTEMPTS = 12


@dataclass
class Rect:
    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        return self.y1 - self.y0

    @property
    def area(self) -> float:
        return self.width * self.height

    def distance(self, other: "Rect") -> float:
        dx = max(0.0, self.x0 - other.x1, other.x0 - self.x1)
        dy = max(0.0, self.y0 - other.y1, other.y0 - self.y1)
        return float(np.hypot(dx, dy))

    def overlaps(self, other: "Rect", gap: float = 0.0) -> bool:
        return (self.x0 < other.x1 + gap and other.x0 < self.x1 + gap
                and self.y0 < other.y1 + gap and other.y0 < self.y1 + gap)

    def inside(self, other: "Rect") -> bool:
        eps = 1e-9
        return (self.x0 >= other.x0 - eps and self.x1 <= other.x1 + eps
                and self.y0 >= other.y0 - eps and self.y1 <= other.y1 + eps)

    def shrunk(self, amount: float) -> "Rect":
        return Rect(self.x0 + amount, self.y0 + amount, self.x1 - amount, self.y1 - amount)

    def polygon(self) -> np.ndarray:
        return np.array([[self.x0, self.y0], [self.x1, self.y0], [self.x1, self.y1], [self.x0, self.y1]])

    def edges(self) -> list[np.ndarray]:
        corners = self.polygon()
        return [np.array([corners[i], corners[(i + 1) % 4]]) for i in range(4)]


def room_program(rng: random.Random, count: int) -> list[str]:
    """Room types of a home with ``count`` rooms: public rooms first, then bedrooms and bathrooms."""
    if count == 1:
        return [rng.choice(ROOM_TYPES)]
    if count == 2:
        pairs = (("Kitchen", "LivingRoom"), ("LivingRoom", "Bathroom"), ("Bedroom", "Bathroom"), ("Kitchen", "Bedroom"))
        return list(rng.choice(pairs))
    public = ["Kitchen", "LivingRoom"]
    if count >= 8 and rng.random() < 0.4:
        public.append("LivingRoom")
    rng.shuffle(public)
    private_count = count - len(public)
    bathrooms = max(1, int(round(private_count * rng.uniform(0.3, 0.45))))
    private = ["Bedroom"] * (private_count - bathrooms) + ["Bathroom"] * bathrooms
    rng.shuffle(private)
    return public + private


def _slice(rng: random.Random, rect: Rect, areas: list[float]) -> list[Rect]:
    """Split a rectangle into consecutive rooms of the given areas (slicing floor plan)."""
    if len(areas) == 1:
        return [rect]
    total = sum(areas)
    cumulative = np.cumsum(areas)[:-1] / total
    balance = np.abs(cumulative - 0.5) + np.array([rng.uniform(0.0, 0.15) for _ in cumulative])
    k = int(np.argmin(balance)) + 1
    share = float(cumulative[k - 1])
    if rect.width >= rect.height:
        cut = rect.x0 + rect.width * share
        first, second = Rect(rect.x0, rect.y0, cut, rect.y1), Rect(cut, rect.y0, rect.x1, rect.y1)
    else:
        cut = rect.y0 + rect.height * share
        first, second = Rect(rect.x0, rect.y0, rect.x1, cut), Rect(rect.x0, cut, rect.x1, rect.y1)
    return _slice(rng, first, areas[:k]) + _slice(rng, second, areas[k:])


def layout_rooms(rng: random.Random, types: list[str], notch_probability: float = 0.5,
                 room_scale: float = 1.0) -> list[Rect]:
    """Rectangles (metres) of the rooms, sharing walls, with realistic sizes and proportions.

    With ``notch_probability`` (homes of three rooms or more) a corner of the home's
    rectangle is left out, which gives L-, T- and U-shaped outlines. Room areas are
    ``room_scale`` times the usual ones (minimum sides scale with its square root).
    """
    best: list[Rect] = []
    best_badness = np.inf
    for _ in range(LAYOUT_ATTEMPTS):
        areas = [float(rng.uniform(*ROOM_AREA_M2[t])) * room_scale for t in types]
        notch = len(types) >= 3 and rng.random() < notch_probability
        notch_first = rng.random() < 0.5
        if notch:
            notch_area = sum(areas) * rng.uniform(0.12, 0.3)
            areas = [notch_area] + areas if notch_first else areas + [notch_area]
        total = sum(areas)
        aspect = rng.uniform(1.0, 1.6)
        width = float(np.sqrt(total * aspect))
        height = total / width
        if rng.random() < 0.5:
            width, height = height, width
        rects = _slice(rng, Rect(0.0, 0.0, round(width, 2), round(height, 2)), areas)
        if notch:
            rects = rects[1:] if notch_first else rects[:-1]
        badness = 0.0 if _connected(rects) else 100.0
        for room_type, rect in zip(types, rects):
            short, long = sorted((rect.width, rect.height))
            min_side = MIN_SIDE_M[room_type] * np.sqrt(room_scale)
            badness += max(0.0, min_side - short) + max(0.0, long / short - MAX_ASPECT)
        if badness < best_badness:
            best, best_badness = rects, badness
        if badness == 0.0:
            break
    return best


def _connected(rects: list[Rect]) -> bool:
    """Whether every room can be reached from the first through walls long enough for a door."""
    reached, frontier = {0}, [0]
    while frontier:
        i = frontier.pop()
        for j in range(len(rects)):
            if j not in reached:
                border = shared_border(rects[i], rects[j])
                if border is not None and np.hypot(*(border[1] - border[0])) >= MIN_DOOR_WALL_M:
                    reached.add(j)
                    frontier.append(j)
    return len(reached) == len(rects)


def shared_border(a: Rect, b: Rect, tol: float = 1e-6) -> np.ndarray | None:
    """The segment ((2, 2)) two rectangles share, or None when they share less than a point."""
    if abs(a.x1 - b.x0) < tol or abs(b.x1 - a.x0) < tol:
        x = a.x1 if abs(a.x1 - b.x0) < tol else a.x0
        low, high = max(a.y0, b.y0), min(a.y1, b.y1)
        return np.array([[x, low], [x, high]]) if high - low > tol else None
    if abs(a.y1 - b.y0) < tol or abs(b.y1 - a.y0) < tol:
        y = a.y1 if abs(a.y1 - b.y0) < tol else a.y0
        low, high = max(a.x0, b.x0), min(a.x1, b.x1)
        return np.array([[low, y], [high, y]]) if high - low > tol else None
    return None


def _door_cost(type_a: str, type_b: str) -> float:
    """Cost of a door between two room types: doors from the public rooms are cheap, bedroom-bedroom and
    bathroom-bathroom doors dear."""
    pair = {type_a, type_b}
    if pair <= set(PUBLIC):
        return 0.0
    if pair & set(PUBLIC):
        return 1.0 if "Bedroom" in pair else 2.0
    if pair == {"Bedroom", "Bathroom"}:
        return 1.5
    return 4.0 if pair == {"Bedroom"} else 6.0


def _door_on(rng: random.Random, border: np.ndarray) -> np.ndarray:
    """A door segment somewhere along a border segment."""
    length = float(np.hypot(*(border[1] - border[0])))
    if rng.random() < DOUBLE_DOOR_SHARE:
        wanted = rng.uniform(*DOUBLE_DOOR_WIDTHS_M)
    else:
        wanted = rng.choice(DOOR_WIDTHS_M)
    width = min(wanted, length - 0.3)
    start = rng.uniform(0.15, length - width - 0.15)
    direction = (border[1] - border[0]) / length
    return np.array([border[0] + direction * start, border[0] + direction * (start + width)])


def connect_rooms(rng: random.Random, types: list[str], rects: list[Rect],
                  open_plan_probability: float) -> tuple[list[np.ndarray], list[tuple[int, int, np.ndarray]]]:
    """Doors and open borders between rooms: a spanning tree over shared walls, plus a few extra doors.

    Returns
    -------
    openings : list of (2, 2) segments where the wall is removed
    links : list of (room a, room b, opening segment), for furnishing clearances
    """
    borders: dict[tuple[int, int], np.ndarray] = {}
    for i in range(len(rects)):
        for j in range(i + 1, len(rects)):
            border = shared_border(rects[i], rects[j])
            if border is not None and np.hypot(*(border[1] - border[0])) >= MIN_DOOR_WALL_M:
                borders[(i, j)] = border
    start = next((i for i, t in enumerate(types) if t == "LivingRoom"), 0)
    connected = {start}
    tree: list[tuple[int, int]] = []
    while len(connected) < len(rects):
        candidates = [(_door_cost(types[i], types[j]) + rng.uniform(0.0, 1.5), (i, j))
                      for (i, j) in borders if (i in connected) != (j in connected)]
        if not candidates:
            break
        _, edge = min(candidates)
        tree.append(edge)
        connected.update(edge)
    extra = [edge for edge in borders if edge not in tree
             and _door_cost(types[edge[0]], types[edge[1]]) <= 1.0 and rng.random() < 0.2]
    links: list[tuple[int, int, np.ndarray]] = []
    for i, j in tree + extra:
        border = borders[(i, j)]
        if {types[i], types[j]} == {"Kitchen", "LivingRoom"} and rng.random() < open_plan_probability:
            links.append((i, j, border))
        else:
            links.append((i, j, _door_on(rng, border)))
    return [segment for _, _, segment in links], links


def _exterior_edges(rect: Rect, house: Rect) -> list[np.ndarray]:
    edges = []
    for edge in rect.edges():
        (xa, ya), (xb, yb) = edge
        on_x = any(abs(xa - x) < 1e-6 and abs(xb - x) < 1e-6 for x in (house.x0, house.x1))
        on_y = any(abs(ya - y) < 1e-6 and abs(yb - y) < 1e-6 for y in (house.y0, house.y1))
        if (on_x or on_y) and np.hypot(xb - xa, yb - ya) >= 1.4:
            edges.append(edge)
    return edges


def _clearance_rect(segment: np.ndarray, depth: float) -> Rect:
    """The zone in front of (both sides of) an opening that furniture must leave free."""
    (xa, ya), (xb, yb) = segment
    if abs(xa - xb) < 1e-9:
        return Rect(xa - depth, min(ya, yb) - 0.15, xa + depth, max(ya, yb) + 0.15)
    return Rect(min(xa, xb) - 0.15, ya - depth, max(xa, xb) + 0.15, ya + depth)


def _snap_to_corner(start: float, width: float, low: float, high: float) -> float:
    """Move an item along its wall into the corner when it would leave a pocket too narrow to use."""
    if start - low < NARROW_GAP_M:
        return low
    if high - (start + width) < NARROW_GAP_M:
        return max(low, high - width)
    return start


class _Furnisher:
    """Places one room's furniture as axis-aligned rectangles that do not overlap."""

    def __init__(self, rng: random.Random, room_index: int, room_type: str, inner: Rect, wall_half: float,
                 blocked: list[Rect]) -> None:
        self.rng, self.room_index, self.room_type = rng, room_index, room_type
        self.inner, self.wall_half = inner, wall_half
        self.blocked = blocked
        self.placed: list[Rect] = []
        self.objects: list[WorldObject] = []
        self.surfaces: list[Rect] = []  # furniture that small objects stand on
        # coarse free-space grid of the room: furniture must never cut the room in two
        self.grid = np.ones((max(1, int(np.ceil(inner.height / CHECK_GRID_M))),
                             max(1, int(np.ceil(inner.width / CHECK_GRID_M)))), np.uint8)

    def _object(self, kind: str, rect: Rect, height: float, obstacle: bool) -> WorldObject:
        x0, y0, x1, y1 = (round(v, 4) for v in (rect.x0, rect.y0, rect.x1, rect.y1))
        # built without re-validation: every field is produced here with its right type
        obj = WorldObject.model_construct(id=f"{self.room_index}|{len(self.objects)}", type=kind,
                                          x=(x0 + x1) / 2, y=(y0 + y1) / 2,
                                          footprint=[(x0, y0), (x1, y0), (x1, y1), (x0, y1)], height=height,
                                          obstacle=obstacle, room=f"room|{self.room_index}")
        self.objects.append(obj)
        return obj

    def _free(self, rect: Rect, gap: float = 0.0) -> bool:
        return rect.inside(self.inner) and not any(rect.overlaps(r, gap) for r in self.blocked + self.placed)

    def _leaves_no_pocket(self, rect: Rect) -> bool:
        return all(not 0.02 < rect.distance(r) < NARROW_GAP_M for r in self.placed)

    def _commit(self, rects: list[Rect]) -> bool:
        """Mark furniture on the coarse grid if the room's free space stays one piece; tell whether it did."""
        grid = self.grid.copy()
        for rect in rects:
            c0 = int(np.floor((rect.x0 - self.inner.x0) / CHECK_GRID_M))
            c1 = int(np.ceil((rect.x1 - self.inner.x0) / CHECK_GRID_M))
            r0 = int(np.floor((rect.y0 - self.inner.y0) / CHECK_GRID_M))
            r1 = int(np.ceil((rect.y1 - self.inner.y0) / CHECK_GRID_M))
            grid[max(r0, 0):r1, max(c0, 0):c1] = 0
        if cv2.connectedComponents(grid, connectivity=4)[0] > 2:
            return False
        self.grid = grid
        self.placed.extend(rects)
        return True

    def _against_wall(self, width: float, depth: float, side: int) -> Rect:
        inner, rng = self.inner, self.rng
        if side in (0, 2):  # bottom / top wall: width runs along x
            x = _snap_to_corner(rng.uniform(inner.x0, max(inner.x0, inner.x1 - width)), width, inner.x0, inner.x1)
            y0 = inner.y0 if side == 0 else inner.y1 - depth
            return Rect(x, y0, x + width, y0 + depth)
        y = _snap_to_corner(rng.uniform(inner.y0, max(inner.y0, inner.y1 - width)), width, inner.y0, inner.y1)
        x0 = inner.x0 if side == 3 else inner.x1 - depth
        return Rect(x0, y, x0 + depth, y + width)

    def place(self, item: Furniture) -> None:
        if self.inner.area < item.min_room_area or self.rng.random() >= item.probability:
            return
        for _ in range(self.rng.randint(*item.count)):
            scale = self.rng.uniform(0.9, 1.1)
            width, depth = item.width * scale, item.depth * (scale if item.depth > 0.1 else 1.0)
            if item.placement == "wall-object":
                self._place_wall_object(item, width)
            elif item.placement == "wall":
                self._place_on_wall(item, width, depth)
            else:
                self._place_in_middle(item, width, depth)

    def _place_on_wall(self, item: Furniture, width: float, depth: float) -> None:
        for _ in range(PLACEMENT_ATTEMPTS):
            side = self.rng.randrange(4)
            rect = self._against_wall(width, depth, side)
            chair = self._chair_in_front(rect, side) if item.chairs[1] > 0 else None
            if (self._free(rect, 0.02) and self._leaves_no_pocket(rect)
                    and (chair is None or self._free(chair, 0.02))
                    and self._commit([rect] if chair is None else [rect, chair])):
                self._with_small_objects(item, self._object(item.type, rect, item.height, True), rect)
                if chair is not None:
                    self._object(CHAIR.type, chair, CHAIR.height, True)
                return

    def _chair_in_front(self, desk: Rect, side: int) -> Rect:
        cx, cy = (desk.x0 + desk.x1) / 2, (desk.y0 + desk.y1) / 2
        w, d = CHAIR.width / 2, CHAIR.depth
        if side == 0:
            return Rect(cx - w, desk.y1, cx + w, desk.y1 + d)
        if side == 2:
            return Rect(cx - w, desk.y0 - d, cx + w, desk.y0)
        if side == 3:
            return Rect(desk.x1, cy - w, desk.x1 + d, cy + w)
        return Rect(desk.x0 - d, cy - w, desk.x0, cy + w)

    def _place_in_middle(self, item: Furniture, width: float, depth: float) -> None:
        if self.rng.random() < 0.5:
            width, depth = depth, width
        inner = self.inner
        margin = CENTER_CLEARANCE_M + (CHAIR.depth if item.chairs[1] else 0.0)
        if inner.width < width + 2 * margin or inner.height < depth + 2 * margin:
            return
        for _ in range(PLACEMENT_ATTEMPTS):
            x = self.rng.uniform(inner.x0 + margin, inner.x1 - margin - width)
            y = self.rng.uniform(inner.y0 + margin, inner.y1 - margin - depth)
            rect = Rect(x, y, x + width, y + depth)
            chairs = self._chairs_around(rect, item.chairs)
            group = Rect(min(r.x0 for r in [rect, *chairs]), min(r.y0 for r in [rect, *chairs]),
                         max(r.x1 for r in [rect, *chairs]), max(r.y1 for r in [rect, *chairs]))
            if self._free(group, CENTER_CLEARANCE_M) and self._commit([group]):
                self._with_small_objects(item, self._object(item.type, rect, item.height, True), rect)
                for chair in chairs:
                    self._object(CHAIR.type, chair, CHAIR.height, True)
                return

    def _chairs_around(self, table: Rect, count_range: tuple[int, int]) -> list[Rect]:
        if count_range[1] == 0:
            return []
        count = self.rng.randint(*count_range)
        w, d = CHAIR.width, CHAIR.depth * 0.8
        horizontal = table.width >= table.height
        long_side = table.width if horizontal else table.height
        per_side = max(1, (count + 1) // 2)
        chairs = []
        for k in range(count):
            side, slot = k % 2, k // 2
            if slot >= per_side:
                break
            offset = (slot + 0.5) * long_side / per_side - w / 2
            if horizontal:
                x = table.x0 + offset
                chairs.append(Rect(x, table.y1, x + w, table.y1 + d) if side == 0
                              else Rect(x, table.y0 - d, x + w, table.y0))
            else:
                y = table.y0 + offset
                chairs.append(Rect(table.x1, y, table.x1 + d, y + w) if side == 0
                              else Rect(table.x0 - d, y, table.x0, y + w))
        return chairs

    def _place_wall_object(self, item: Furniture, width: float) -> None:
        for _ in range(PLACEMENT_ATTEMPTS):
            side = self.rng.randrange(4)
            rect = self._against_wall(width, item.depth, side)
            # hang it on the wall: from the wall's centre line to just inside its face
            if side == 0:
                rect = Rect(rect.x0, rect.y0 - self.wall_half, rect.x1, rect.y1)
            elif side == 2:
                rect = Rect(rect.x0, rect.y0, rect.x1, rect.y1 + self.wall_half)
            elif side == 3:
                rect = Rect(rect.x0 - self.wall_half, rect.y0, rect.x1, rect.y1)
            else:
                rect = Rect(rect.x0, rect.y0, rect.x1 + self.wall_half, rect.y1)
            if not any(rect.overlaps(r) for r in self.blocked):
                self._object(item.type, rect, item.height, False)
                return

    def _with_small_objects(self, item: Furniture, parent: WorldObject, rect: Rect) -> None:
        if not item.small:
            return
        self.surfaces.append(rect)
        for kind in self.rng.sample(item.small, self.rng.randint(1, min(4, len(item.small)))):
            self._small_object(kind, rect)

    def _small_object(self, kind: str, rect: Rect) -> None:
        half = SMALL_OBJECT_SIZE / 2
        x = self.rng.uniform(rect.x0 + half, max(rect.x0 + half, rect.x1 - half))
        y = self.rng.uniform(rect.y0 + half, max(rect.y0 + half, rect.y1 - half))
        self._object(kind, Rect(x - half, y - half, x + half, y + half), SMALL_OBJECT_SIZE, False)

    def scatter(self, count: int) -> None:
        """``count`` more small objects of the room's kinds on its furniture (ProcTHOR fills rooms richly)."""
        kinds = sorted({kind for item in CATALOGUE[self.room_type] for kind in item.small})
        for _ in range(count if self.surfaces and kinds else 0):
            self._small_object(self.rng.choice(kinds), self.rng.choice(self.surfaces))


def _unique_segments(segments: list[np.ndarray]) -> list[np.ndarray]:
    """The segments without repeats (two rooms sharing a wall both list it, in opposite directions)."""
    unique: dict[tuple, np.ndarray] = {}
    for segment in segments:
        key = tuple(sorted((round(float(x), 4), round(float(y), 4)) for x, y in segment))
        unique.setdefault(key, segment)
    return list(unique.values())


def generate_home(seed: int, rooms: int | list[str] | None = None, resolution: float = 0.02,
                  wall_thickness: float = 0.1, open_plan_probability: float = 0.35, notch_probability: float = 0.5,
                  furnish: bool = True, reachable: ReachableGrid | None = None, furniture_in_map: bool = True,
                  room_scale: float = 1.0, clutter: int = 0) -> Scene:
    """Generate one furnished home with ground truth.

    Parameters
    ----------
    seed : int
        Everything is drawn from this seed: the same seed gives the same home.
    rooms : int or list of str, optional
        How many rooms (1-10), or exactly which room types; drawn from the seed when omitted.
    resolution : float
        Metres per pixel of the map.
    wall_thickness : float
        Thickness of the walls in metres.
    open_plan_probability : float
        Chance that an adjacent kitchen and living room are open to each other instead of joined by a door.
    notch_probability : float
        Chance that a home of three rooms or more has an L-, T- or U-shaped outline instead of a rectangle.
    furnish : bool
        Place furniture and small objects (an empty home when false).
    reachable : ReachableGrid, optional
        Draw the map from AI2-THOR-like reachable positions (see :func:`.floorplan.plan_to_scene`).
    furniture_in_map : bool
        Whether furniture blocks the map (the objects are in the scene either way).
    room_scale : float
        Room areas are this times the usual ones (small homes below 1).
    clutter : int
        Further small objects per room, of the kinds its furniture carries.

    Returns
    -------
    Scene
        Map, ground truth (one room per generated room), world objects, and
        ``meta`` with the seed, room rectangles and doors.

    Raises
    ------
    SelrosError
        For a room count outside 1-10 or an unknown room type.
    """
    rng = random.Random(seed)
    if rooms is None:
        types = room_program(rng, rng.randint(1, MAX_ROOMS))
    elif isinstance(rooms, int):
        if not 1 <= rooms <= MAX_ROOMS:
            raise SelrosError(f"a generated home has 1 to {MAX_ROOMS} rooms, not {rooms}")
        types = room_program(rng, rooms)
    else:
        unknown = [t for t in rooms if t not in ROOM_TYPES]
        if unknown or not 1 <= len(rooms) <= MAX_ROOMS:
            raise SelrosError(f"rooms must list 1 to {MAX_ROOMS} room types among {', '.join(ROOM_TYPES)}; "
                              f"got {list(rooms)}")
        types = list(rooms)
    rects = layout_rooms(rng, types, notch_probability, room_scale)
    openings, links = connect_rooms(rng, types, rects, open_plan_probability)
    house = Rect(min(r.x0 for r in rects), min(r.y0 for r in rects), max(r.x1 for r in rects), max(r.y1 for r in rects))
    entrance = next((i for i, t in enumerate(types) if t in PUBLIC), 0)
    exterior = _exterior_edges(rects[entrance], house)
    if exterior:
        front_door = _door_on(rng, rng.choice(exterior))
        openings.append(front_door)
        links.append((entrance, entrance, front_door))

    objects: list[WorldObject] = []
    if furnish:
        for index, (room_type, rect) in enumerate(zip(types, rects)):
            blocked = [_clearance_rect(segment, DOOR_CLEARANCE_M) for a, b, segment in links if index in (a, b)]
            furnisher = _Furnisher(rng, index, room_type, rect.shrunk(wall_thickness / 2), wall_thickness / 2, blocked)
            for item in CATALOGUE[room_type]:
                furnisher.place(item)
            furnisher.scatter(clutter)
            objects.extend(furnisher.objects)

    plan = FloorPlan(
        rooms=[PlanRoom(f"room|{i}", t, r.polygon()) for i, (t, r) in enumerate(zip(types, rects))],
        walls=_unique_segments([edge for r in rects for edge in r.edges()]),
        openings=openings,
        objects=objects,
    )
    meta = {"seed": seed, "source": "home-simulator",
            "doors": [{"rooms": [f"room|{a}", f"room|{b}"], "segment": s.round(3).tolist()} for a, b, s in links]}
    return plan_to_scene(plan, f"home-{seed}", resolution=resolution, wall_thickness=wall_thickness, meta=meta,
                         reachable=reachable, furniture_in_map=furniture_in_map)


class HomeSimulator(Environment):
    """Procedurally generated furnished homes with ground truth (the default environment)."""

    class Params(MapRasterParams):
        seed: int = Field(default=0, ge=0, description="seed of the home; the same seed gives the same home")
        rooms: int | list[str] | None = Field(
            default=None, description="number of rooms (1-10) or the list of room types; drawn from the seed if unset")
        resolution: float = Field(default=0.02, gt=0, description="metres per pixel of the map")
        wall_thickness: float = Field(default=0.1, gt=0, le=0.5, description="wall thickness in metres")
        open_plan_probability: float = Field(
            default=0.35, ge=0, le=1, description="chance that an adjacent kitchen and living room share no wall")
        notch_probability: float = Field(
            default=0.5, ge=0, le=1, description="chance that a home of 3+ rooms has an L-, T- or U-shaped outline")
        furnish: bool = Field(default=True, description="place furniture and small objects")
        room_scale: float = Field(default=1.0, gt=0, le=4, description="room areas are this times the usual ones")
        clutter: int = Field(default=0, ge=0, le=100, description="further small objects per room on its furniture")

    def load(self) -> Scene:
        p = self.params
        return generate_home(p.seed, rooms=p.rooms, resolution=p.resolution, wall_thickness=p.wall_thickness,
                             open_plan_probability=p.open_plan_probability, notch_probability=p.notch_probability,
                             furnish=p.furnish, reachable=p.reachable_grid(), furniture_in_map=p.furniture_in_map,
                             room_scale=p.room_scale, clutter=p.clutter)
