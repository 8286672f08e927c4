"""Fixtures of the ROS tests: maps as OccupancyGrid messages, a recipe, and a rosbridge server.

The server speaks rosbridge's websocket protocol on 127.0.0.1 (websockets, real JSON ops): what a rosbridge client uses: ``advertise`` / ``unadvertise``, ``subscribe`` /
``unsubscribe``, ``publish`` (delivered to every subscriber; the last message of a topic
goes to new subscribers, as map_server's transient-local /map does), ``advertise_service``,
``call_service`` and ``service_response``. The test plays the ROS side with
:meth:`publish` (a ROS publisher) and :meth:`call_service` (a ROS service client), and
can drop every client connection to simulate a network failure.
"""

from __future__ import annotations

import asyncio
import itertools
import json
import math
import threading
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
from websockets.asyncio.server import ServerConnection, serve


class RosbridgeTestServer:
    def __init__(self) -> None:
        self.port = 0
        self.ops: list[dict[str, Any]] = []  # every op received from clients, in order
        self.published: dict[str, list[dict[str, Any]]] = {}  # topic -> messages clients published
        self.advertised: dict[str, str] = {}  # topic -> type
        self.services: dict[str, ServerConnection] = {}
        self.connections_opened = 0
        self._latched: dict[str, dict[str, Any]] = {}
        self._subscribers: dict[str, set[ServerConnection]] = {}
        self._clients: set[ServerConnection] = set()
        self._responses: dict[str, asyncio.Future] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()
        self._ready = threading.Event()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stopped: asyncio.Future | None = None
        self._thread = threading.Thread(target=lambda: asyncio.run(self._main()), daemon=True)

    @property
    def url(self) -> str:
        return f"ws://127.0.0.1:{self.port}"

    def __enter__(self) -> "RosbridgeTestServer":
        self._thread.start()
        if not self._ready.wait(10):
            raise RuntimeError("test rosbridge server did not start")
        return self

    def __exit__(self, *exc: Any) -> None:
        self._loop.call_soon_threadsafe(self._stopped.set_result, None)
        self._thread.join(10)

    async def _main(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._stopped = self._loop.create_future()
        async with serve(self._handle, "127.0.0.1", 0, max_size=None) as server:
            self.port = server.sockets[0].getsockname()[1]
            self._ready.set()
            await self._stopped

    async def _handle(self, connection: ServerConnection) -> None:
        self._clients.add(connection)
        self.connections_opened += 1
        try:
            async for raw in connection:
                await self._dispatch(connection, json.loads(raw))
        except Exception:
            pass  # a dropped client
        finally:
            self._clients.discard(connection)
            for subscribers in self._subscribers.values():
                subscribers.discard(connection)
            for name in [name for name, owner in self.services.items() if owner is connection]:
                del self.services[name]

    async def _dispatch(self, connection: ServerConnection, message: dict[str, Any]) -> None:
        with self._lock:
            self.ops.append(message)
        op = message["op"]
        if op == "advertise":
            self.advertised[message["topic"]] = message["type"]
        elif op == "subscribe":
            self._subscribers.setdefault(message["topic"], set()).add(connection)
            if message["topic"] in self._latched:
                await connection.send(json.dumps({"op": "publish", "topic": message["topic"],
                                                  "msg": self._latched[message["topic"]]}))
        elif op == "unsubscribe":
            self._subscribers.get(message["topic"], set()).discard(connection)
        elif op == "publish":
            with self._lock:
                self.published.setdefault(message["topic"], []).append(message["msg"])
            await self._deliver(message["topic"], message["msg"])
        elif op == "advertise_service":
            self.services[message["service"]] = connection
        elif op == "service_response":
            future = self._responses.pop(message.get("id"), None)
            if future is not None and not future.done():
                future.set_result(message)

    async def _deliver(self, topic: str, msg: dict[str, Any]) -> None:
        self._latched[topic] = msg
        for subscriber in list(self._subscribers.get(topic, ())):
            await subscriber.send(json.dumps({"op": "publish", "topic": topic, "msg": msg}))

    def _call(self, coroutine, timeout: float = 10.0) -> Any:
        return asyncio.run_coroutine_threadsafe(coroutine, self._loop).result(timeout)

    def publish(self, topic: str, msg: dict[str, Any]) -> None:
        """Publish as a ROS node would (latched: later subscribers get it too)."""
        self._call(self._deliver(topic, msg))

    def call_service(self, service: str, args: dict[str, Any] | None = None, timeout: float = 10.0) -> dict[str, Any]:
        """Call a service a client advertised; returns the ``service_response`` op."""
        async def call() -> dict[str, Any]:
            call_id = f"call_service:{service}:{next(self._ids)}"
            future = self._loop.create_future()
            self._responses[call_id] = future
            await self.services[service].send(json.dumps({"op": "call_service", "id": call_id, "service": service,
                                                          "args": args or {}}))
            return await asyncio.wait_for(future, timeout)

        return self._call(call(), timeout + 1)

    def drop_clients(self) -> None:
        """Close every client connection, as a network failure or a restarted rosbridge would."""
        async def drop() -> None:
            for connection in list(self._clients):
                connection.transport.abort()

        self._call(drop())

    def wait_for(self, condition: Callable[[], bool], timeout: float = 15.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self._lock:
                if condition():
                    return True
            time.sleep(0.02)
        return False


@pytest.fixture
def rosbridge():
    """A running test rosbridge server."""
    with RosbridgeTestServer() as server:
        yield server


def two_room_free() -> np.ndarray:
    """100 x 200 cells: two 4 m rooms joined by a door, at 0.05 m per cell."""
    free = np.zeros((100, 200), bool)
    free[10:90, 10:95] = True
    free[10:90, 105:190] = True
    free[45:55, 95:105] = True
    return free


def grid_dict(free: np.ndarray, resolution: float = 0.05, origin=(-2.5, 1.25, 0.0), stamp=(1700000000, 5),
              frame_id: str = "map", unknown_rows: int = 4) -> dict:
    """A nav_msgs/OccupancyGrid as rosbridge sends it: free 0, walls 100, the top rows unknown (-1)."""
    values = np.where(free, 0, 100).astype(np.int8)
    values[:unknown_rows] = -1
    x, y, yaw = origin
    return {"header": {"stamp": {"sec": stamp[0], "nanosec": stamp[1]}, "frame_id": frame_id},
            "info": {"map_load_time": {"sec": stamp[0], "nanosec": stamp[1]}, "resolution": resolution,
                     "width": free.shape[1], "height": free.shape[0],
                     "origin": {"position": {"x": x, "y": y, "z": 0.0},
                                "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}}},
            "data": values[::-1].ravel().tolist()}


@pytest.fixture
def two_rooms() -> np.ndarray:
    return two_room_free()


@pytest.fixture
def make_grid():
    """The OccupancyGrid builder, for tests that vary origin, resolution or data."""
    return grid_dict


RECIPE = """
name: ros-test
segmenter: {name: distance}
detector: null
labeler: {name: hierarchical}
backend: {name: offline}
"""


@pytest.fixture
def recipe(tmp_path) -> Path:
    path = tmp_path / "ros_test.yaml"
    path.write_text(RECIPE)
    return path
