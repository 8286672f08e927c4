"""ROS messages as plain data: nav_msgs/OccupancyGrid in, SeLRoS results out.

Messages are dicts in rosbridge's JSON layout (ROS 2 field names; numeric arrays may be
numpy arrays). The bag writer, the rosbridge client and the ROS 2 node all convert
from these, so the three ways in publish the same messages. Incoming grids may be
dicts (rosbridge) or message objects (rosbags, rclpy): fields are read either way.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from selros_core import OCCUPIED, UNKNOWN, OccupancyMap, SelrosError
from selros_core.mapio import check_resolution, from_ros_occupancy_grid, label_colors
from selros_core.outputs import json_default, semantic_document

if TYPE_CHECKING:
    from selros_core.pipeline import RunResult

GRID = "nav_msgs/msg/OccupancyGrid"
MARKERS = "visualization_msgs/msg/MarkerArray"
STRING = "std_msgs/msg/String"
MARKER_TEXT, MARKER_LINE_LIST, MARKER_DELETE_ALL = 9, 5, 3
MAX_GRID_ROOM_ID = 127  # OccupancyGrid cells are int8
TEXT_HEIGHT_M = 0.35
OUTLINE_WIDTH_M = 0.05
DEFAULT_FRAME = "map"


class Topics(BaseModel):
    """Where the map comes from and where the results go (the item-1 topics)."""

    model_config = ConfigDict(extra="forbid")
    map: str = Field("/map", description="nav_msgs/OccupancyGrid input (map_server, slam_toolbox, cartographer)")
    rooms: str = Field("/selros/rooms", description="nav_msgs/OccupancyGrid: cell = room id, 0 none, -1 unknown")
    names: str = Field("/selros/room_names", description="visualization_msgs/MarkerArray: room labels at viewpoints")
    outlines: str = Field("/selros/room_outlines", description="visualization_msgs/MarkerArray: room outlines")
    semantic: str = Field("/selros/semantic", description="std_msgs/String: semantic.json")

    def outputs(self) -> dict[str, tuple[str, str]]:
        """Result key -> (topic, message type), for every published result."""
        return {"rooms": (self.rooms, GRID), "names": (self.names, MARKERS), "outlines": (self.outlines, MARKERS),
                "semantic": (self.semantic, STRING)}


def field(message: Any, name: str) -> Any:
    """A field of a message given as a dict (rosbridge) or as an object (rosbags, rclpy)."""
    if isinstance(message, Mapping):
        if name not in message:
            raise SelrosError(f"the OccupancyGrid message has no field {name!r}")
        return message[name]
    if not hasattr(message, name):
        raise SelrosError(f"the OccupancyGrid message has no field {name!r}")
    return getattr(message, name)


def stamp_of(header: Any) -> dict[str, int]:
    """A header's stamp as ROS 2 ``{sec, nanosec}`` (ROS 1 rosbridge sends ``secs`` / ``nsecs``)."""
    stamp = field(header, "stamp")
    if isinstance(stamp, Mapping) and "secs" in stamp:
        return {"sec": int(stamp["secs"]), "nanosec": int(stamp["nsecs"])}
    return {"sec": int(field(stamp, "sec")), "nanosec": int(field(stamp, "nanosec"))}


def pose_dict(pose: Any) -> dict[str, dict[str, float]]:
    position, orientation = field(pose, "position"), field(pose, "orientation")
    return {"position": {axis: float(field(position, axis)) for axis in "xyz"},
            "orientation": {axis: float(field(orientation, axis)) for axis in "xyzw"}}


def yaw_of(orientation: Mapping[str, float]) -> float:
    """Yaw in radians of a quaternion (0 for the all-zero quaternion some tools write)."""
    x, y, z, w = (orientation[axis] for axis in "xyzw")
    if x == y == z == w == 0:
        return 0.0
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def grid_from_message(message: Any, source: str = "OccupancyGrid") -> tuple[OccupancyMap, dict[str, Any]]:
    """Read a nav_msgs/OccupancyGrid into a map and its ROS frame.

    Parameters
    ----------
    message : dict or message object
        The grid: ``header``, ``info`` (resolution, width, height, origin) and ``data``
        (row-major from the origin, -1 unknown, 0..100 occupancy in percent).
    source : str
        Names the message in errors (a bag and topic, a rosbridge topic).

    Returns
    -------
    (OccupancyMap, frame): the map with its resolution and origin (x, y, yaw) as given, -1
    cells unknown; ``frame`` holds ``frame_id``, ``stamp`` and the exact origin pose, which
    the published results copy.
    """
    try:
        header, info = field(message, "header"), field(message, "info")
        width, height = int(field(info, "width")), int(field(info, "height"))
        resolution = float(field(info, "resolution"))
        origin = pose_dict(field(info, "origin"))
        data = np.asarray(field(message, "data"))
        frame = {"frame_id": str(field(header, "frame_id")) or DEFAULT_FRAME, "stamp": stamp_of(header),
                 "origin": origin}
    except SelrosError as error:
        raise SelrosError(f"{source}: {error}; expected a nav_msgs/OccupancyGrid") from None
    except (TypeError, ValueError) as error:
        raise SelrosError(f"{source} is not a valid nav_msgs/OccupancyGrid ({error})") from None
    if not math.isfinite(resolution) or resolution <= 0:
        raise SelrosError(f"{source}: info.resolution is {resolution}; it must be a positive number of metres per "
                          "cell (map_server maps use 0.05)")
    check_resolution(resolution, source)
    if width <= 0 or height <= 0:
        raise SelrosError(f"{source}: the grid is {width} x {height} cells; width and height must be positive")
    if data.size != width * height:
        raise SelrosError(f"{source}: data has {data.size} cells but info.width x info.height is "
                          f"{width} x {height} = {width * height}; the grid is malformed")
    try:
        occupancy = from_ros_occupancy_grid(data, width, height, resolution,
                                            (origin["position"]["x"], origin["position"]["y"],
                                             yaw_of(origin["orientation"])))
    except SelrosError as error:
        raise SelrosError(f"{source}: {error}") from None
    if not occupancy.free.any():
        raise SelrosError(f"{source} has no free cell (values 0..20); nothing to segment")
    return occupancy, frame


def default_frame(occupancy: OccupancyMap, stamp: dict[str, int] | None = None) -> dict[str, Any]:
    """The frame of a map that did not come from ROS: frame ``map``, origin from the map's (x, y, yaw)."""
    x, y, yaw = occupancy.origin
    return {"frame_id": DEFAULT_FRAME, "stamp": stamp or {"sec": 0, "nanosec": 0},
            "origin": {"position": {"x": x, "y": y, "z": 0.0},
                       "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}}}


def _header(frame: dict[str, Any]) -> dict[str, Any]:
    return {"stamp": dict(frame["stamp"]), "frame_id": frame["frame_id"]}


def grid_message(values: np.ndarray, resolution: float, frame: dict[str, Any]) -> dict[str, Any]:
    """An OccupancyGrid of int8 ``values`` laid out as our maps (row 0 at the top)."""
    height, width = values.shape
    return {"header": _header(frame),
            "info": {"map_load_time": dict(frame["stamp"]), "resolution": resolution, "width": width,
                     "height": height, "origin": frame["origin"]},
            "data": np.ascontiguousarray(values[::-1]).astype(np.int8).ravel()}


def map_message(occupancy: OccupancyMap, frame: dict[str, Any]) -> dict[str, Any]:
    """The map as SeLRoS read it: 0 free, 100 occupied, -1 unknown."""
    values = np.zeros(occupancy.shape, np.int8)
    values[occupancy.cells == OCCUPIED] = 100
    values[occupancy.cells == UNKNOWN] = -1
    return grid_message(values, occupancy.resolution, frame)


def rooms_message(labels: np.ndarray, occupancy: OccupancyMap, frame: dict[str, Any]) -> dict[str, Any]:
    """The labelled grid: cell = room id, 0 outside every room, -1 where the map is unknown."""
    if labels.max(initial=0) > MAX_GRID_ROOM_ID:
        raise SelrosError(f"{int(labels.max())} rooms do not fit an OccupancyGrid (int8 cells hold room ids up to "
                          f"{MAX_GRID_ROOM_ID})")
    values = np.where(labels > 0, labels, np.where(occupancy.cells == UNKNOWN, -1, 0))
    return grid_message(values, occupancy.resolution, frame)


def _to_world(occupancy: OccupancyMap, rows: np.ndarray, cols: np.ndarray, z: float = 0.0) -> list[dict[str, float]]:
    """World points of pixel centres (the map's frame), through the grid's origin pose."""
    x, y = occupancy.pixel_to_world(rows, cols)
    return [{"x": float(a), "y": float(b), "z": z} for a, b in zip(np.atleast_1d(x), np.atleast_1d(y))]


def _color(bgr: np.ndarray, alpha: float = 1.0) -> dict[str, float]:
    return {"r": bgr[2] / 255.0, "g": bgr[1] / 255.0, "b": bgr[0] / 255.0, "a": alpha}


def _marker(frame: dict[str, Any], namespace: str, marker_id: int, marker_type: int, **fields: Any) -> dict[str, Any]:
    return {"header": _header(frame), "ns": namespace, "id": marker_id, "type": marker_type, "action": 0,
            "pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
            **fields}


def _delete_all(frame: dict[str, Any], namespace: str) -> dict[str, Any]:
    """First marker of every array: clears the rooms of the previous map in RViz and Foxglove."""
    return {**_marker(frame, namespace, 0, 0), "action": MARKER_DELETE_ALL}


def names_message(result: RunResult, frame: dict[str, Any]) -> dict[str, Any]:
    """Each room's label as a text marker at its viewpoint."""
    occupancy = result.scene.map
    markers = [_delete_all(frame, "selros_room_names")]
    for room, viewpoint in sorted(result.room_viewpoints.items()):
        position = _to_world(occupancy, np.array([viewpoint.row]), np.array([viewpoint.col]), z=0.3)[0]
        marker = _marker(frame, "selros_room_names", room, MARKER_TEXT,
                         scale={"x": 0.0, "y": 0.0, "z": TEXT_HEIGHT_M}, color={"r": 1.0, "g": 1.0, "b": 1.0, "a": 1.0},
                         text=result.improved.room_labels.get(room, f"Room{room}"))
        marker["pose"]["position"] = position
        markers.append(marker)
    return {"markers": markers}


def outlines_message(result: RunResult, frame: dict[str, Any], outlines: dict[int, list]) -> dict[str, Any]:
    """Each room's outline (its rings of (x, y) world points) as a line list, in the room's colour of overview.png."""
    colors = label_colors(int(result.improved.labels.max(initial=0)))
    markers = [_delete_all(frame, "selros_room_outlines")]
    for room in sorted(result.improved.rooms):
        points: list[dict[str, float]] = []
        for ring in outlines.get(room, []):
            corners = [{"x": x, "y": y, "z": 0.05} for x, y in ring]
            for start, end in zip(corners, corners[1:] + corners[:1]):
                points += [start, end]
        markers.append(_marker(frame, "selros_room_outlines", room, MARKER_LINE_LIST,
                               scale={"x": OUTLINE_WIDTH_M, "y": 0.0, "z": 0.0}, color=_color(colors[room]),
                               points=points))
    return {"markers": markers}


def semantic_message(document: dict[str, Any]) -> dict[str, Any]:
    """semantic.json (:func:`selros_core.outputs.semantic_document`) as a std_msgs/String."""
    return {"data": json.dumps(document, default=json_default)}


def result_messages(result: RunResult, frame: dict[str, Any] | None = None) -> dict[str, dict[str, Any]]:
    """Every published result of a run (keys of :meth:`Topics.outputs`), in the map's frame.

    ``frame`` defaults to the one the scene's map came with (``scene.meta["ros"]``), else ``map``.
    """
    frame = frame or result.scene.meta.get("ros") or default_frame(result.scene.map)
    document = semantic_document(result)
    outlines = {room["id"]: room["outline_m"] for room in document["rooms"]}  # computed once, for both
    return {"rooms": rooms_message(result.improved.labels, result.scene.map, frame),
            "names": names_message(result, frame), "outlines": outlines_message(result, frame, outlines),
            "semantic": semantic_message(document)}


def to_json(value: Any) -> Any:
    """A message dict with numpy values turned into JSON types (for rosbridge)."""
    if isinstance(value, Mapping):
        return {key: to_json(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(item) for item in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
