"""Plain data types shared by every stage: pydantic models holding numpy arrays."""

from __future__ import annotations

from typing import Any, Callable, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .errors import SelrosError
from .registry import describe_validation_error

FREE = 0
OCCUPIED = 1
UNKNOWN = 2

ROOM_TYPES = ("Kitchen", "LivingRoom", "Bedroom", "Bathroom")


class _ArrayModel(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True)


class OccupancyMap(_ArrayModel):
    """A 2D occupancy grid.

    ``cells[row, col]`` is FREE (0), OCCUPIED (1) or UNKNOWN (2). Row 0 is the top
    of the image; ``origin`` is the world pose (x, y, yaw) of the lower-left pixel's
    corner, as in ROS map_server.
    """

    cells: np.ndarray
    resolution: float = Field(gt=0, allow_inf_nan=False, description="metres per pixel")
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @field_validator("origin")
    @classmethod
    def _check_origin(cls, origin: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(np.isfinite(origin)):
            raise ValueError(f"origin must be three finite numbers (x, y, yaw), got {origin}")
        return origin

    @field_validator("cells")
    @classmethod
    def _check_cells(cls, cells: np.ndarray) -> np.ndarray:
        if not isinstance(cells, np.ndarray) or cells.ndim != 2 or cells.size == 0:
            raise ValueError("cells must be a non-empty 2D array")
        if cells.dtype != np.uint8:
            cells = cells.astype(np.uint8)
        if cells.max() > UNKNOWN:
            raise ValueError("cells must hold only FREE (0), OCCUPIED (1) or UNKNOWN (2)")
        return cells

    @classmethod
    def from_free(cls, free: np.ndarray, resolution: float, **kwargs: Any) -> "OccupancyMap":
        """Build a map from a boolean free-space mask (everything else occupied); see :meth:`checked`."""
        return cls.checked(cells=np.where(np.asarray(free, dtype=bool), FREE, OCCUPIED).astype(np.uint8),
                           resolution=resolution, **kwargs)

    @classmethod
    def checked(cls, **fields: Any) -> "OccupancyMap":
        """``OccupancyMap(**fields)``, a bad field reported as one :class:`SelrosError` (not pydantic's error).

        The cells must be a non-empty 2D array of FREE, OCCUPIED and UNKNOWN, the resolution a
        positive finite number and the origin three finite numbers.
        """
        try:
            return cls(**fields)
        except ValidationError as error:
            raise SelrosError(f"occupancy map: {describe_validation_error(error)}") from None

    @property
    def free(self) -> np.ndarray:
        return self.cells == FREE

    @property
    def shape(self) -> tuple[int, int]:
        return self.cells.shape  # type: ignore[return-value]

    def pixel_to_world(self, row: Any, col: Any) -> tuple[Any, Any]:
        """World (x, y) in metres of the centre of pixel (row, col), through the origin's position and yaw.

        Takes numbers or arrays of rows and columns; gives floats or arrays.
        """
        local_x = (np.asarray(col, dtype=float) + 0.5) * self.resolution
        local_y = (self.cells.shape[0] - np.asarray(row, dtype=float) - 0.5) * self.resolution
        x0, y0, yaw = self.origin
        cos, sin = np.cos(yaw), np.sin(yaw)
        x, y = x0 + cos * local_x - sin * local_y, y0 + sin * local_x + cos * local_y
        return (float(x), float(y)) if x.ndim == 0 else (x, y)

    def world_to_pixel(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the pixel containing world point (x, y): the inverse of :meth:`pixel_to_world`."""
        x0, y0, yaw = self.origin
        cos, sin = np.cos(yaw), np.sin(yaw)
        dx, dy = x - x0, y - y0
        local_x, local_y = cos * dx + sin * dy, -sin * dx + cos * dy
        col = int(np.floor(local_x / self.resolution))
        row = int(np.floor(self.cells.shape[0] - local_y / self.resolution))
        return row, col


class GroundTruth(_ArrayModel):
    """True rooms: a label image (0 = no room) and the type of each room id."""

    labels: np.ndarray
    types: dict[int, str] = Field(default_factory=dict)


class WorldObject(BaseModel):
    """An object of a simulated or recorded environment, in world metres."""

    id: str
    type: str
    x: float
    y: float
    footprint: list[tuple[float, float]] = Field(default_factory=list, description="polygon in world metres")
    height: float = 0.0
    obstacle: bool = True
    room: str | None = None


class View(BaseModel):
    """A camera pose: position in world metres, heading in degrees (0 = +x, counter-clockwise)."""

    x: float
    y: float
    heading: float


class Viewpoint(BaseModel):
    """Where a segment is observed from."""

    x: float
    y: float
    row: int
    col: int
    method: str


class DetectedObject(BaseModel):
    label: str
    score: float = 1.0
    box: tuple[float, float, float, float] | None = Field(default=None, description="x0, y0, x1, y1 in image pixels")
    position: tuple[float, float] | None = Field(
        default=None, description="where the object stands on the map, x, y in world metres (from depth, or the "
                                  "simulator); the pipeline counts a located object for the segment it stands in")


class Boundary(BaseModel):
    """The shared border between a segment and one neighbour."""

    neighbour: int
    length_m: float = Field(description="length of the shared border")
    kind: Literal["opening", "passage", "corner"] = Field(
        description="opening: wide shared border; passage: narrow, doorway-like; corner: touches only"
    )


class RoomInfo(BaseModel):
    """Facts about one segment (paper's R_s), plus what the reasoning can use."""

    id: int
    area_m2: float
    area_pct: float
    length_m: float
    width_m: float
    adjacent: list[int] = Field(default_factory=list)
    boundaries: list[Boundary] = Field(default_factory=list)
    centroid: tuple[float, float] = (0.0, 0.0)


class SegmentFacts(BaseModel):
    """Everything the semantic stage knows about one segment."""

    info: RoomInfo
    objects: list[str] = Field(default_factory=list)
    sightings: dict[str, int] = Field(
        default_factory=dict, description="label -> number of views it was detected in (empty for given lists)")
    best_score: dict[str, float] = Field(default_factory=dict, description="label -> highest detection score")
    seen_elsewhere: dict[int, dict[str, int]] = Field(
        default_factory=dict, description="other segment -> labels seen from this segment's viewpoint standing "
                                          "there -> number of views (located detections only)")
    viewpoint: Viewpoint | None = None


class SemanticInfo(BaseModel):
    """The semantic information I: one label ``<Type><n>`` per segment."""

    labels: dict[int, str]
    first_guess: dict[int, str] = Field(default_factory=dict)
    warnings: list[str] = Field(default_factory=list)
    fallback: list[int] = Field(default_factory=list, description="segments whose label is the labeler's own "
                                "fallback because the backend gave no usable answer for them")
    objects: dict[int, list[str]] = Field(default_factory=dict, description="the object labels each segment was "
                                          "labelled from (the merger compares the lists of two pieces)")

    def with_object_lists(self, segments: list[SegmentFacts]) -> SemanticInfo:
        """A copy in which every segment of ``segments`` that has no object list here gets its facts' list."""
        missing = {s.info.id: list(s.objects) for s in segments if s.info.id not in self.objects}
        return self.model_copy(update={"objects": {**self.objects, **missing}}) if missing else self


class Segmentation(_ArrayModel):
    """A label image (0 = no room, 1..N segments) and its per-segment facts."""

    labels: np.ndarray
    rooms: dict[int, RoomInfo] = Field(default_factory=dict)


class ImprovedSegmentation(_ArrayModel):
    """S': merged labels, the old id -> new id mapping and recomputed facts."""

    labels: np.ndarray
    mapping: dict[int, int]
    rooms: dict[int, RoomInfo] = Field(default_factory=dict)
    room_labels: dict[int, str] = Field(default_factory=dict)


class Scene(_ArrayModel):
    """One home as every stage sees it, whatever produced it.

    ``segmentation`` and ``objects`` are set when the input already provides them
    (a dataset with given segmentations and object lists); the pipeline then skips
    those stages. ``render`` returns an RGB frame for a view where an environment
    can render.
    """

    id: str
    map: OccupancyMap
    ground_truth: GroundTruth | None = None
    world_objects: list[WorldObject] = Field(default_factory=list)
    segmentation: np.ndarray | None = None
    objects: dict[int, list[str]] | None = None
    render: Callable[[View], np.ndarray] | None = Field(default=None, exclude=True)
    skipped: list[str] = Field(default_factory=list, description="what the reader could not use, and why")
    meta: dict[str, Any] = Field(default_factory=dict)


def room_type_of(label: str) -> str:
    """Normalise a room label to its type: 'Living room', 'livingroom', 'LivingRoom2' -> 'LivingRoom'.

    Labels that are none of the four ProcTHOR types are returned squashed but
    otherwise unchanged (e.g. 'Hallway3' -> 'Hallway').
    """
    squashed = "".join(ch for ch in label if ch.isalpha()).lower()
    for room_type in ROOM_TYPES:
        if squashed == room_type.lower():
            return room_type
    aliases = {"lounge": "LivingRoom", "bath": "Bathroom", "restroom": "Bathroom", "toilet": "Bathroom",
               "washroom": "Bathroom", "bedchamber": "Bedroom", "sittingroom": "LivingRoom"}
    return aliases.get(squashed, squashed[:1].upper() + squashed[1:])
