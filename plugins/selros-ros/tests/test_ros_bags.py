"""Bags in and out: OccupancyGrid -> bag -> map -> segmentation -> bag -> messages, in every bag format.

The input bags are written here with rosbags' own writer and message classes, as a
recording tool would; the outputs are read back with rosbags' reader.
"""

import json
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from rosbags.highlevel import AnyReader
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from selros_core import SelrosError
from selros_core.cli import main
from selros_core.registry import default_registry
from selros_ros.bags import read_grid, write_bag
from selros_ros.messages import GRID, default_frame, map_message, to_json
from selros_ros.preview import draw_results, main as preview_main
from selros_ros.sample_bag import main as sample_bag_main

FORMATS = ("run.mcap", "run_sqlite3", "run.bag")


def ros_message(typestore, msgtype: str, value):
    """A rosbags message built field by field from a rosbridge-style dict (ROS 1 headers get a seq)."""
    cls = typestore.types[msgtype]
    _, fields = typestore.fielddefs[msgtype]
    kwargs = {}
    for name, (_, desc) in fields:
        item = value.get(name, 0) if isinstance(value, dict) else value
        if name == "seq":
            kwargs[name] = 0
        elif isinstance(desc, str):
            kwargs[name] = ros_message(typestore, desc, item)
        elif name == "data":
            kwargs[name] = np.asarray(item, dtype=np.int8)
        else:
            kwargs[name] = item
    return cls(**kwargs)


def record(path: Path, messages: list[tuple[str, int, dict]], extra_topic: bool = True) -> Path:
    """Record (topic, time in ns, OccupancyGrid dict) as ROS 1 .bag, ROS 2 .mcap or a rosbag2 sqlite3 folder."""
    ros1 = path.suffix == ".bag"
    typestore = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    string = "std_msgs/msg/String"
    if ros1:
        writer = Writer1(path)
    else:
        folder = path.with_suffix("") if path.suffix else path
        writer = Writer2(folder, version=8,
                         storage_plugin=StoragePlugin.MCAP if path.suffix == ".mcap" else StoragePlugin.SQLITE3)
    writer.open()
    connections = {}
    for topic, _, _ in messages:
        if topic not in connections:
            connections[topic] = writer.add_connection(topic, GRID, typestore=typestore)
    chatter = writer.add_connection("/chatter", string, typestore=typestore) if extra_topic else None
    for topic, stamp_ns, grid in messages:
        message = ros_message(typestore, GRID, grid)
        raw = typestore.serialize_ros1(message, GRID) if ros1 else typestore.serialize_cdr(message, GRID)
        writer.write(connections[topic], stamp_ns, raw)
    if chatter is not None:
        hello = typestore.types[string](data="hello")
        writer.write(chatter, 1, typestore.serialize_ros1(hello, string) if ros1 else
                     typestore.serialize_cdr(hello, string))
    writer.close()
    if path.suffix == ".mcap":  # a single MCAP file, as Foxglove and ros2 bag record -s mcap keep them
        (folder / f"{folder.name}.mcap").rename(path)
        for leftover in folder.iterdir():
            leftover.unlink()
        folder.rmdir()
    return path


@pytest.fixture(scope="module")
def home_grid():
    """A generated home as an OccupancyGrid, with a rotated, offset origin and unknown cells around it."""
    scene = default_registry().create("environment", "home-simulator", {"seed": 4}).load()
    frame = default_frame(scene.map, {"sec": 1700000020, "nanosec": 250})
    frame["origin"] = {"position": {"x": -7.35, "y": 12.5, "z": 0.0},
                       "orientation": {"x": 0.0, "y": 0.0, "z": 0.25881904510252074, "w": 0.9659258262890683}}
    frame["frame_id"] = "map"
    return scene, to_json(map_message(scene.map, frame))


def bag_recipe(tmp_path: Path, bag: Path, **params) -> Path:
    recipe = tmp_path / "ros_bag.yaml"
    recipe.write_text(yaml.safe_dump({
        "name": "ros-bag", "input": {"environment": {"name": "rosbag", "params": {"bag": str(bag), **params}}},
        "segmenter": {"name": "distance"}, "detector": None, "labeler": {"name": "hierarchical"},
        "backend": {"name": "offline"}}))
    return recipe


def read_back(path: Path) -> dict[str, tuple[str, object, int]]:
    with AnyReader([path]) as reader:
        return {connection.topic: (connection.msgtype, reader.deserialize(raw, connection.msgtype), stamp)
                for connection, stamp, raw in reader.messages()}


@pytest.mark.parametrize("name", FORMATS)
def test_round_trip_through_every_bag_format(tmp_path, home_grid, name):
    scene, grid = home_grid
    older = json.loads(json.dumps(grid))
    older["data"] = [100] * len(grid["data"])  # an older, useless map: the last one must be used
    older["data"][:1000] = [0] * 1000
    bag = record(tmp_path / name, [("/map", 10**18, older), ("/map", 1700000020 * 10**9, grid)])
    out_bag = tmp_path / "results.mcap"
    assert main(["run", str(bag_recipe(tmp_path, bag)), "--out", str(tmp_path / "out"), "--bag", str(out_bag)]) == 0

    messages = read_back(out_bag)
    assert {topic: msgtype for topic, (msgtype, _, _) in messages.items()} == {
        "/map": GRID, "/selros/rooms": GRID, "/selros/room_names": "visualization_msgs/msg/MarkerArray",
        "/selros/room_outlines": "visualization_msgs/msg/MarkerArray", "/selros/semantic": "std_msgs/msg/String"}
    assert {stamp for _, _, stamp in messages.values()} == {1700000020 * 10**9}  # recorded when the map was
    improved = cv2.imread(str(tmp_path / "out" / "improved.png"), cv2.IMREAD_UNCHANGED).astype(np.int32)
    rooms = messages["/selros/rooms"][1]
    origin = rooms.info.origin
    assert (rooms.header.frame_id, rooms.header.stamp.sec, rooms.header.stamp.nanosec) == ("map", 1700000020, 250)
    assert (origin.position.x, origin.position.y) == (-7.35, 12.5)
    assert (origin.orientation.z, origin.orientation.w) == (0.25881904510252074, 0.9659258262890683)
    # info.resolution is a float32: the results carry exactly the value the input bag held
    assert rooms.info.resolution == read_grid(bag).map.resolution == np.float32(scene.map.resolution)
    cells = rooms.data.reshape(rooms.info.height, rooms.info.width)[::-1]
    assert ((cells > 0) == (improved > 0)).all() and (cells[improved > 0] == improved[improved > 0]).all()
    assert (cells[(improved == 0) & (scene.map.cells == 2)] == -1).all()
    assert (messages["/map"][1].data == np.asarray(grid["data"], np.int8)).all()  # the map exactly as it came

    semantic = json.loads((tmp_path / "out" / "semantic.json").read_text())
    assert json.loads(messages["/selros/semantic"][1].data) == semantic
    names = {m.id: m.text for m in messages["/selros/room_names"][1].markers if m.action == 0}
    assert names == {room["id"]: room["label"] for room in semantic["rooms"]}
    outlines = [m for m in messages["/selros/room_outlines"][1].markers if m.action == 0]
    assert sorted(m.id for m in outlines) == sorted(names) and all(m.header.frame_id == "map" for m in outlines)


@pytest.mark.parametrize("target", ["results.bag", "results_folder"])
def test_results_as_ros1_bag_or_rosbag2_folder(tmp_path, home_grid, target):
    _, grid = home_grid
    bag = record(tmp_path / "run.mcap", [("/map", 5 * 10**9, grid)])
    out = tmp_path / target
    assert main(["run", str(bag_recipe(tmp_path, bag)), "--out", str(tmp_path / "out"), "--bag", str(out)]) == 0
    messages = read_back(out)
    improved = cv2.imread(str(tmp_path / "out" / "improved.png"), cv2.IMREAD_UNCHANGED)
    rooms = messages["/selros/rooms"][1]
    assert rooms.data.reshape(rooms.info.height, rooms.info.width)[::-1].max() == improved.max() > 0
    assert (out / "metadata.yaml").is_file() == (target == "results_folder")


def test_stamp_picks_the_map_recorded_nearest(tmp_path, two_rooms, make_grid):
    first, second = make_grid(two_rooms), make_grid(two_rooms, origin=(5.0, 5.0, 0.0))
    bag = record(tmp_path / "run.mcap", [("/map", 100 * 10**9, first), ("/map", 200 * 10**9, second)])
    assert read_grid(bag).map.origin[:2] == (5.0, 5.0)
    assert read_grid(bag, stamp=130.0).map.origin[:2] == (-2.5, 1.25)
    assert read_grid(bag, stamp=170.0).map.origin[:2] == (5.0, 5.0)


def test_segment_command_reads_a_bag_topic(tmp_path, two_rooms, make_grid, capsys):
    bag = record(tmp_path / "run.mcap", [("/robot/map", 10**9, make_grid(two_rooms))])
    out = tmp_path / "labels.png"
    assert main(["segment", str(bag), "--topic", "/robot/map", "--algorithm", "distance", "--out", str(out)]) == 0
    assert cv2.imread(str(out), cv2.IMREAD_UNCHANGED).max() >= 2
    capsys.readouterr()
    assert main(["segment", str(bag), "--algorithm", "distance", "--out", str(out)]) == 2
    assert "has no topic /map; its OccupancyGrid topics: /robot/map" in capsys.readouterr().err


@pytest.mark.parametrize("break_bag, error", [
    (lambda path: path.write_bytes(b"\x89MCAP0\r\n" + bytes(range(256)) * 4), "is not a readable bag"),
    (lambda path: path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2]), "is not a readable bag"),
    (lambda path: path.write_bytes(b""), "is not a readable bag"),
])
def test_corrupt_bags_get_one_clear_error(tmp_path, two_rooms, make_grid, break_bag, error):
    bag = record(tmp_path / "run.mcap", [("/map", 10**9, make_grid(two_rooms))])
    break_bag(bag)
    with pytest.raises(SelrosError, match=error):
        read_grid(bag)


@pytest.mark.parametrize("topic, change, error", [
    ("/scan", None, "has no topic /scan; its OccupancyGrid topics: /map"),
    ("/chatter", None, "topic /chatter of bag .* carries std_msgs/msg/String, not nav_msgs/msg/OccupancyGrid"),
    ("/map", lambda g: g["info"].update(resolution=0.0), "info.resolution is 0.0; it must be a positive number"),
    ("/map", lambda g: g.update(data=g["data"][:100]), "data has 100 cells but info.width x info.height is"),
    ("/map", lambda g: g["info"]["origin"]["position"].update(x=float("nan")),
     r"/map in .*run.bag: occupancy map: origin: origin must be three finite numbers \(x, y, yaw\), got \(nan"),
])
def test_bad_bag_contents_get_one_clear_error(tmp_path, two_rooms, make_grid, topic, change, error):
    grid = make_grid(two_rooms)
    if change:
        change(grid)
    bag = record(tmp_path / "run.bag", [("/map", 10**9, grid)])
    with pytest.raises(SelrosError, match=error):
        read_grid(bag, topic)


def test_missing_bag_and_bad_targets_fail_before_any_work(tmp_path, two_rooms, make_grid, capsys):
    assert main(["run", str(bag_recipe(tmp_path, tmp_path / "nowhere.mcap")), "--out", str(tmp_path / "o")]) == 2
    assert "nowhere.mcap does not exist; give" in capsys.readouterr().err
    bag = record(tmp_path / "run.mcap", [("/map", 10**9, make_grid(two_rooms))])
    existing = tmp_path / "existing"
    existing.mkdir()
    for target, error in ((tmp_path / "out.txt", "write OUT.mcap"), (existing, "never overwritten")):
        assert main(["run", str(bag_recipe(tmp_path, bag)), "--out", str(tmp_path / "o"), "--bag", str(target)]) == 2
        assert error in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_a_failed_write_leaves_the_old_bag_and_no_temporary_files(tmp_path, two_rooms, make_grid):
    target = tmp_path / "results.mcap"
    target.write_bytes(b"the previous results")
    occupancy_grid = make_grid(two_rooms)
    broken = {"frame_id": "map", "stamp": {"sec": "soon"}}  # fails to serialise after the map was written
    with pytest.raises(ValueError):
        write_bag(target, [("/map", GRID, occupancy_grid), ("/bad", "std_msgs/msg/Header", broken)], 10**9)
    assert target.read_bytes() == b"the previous results"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.mcap"]


def test_a_folder_of_bags_is_a_dataset_scored_against_a_recorded_ground_truth(tmp_path, two_rooms, make_grid):
    folder = tmp_path / "bags"
    folder.mkdir()
    truth = make_grid(two_rooms)
    values = np.zeros(two_rooms.shape, np.int8)
    values[:, :100][two_rooms[:, :100]] = 1
    values[:, 100:][two_rooms[:, 100:]] = 2
    truth["data"] = values[::-1].ravel().tolist()
    record(folder / "kitchen_run.mcap", [("/map", 10**9, make_grid(two_rooms)), ("/rooms_gt", 10**9, truth)])
    record(folder / "office_run.bag", [("/map", 10**9, make_grid(two_rooms)), ("/rooms_gt", 10**9, truth)])
    record(folder / "lab_run", [("/map", 10**9, make_grid(two_rooms)), ("/rooms_gt", 10**9, truth)])
    (folder / "notes.txt").write_text("not a bag")
    reader = default_registry().create("dataset", "rosbag", {"ground_truth_topic": "/rooms_gt"})
    assert reader.home_ids(str(folder)) == ["kitchen_run", "lab_run", "office_run"]
    recipe = bag_recipe(tmp_path, folder / "unused.mcap")
    assert main(["eval", str(recipe), "--dataset", f"rosbag:{folder}", "--workers", "1", "--out",
                 str(tmp_path / "eval"), "--set", "dataset.ground_truth_topic=/rooms_gt"]) == 0
    metrics = json.loads((tmp_path / "eval" / "metrics.json").read_text())
    assert sorted(metrics["homes"]) == ["kitchen_run", "lab_run", "office_run"] and not metrics["failed"]
    assert all(home["gt_rooms"] == 2 and home["iou"] > 0.9 for home in metrics["homes"].values())


def test_listing_plugins_imports_no_ros_library():
    code = ("import sys; from selros_core.cli import main; main(['plugins']); "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'rosbags', 'roslibpy', 'rclpy', 'twisted', "
            "'autobahn', 'websockets'}))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.rstrip().endswith("[]")
    for listed in ("rosbag ", "ros-bridge", ".mcap", "metadata.yaml", "bag "):
        assert listed in done.stdout


def test_example_recipe_on_a_sample_bag_and_its_preview(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert sample_bag_main(["run.mcap", "--seed", "7"]) == 0
    recipe = Path(__file__).resolve().parents[3] / "examples" / "ros_bag.yaml"
    assert main(["run", str(recipe), "--out", "out", "--bag", "results.mcap"]) == 0
    image = draw_results(tmp_path / "results.mcap")
    semantic = json.loads((tmp_path / "out" / "semantic.json").read_text())
    grid = read_back(tmp_path / "results.mcap")["/selros/rooms"][1]
    assert image.shape[1] == 1000 or image.shape[0] == 1000
    assert max(image.shape[:2]) / min(image.shape[:2]) == pytest.approx(
        max(grid.info.width, grid.info.height) / min(grid.info.width, grid.info.height), rel=0.01)
    tints = {tuple(pixel) for pixel in image.reshape(-1, 3)[::97]}
    assert len(semantic["rooms"]) >= 2 and len(tints) > len(semantic["rooms"])
    capsys.readouterr()
    assert preview_main([str(tmp_path / "run.mcap"), "x.png"]) == 2  # the input bag holds no results
    assert "run.mcap has no /map and /selros/rooms; write one with `selros run ... --bag`" in \
        capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
