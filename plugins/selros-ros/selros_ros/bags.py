"""ROS 1 and ROS 2 bags in and out with ``rosbags`` (no ROS installation needed).

Readable: ROS 1 ``.bag`` files, ROS 2 ``.mcap`` and ``.db3`` files and rosbag2 folders
(``metadata.yaml`` with MCAP or sqlite3 storage). Written: a single ``.mcap`` file, a
ROS 1 ``.bag`` file, or a rosbag2 folder (sqlite3 storage) for a path without suffix;
always into a temporary path beside the target, moved into place when complete.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from selros_core import DatasetReader, Environment, GroundTruth, OccupancyMap, Scene, SelrosError
from selros_core.interfaces import Exporter, MapReader
from selros_core.outputs import check_writable

from .messages import GRID, Topics, default_frame, field, grid_from_message, map_message, result_messages

BAG_FILE_SUFFIXES = (".bag", ".mcap", ".db3")
BAG_KINDS = "a ROS 1 .bag file, a ROS 2 .mcap or .db3 file, or a rosbag2 folder (with metadata.yaml)"
WRITABLE = ("OUT.mcap (one MCAP file: Foxglove, ros2 bag), OUT.bag (ROS 1) or a new folder name OUT "
            "(a rosbag2 folder with sqlite3 storage)")


def is_bag(path: Path) -> bool:
    return (path.is_file() and path.suffix.lower() in BAG_FILE_SUFFIXES) or (path / "metadata.yaml").is_file()


def open_bag(path: Path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    if not path.exists():
        raise SelrosError(f"bag {path} does not exist; give {BAG_KINDS}")
    if not is_bag(path):
        raise SelrosError(f"{path} is not a bag; give {BAG_KINDS}")
    reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
    try:
        reader.open()
    except Exception as error:  # rosbags raises many kinds for a damaged file (reader, sqlite, struct, yaml)
        raise SelrosError(f"{path} is not a readable bag ({type(error).__name__}: {error}); give {BAG_KINDS}") from None
    return reader


def _pick(reader, path: Path, topic: str, stamp: float | None) -> tuple[Any, int]:
    """The OccupancyGrid on ``topic``: the last one, or the one recorded nearest ``stamp`` (seconds)."""
    grids = sorted(name for name, info in reader.topics.items() if info.msgtype == GRID)
    choose = (f"its OccupancyGrid topics: {', '.join(grids) or 'none'} (choose with selros segment --topic, or "
              "the topic of the rosbag environment in a recipe)")
    if topic not in reader.topics:
        raise SelrosError(f"bag {path} has no topic {topic}; {choose}")
    if reader.topics[topic].msgtype != GRID:
        raise SelrosError(f"topic {topic} of bag {path} carries {reader.topics[topic].msgtype}, not {GRID}; {choose}")
    connections = [c for c in reader.connections if c.topic == topic]
    chosen: tuple[int, bytes, Any] | None = None
    try:
        for connection, timestamp, raw in reader.messages(connections=connections):
            if chosen is None or (stamp is None and timestamp >= chosen[0]) or (
                    stamp is not None and abs(timestamp - stamp * 1e9) < abs(chosen[0] - stamp * 1e9)):
                chosen = (timestamp, raw, connection)
        if chosen is None:
            raise SelrosError(f"topic {topic} of bag {path} has no message")
        return reader.deserialize(chosen[1], chosen[2].msgtype), chosen[0]
    except SelrosError:
        raise
    except Exception as error:
        raise SelrosError(f"bag {path} is damaged: reading {topic} failed ({type(error).__name__}: {error})") from None


def read_grid(path: str | os.PathLike, topic: str = "/map", stamp: float | None = None,
              ground_truth_topic: str | None = None) -> Scene:
    """Read the map of a bag as a scene.

    Parameters
    ----------
    path : a ROS 1 ``.bag``, a ROS 2 ``.mcap`` / ``.db3`` file, or a rosbag2 folder
    topic : the nav_msgs/OccupancyGrid topic
    stamp : seconds since the epoch; None takes the last map message, else the one recorded nearest
    ground_truth_topic : an OccupancyGrid whose cell values are true room ids (as ``/selros/rooms``)

    Returns
    -------
    Scene with the map and, in ``meta["ros"]``, its frame id, stamp and exact origin pose.
    """
    path = Path(path)
    reader = open_bag(path)
    try:
        message, recorded = _pick(reader, path, topic, stamp)
        occupancy, frame = grid_from_message(message, f"{topic} in {path}")
        ground_truth = None
        if ground_truth_topic:
            truth, _ = _pick(reader, path, ground_truth_topic, recorded / 1e9)
            ground_truth = GroundTruth(labels=_room_ids(truth, occupancy, f"{ground_truth_topic} in {path}"))
    finally:
        reader.close()
    return Scene(id=path.stem if path.is_file() else path.name, map=occupancy, ground_truth=ground_truth,
                 meta={"ros": frame, "source": str(path), "topic": topic, "recorded_ns": recorded})


def _room_ids(message: Any, occupancy: OccupancyMap, source: str) -> np.ndarray:
    info = field(message, "info")
    shape = (int(field(info, "height")), int(field(info, "width")))
    data = np.asarray(field(message, "data")).astype(np.int32)
    if shape != occupancy.shape or data.size != shape[0] * shape[1]:
        raise SelrosError(f"{source}: the ground-truth grid is {shape[1]} x {shape[0]} cells with {data.size} "
                          f"values; the map is {occupancy.shape[1]} x {occupancy.shape[0]}")
    return np.maximum(data.reshape(shape)[::-1], 0)


def to_rosbags(typestore, msgtype: str, value: dict[str, Any] | None) -> Any:
    """A rosbags message of ``msgtype`` from a message dict; fields it does not give get ROS defaults."""
    from rosbags.typesys.base import Nodetype

    numeric = {"bool": np.bool_, "byte": np.uint8, "char": np.uint8, "octet": np.uint8, "float32": np.float32,
               "float64": np.float64, "int8": np.int8, "uint8": np.uint8, "int16": np.int16, "uint16": np.uint16,
               "int32": np.int32, "uint32": np.uint32, "int64": np.int64, "uint64": np.uint64}

    def convert(nodetype, desc, item):
        if nodetype == Nodetype.NAME:
            return to_rosbags(typestore, desc, item)
        if nodetype == Nodetype.BASE:
            base = desc[0]
            if base == "string":
                return str(item or "")
            if base == "bool":
                return bool(item)
            return numeric[base](item or 0).item()
        (sub_type, sub_desc), length = desc
        if sub_type == Nodetype.BASE and sub_desc[0] in numeric:
            array = np.asarray(item if item is not None else np.zeros(length if nodetype == Nodetype.ARRAY else 0),
                               dtype=numeric[sub_desc[0]])
            return array
        return [convert(sub_type, sub_desc, entry) for entry in (item or [])]

    _, fields = typestore.fielddefs[msgtype]
    value = value or {}
    return typestore.types[msgtype](**{name: convert(nodetype, desc, value.get(name))
                                       for name, (nodetype, desc) in fields})


def check_bag_target(path: Path) -> None:
    """Fail before any work if ``path`` is not a bag this writer can create."""
    suffix = path.suffix.lower()
    if suffix not in ("", ".mcap", ".bag"):
        raise SelrosError(f"--bag {path}: write {WRITABLE}")
    if suffix == "" and path.exists():
        raise SelrosError(f"--bag {path} exists; a rosbag2 folder is never overwritten: give a new folder name, "
                          "or OUT.mcap")
    if path.is_dir():
        raise SelrosError(f"--bag {path} is a folder; write {WRITABLE}")
    check_writable(path.parent)


def write_bag(path: str | os.PathLike, messages: list[tuple[str, str, dict[str, Any]]], timestamp_ns: int) -> Path:
    """Write ``(topic, type, message dict)`` triples at one time, latched, all or nothing."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    check_bag_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    suffix = path.suffix.lower()
    staging = Path(tempfile.mkdtemp(prefix=f".{path.name}-", dir=path.parent))
    try:
        if suffix == ".bag":
            typestore = get_typestore(Stores.ROS1_NOETIC)
            target = staging / path.name
            writer = Writer1(target)
            writer.open()
            for topic, msgtype, message in messages:
                connection = writer.add_connection(topic, msgtype, typestore=typestore, latching=1)
                writer.write(connection, timestamp_ns,
                             typestore.serialize_ros1(to_rosbags(typestore, msgtype, message), msgtype))
            writer.close()
        else:
            typestore = get_typestore(Stores.ROS2_HUMBLE)
            infinite = QosTime(0, 0)
            latched = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
                          infinite, infinite, QosLiveliness.AUTOMATIC, infinite, False)
            folder = staging / (path.stem if suffix == ".mcap" else path.name)
            writer = Writer2(folder, version=8,
                             storage_plugin=StoragePlugin.MCAP if suffix == ".mcap" else StoragePlugin.SQLITE3)
            writer.open()
            for topic, msgtype, message in messages:
                connection = writer.add_connection(topic, msgtype, typestore=typestore, offered_qos_profiles=[latched])
                writer.write(connection, timestamp_ns,
                             typestore.serialize_cdr(to_rosbags(typestore, msgtype, message), msgtype))
            writer.close()
            target = folder / f"{folder.name}.mcap" if suffix == ".mcap" else folder
        os.replace(target, path)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return path


def bag_messages(result, topics: Topics | None = None) -> tuple[list[tuple[str, str, dict[str, Any]]], int]:
    """The map and every result of a run as ``(topic, type, message)``, and the time to record them at."""
    topics = topics or Topics()
    frame = result.scene.meta.get("ros") or default_frame(
        result.scene.map, {"sec": int(time.time()), "nanosec": 0})
    published = result_messages(result, frame)
    messages = [(topics.map, GRID, map_message(result.scene.map, frame))]
    messages += [(topic, msgtype, published[key]) for key, (topic, msgtype) in topics.outputs().items()]
    stamp_ns = frame["stamp"]["sec"] * 10**9 + frame["stamp"]["nanosec"]
    recorded = result.scene.meta.get("recorded_ns") or stamp_ns or time.time_ns()
    return messages, int(recorded)


class BagExporter(Exporter):
    """The map, labelled grid, room names, outlines and semantic.json as ROS messages in a bag."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        topics: Topics = Field(default_factory=Topics)

    def check(self, path: Path) -> None:
        check_bag_target(Path(path))

    def export(self, result, path: Path) -> None:
        messages, recorded = bag_messages(result, self.params.topics)
        write_bag(path, messages, recorded)


class BagParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    topic: str = Field("/map", description="the nav_msgs/OccupancyGrid topic")
    stamp: float | None = Field(None, allow_inf_nan=False, description="seconds since the epoch: the map message "
                                "recorded nearest this; none: the last one")


class BagMapReader(MapReader):
    """The map of a bag (the last message on the topic, or the one nearest stamp)."""

    Params = BagParams

    def read(self, path: Path) -> OccupancyMap:
        return read_grid(path, self.params.topic, self.params.stamp).map


class RosbagEnvironment(Environment):
    """A home from the OccupancyGrid in a ROS 1 or ROS 2 bag."""

    class Params(BagParams):
        bag: Path = Field(description=BAG_KINDS)

    def load(self) -> Scene:
        return read_grid(self.params.bag, self.params.topic, self.params.stamp)


class RosbagFolder(DatasetReader):
    """Every bag of a folder is a home (rosbag:DIR); ground truth from an optional room-id grid topic."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        topic: str = Field("/map", description="the nav_msgs/OccupancyGrid topic of every bag")
        ground_truth_topic: str | None = Field(
            None, description="an OccupancyGrid whose cells are true room ids (like /selros/rooms), if recorded")

    def _bags(self, location: str) -> dict[str, Path]:
        folder = Path(location)
        if not folder.is_dir():
            raise SelrosError(f"rosbag dataset {location} is not a folder; give a folder of bags ({BAG_KINDS})")
        bags = {}
        for entry in sorted(folder.iterdir()):
            if not entry.name.startswith(".") and is_bag(entry):
                bags.setdefault(entry.stem if entry.is_file() else entry.name, entry)
        if not bags:
            raise SelrosError(f"{location} holds no bag; the rosbag dataset is a folder of {BAG_KINDS}")
        return bags

    def home_ids(self, location: str) -> list[str]:
        return list(self._bags(location))

    def load(self, location: str, home_id: str) -> Scene:
        bags = self._bags(location)
        if home_id not in bags:
            raise SelrosError(f"bag {home_id!r} is not in {location}; its bags are {', '.join(bags)}")
        return read_grid(bags[home_id], self.params.topic, ground_truth_topic=self.params.ground_truth_topic)
