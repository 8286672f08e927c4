"""The rosbridge client against a rosbridge-protocol server on 127.0.0.1; the ROS 2 node without ROS 2."""

import importlib.util
import json
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from selros_core import Segmenter, SelrosError, use_registry
from selros_core.cli import main
from selros_core.registry import Registry
from selros_ros.bridge import RosBridgeClient
from selros_ros.node import main as node_main

OUTPUT_TOPICS = {"/selros/rooms": "nav_msgs/msg/OccupancyGrid", "/selros/room_names": "visualization_msgs/msg/MarkerArray",
                 "/selros/room_outlines": "visualization_msgs/msg/MarkerArray", "/selros/semantic": "std_msgs/msg/String"}


def semantic_count(server) -> int:
    return len(server.published.get("/selros/semantic", []))


@pytest.fixture
def bridge(rosbridge, recipe):
    client = RosBridgeClient("127.0.0.1", rosbridge.port, str(recipe), debounce_s=0.05, connect_timeout_s=5)
    client.start()
    yield client
    client.close()


def test_the_latched_map_is_segmented_and_results_published_in_its_frame(rosbridge, make_grid, two_rooms, recipe):
    rosbridge.publish("/map", make_grid(two_rooms, frame_id="level2", stamp=(77, 0)))  # before the client starts
    client = RosBridgeClient("127.0.0.1", rosbridge.port, str(recipe), debounce_s=0.05, connect_timeout_s=5)
    client.start()
    try:
        assert rosbridge.wait_for(lambda: semantic_count(rosbridge) == 1)
        assert {topic: kind for topic, kind in rosbridge.advertised.items()} == OUTPUT_TOPICS
        advertise_ops = [op for op in rosbridge.ops if op["op"] == "advertise"]
        assert all(op["latch"] for op in advertise_ops)
        subscribe = next(op for op in rosbridge.ops if op["op"] == "subscribe")
        assert (subscribe["topic"], subscribe["type"]) == ("/map", "nav_msgs/msg/OccupancyGrid")
        rooms = rosbridge.published["/selros/rooms"][0]
        assert rooms["header"] == {"stamp": {"sec": 77, "nanosec": 0}, "frame_id": "level2"}
        cells = np.array(rooms["data"]).reshape(100, 200)
        assert sorted(set(cells.ravel())) == [-1, 0, 1, 2]  # two rooms, unknown kept
        semantic = json.loads(rosbridge.published["/selros/semantic"][0]["data"])
        names = [m["text"] for m in rosbridge.published["/selros/room_names"][0]["markers"] if m["action"] == 0]
        assert sorted(names) == sorted(room["label"] for room in semantic["rooms"]) and len(names) == 2
    finally:
        client.close()


def test_trigger_service_runs_the_latest_map_again(rosbridge, bridge, make_grid, two_rooms):
    assert rosbridge.wait_for(lambda: "/selros/trigger" in rosbridge.services)
    answer = rosbridge.call_service("/selros/trigger")
    assert answer["result"] is True and answer["values"] == {"success": False, "message": "no map received yet"}
    rosbridge.publish("/map", make_grid(two_rooms))
    assert rosbridge.wait_for(lambda: semantic_count(rosbridge) == 1)
    answer = rosbridge.call_service("/selros/trigger")
    assert answer["values"]["success"] is True
    assert rosbridge.wait_for(lambda: semantic_count(rosbridge) == 2)


def test_a_bad_map_is_logged_and_the_next_one_served(rosbridge, bridge, make_grid, two_rooms, caplog):
    bad = make_grid(two_rooms)
    bad["info"]["resolution"] = 0.0
    rosbridge.publish("/map", bad)
    assert rosbridge.wait_for(lambda: "info.resolution is 0.0" in caplog.text, 10)
    short = make_grid(two_rooms)
    short["data"] = short["data"][:-1]
    rosbridge.publish("/map", short)
    assert rosbridge.wait_for(lambda: "data has 19999 cells" in caplog.text, 10)
    assert semantic_count(rosbridge) == 0
    rosbridge.publish("/map", make_grid(two_rooms))
    assert rosbridge.wait_for(lambda: semantic_count(rosbridge) == 1)


class GatedSegmenter(Segmenter):
    """Halves the map at the door, but only once the test opens the gate (to drop the connection mid-run)."""

    entered = threading.Event()
    gate = threading.Event()

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

    def segment(self, occupancy):
        GatedSegmenter.entered.set()
        GatedSegmenter.gate.wait(20)
        labels = np.where(occupancy.free, 1, 0).astype(np.int32)
        labels[:, occupancy.shape[1] // 2:] *= 2
        return labels


def test_connection_dropped_mid_run_is_logged_and_results_arrive_after_reconnecting(
        rosbridge, make_grid, two_rooms, tmp_path, caplog):
    registry = Registry()
    registry.add("segmenter", "test-gated", GatedSegmenter)
    with use_registry(registry):
        recipe = tmp_path / "gated.yaml"
        recipe.write_text("segmenter: {name: test-gated}\ndetector: null\nlabeler: null\n")
        client = RosBridgeClient("127.0.0.1", rosbridge.port, str(recipe), debounce_s=0.0, connect_timeout_s=5)
        client.start()
        try:
            rosbridge.publish("/map", make_grid(two_rooms))
            assert GatedSegmenter.entered.wait(10)
            rosbridge.drop_clients()
            assert rosbridge.wait_for(lambda: "lost the connection to rosbridge" in caplog.text, 10)
            GatedSegmenter.gate.set()  # the run ends while the bridge is away or reconnecting
            assert rosbridge.wait_for(lambda: semantic_count(rosbridge) >= 1, 20)
            assert rosbridge.connections_opened == 2
            rooms = rosbridge.published["/selros/rooms"][-1]
            assert sorted(set(rooms["data"])) == [-1, 0, 1, 2]
            # after reconnecting the client subscribes again: a new map is served too
            assert rosbridge.wait_for(lambda: sum(op["op"] == "subscribe" for op in rosbridge.ops) == 2, 10)
            served = semantic_count(rosbridge)
            rosbridge.publish("/map", make_grid(two_rooms, stamp=(9, 9)))
            assert rosbridge.wait_for(lambda: semantic_count(rosbridge) > served)
        finally:
            client.close()


def test_unreachable_rosbridge_is_one_clear_error(recipe):
    client = RosBridgeClient("127.0.0.1", 9, str(recipe), connect_timeout_s=1)
    with pytest.raises(SelrosError, match=r"cannot reach rosbridge at ws://127.0.0.1:9 within 1 s"):
        client.start()


def test_bad_recipe_fails_before_connecting(tmp_path):
    recipe = tmp_path / "bad.yaml"
    recipe.write_text("segmenter: {name: no-such-segmenter}\n")
    with pytest.raises(SelrosError, match="unknown segmenter plugin 'no-such-segmenter'"):
        RosBridgeClient("127.0.0.1", 9, str(recipe))


@pytest.mark.parametrize("stop", ["SIGINT", "SIGTERM", "SIGINT, inherited ignored"])
def test_ros_bridge_command_serves_until_interrupted(rosbridge, recipe, make_grid, two_rooms, tmp_path, stop):
    command = [sys.executable, "-m", "selros_core.cli", "ros-bridge", "--host", "127.0.0.1", "--port",
               str(rosbridge.port), "--recipe", str(recipe), "--debounce", "0", "--rooms-topic", "/level2/rooms"]
    number = signal.SIGTERM if stop == "SIGTERM" else signal.SIGINT
    ignore_sigint = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if "ignored" in stop else None
    log = tmp_path / "stderr.txt"
    with log.open("w") as stderr:  # a file, not a pipe nobody reads: a chatty process never blocks on it
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=stderr, text=True,
                                   preexec_fn=ignore_sigint)
        try:
            assert process.stdout.readline().startswith("serving ros-test over rosbridge")
            rosbridge.publish("/map", make_grid(two_rooms))
            assert rosbridge.wait_for(lambda: "/level2/rooms" in rosbridge.published, 30)
        finally:
            process.send_signal(number)
            try:
                code = process.wait(45)  # closing waits up to 30 s for a run in progress
            except subprocess.TimeoutExpired:
                process.kill()
                code = "no exit 45 s after the signal"
    assert code == 0, f"{code}; stderr: {log.read_text()[-2000:]}"


def test_ros_bridge_command_reports_an_unreachable_bridge(recipe, capsys):
    assert main(["ros-bridge", "--host", "127.0.0.1", "--port", "9", "--recipe", str(recipe),
                 "--connect-timeout", "1"]) == 2
    assert "selros: error: cannot reach rosbridge at ws://127.0.0.1:9" in capsys.readouterr().err


@pytest.mark.skipif(importlib.util.find_spec("rclpy") is not None, reason="ROS 2 is installed here")
def test_node_without_ros2_says_what_to_do(capsys):
    assert node_main([]) == 2
    error = capsys.readouterr().err
    assert "selros-ros-node needs ROS 2's rclpy" in error and "source /opt/ros/jazzy/setup.bash" in error
