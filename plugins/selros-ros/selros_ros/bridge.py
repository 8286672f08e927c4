"""``selros ros-bridge``: the node's job over rosbridge's websocket protocol (roslibpy), for robots
whose ROS environment you cannot install into."""

from __future__ import annotations

import argparse
import logging
import signal
import threading
from typing import Any

from selros_core import SelrosError
from selros_core.interfaces import Command

from .messages import GRID, Topics, to_json
from .service import MapService

log = logging.getLogger("selros.ros")

TRIGGER_TYPE = "std_srvs/srv/Trigger"


class RosBridgeClient:
    """Subscribes to the map over rosbridge, serves a recipe on it and publishes the results latched.

    When the connection drops, the error is logged, roslibpy reconnects (subscription and
    service are renewed) and the last results are published again once it is back.
    """

    def __init__(self, host: str, port: int, recipe: str, topics: Topics | None = None, debounce_s: float = 1.0,
                 frame_id: str = "", trigger_service: str = "/selros/trigger", connect_timeout_s: float = 10.0):
        self.url = f"ws://{host}:{port}"
        self.host, self.port = host, port
        self.topics = topics or Topics()
        self.trigger_service = trigger_service
        self.connect_timeout_s = connect_timeout_s
        self.service = MapService(recipe, self._publish, debounce_s, frame_id)
        self.ros: Any = None
        self._publishers: dict[str, Any] = {}
        self._connected_once = False

    def start(self) -> None:
        """Connect, subscribe, advertise; one clear error when rosbridge cannot be reached."""
        import roslibpy

        self.ros = roslibpy.Ros(host=self.host, port=self.port)
        try:
            self.ros.run(timeout=self.connect_timeout_s)
        except Exception as error:
            self._stop_reconnecting()
            self.service.close()
            raise SelrosError(f"cannot reach rosbridge at {self.url} within {self.connect_timeout_s:g} s "
                              f"({type(error).__name__}); start it on the robot with `ros2 launch rosbridge_server "
                              "rosbridge_websocket_launch.xml` and check --host / --port") from None
        self.ros.on("close", self._on_close)
        self.ros.on("ready", self._on_ready)
        roslibpy.Topic(self.ros, self.topics.map, GRID).subscribe(self.service.on_map)
        for key, (topic, msgtype) in self.topics.outputs().items():
            # re-advertised by our own publish after a reconnection, so that the results follow the advertisement
            self._publishers[key] = roslibpy.Topic(self.ros, topic, msgtype, latch=True, queue_size=1,
                                                   reconnect_on_close=False)
        roslibpy.Service(self.ros, self.trigger_service, TRIGGER_TYPE).advertise(self._on_trigger)
        log.info("serving %s over rosbridge %s: %s -> %s", self.service.recipe.name, self.url, self.topics.map,
                 ", ".join(topic for topic, _ in self.topics.outputs().values()))

    def _publish(self, messages: dict[str, dict[str, Any]]) -> None:
        import roslibpy

        if not self.ros.is_connected:
            log.error("rosbridge %s is not connected; the results are published when it is back", self.url)
            return
        for key, message in messages.items():
            self._publishers[key].publish(roslibpy.Message(to_json(message)))

    def _on_trigger(self, request: dict, response: dict) -> bool:
        response["success"], response["message"] = self.service.trigger()
        return True

    def _on_close(self, _proto: Any) -> None:
        log.error("lost the connection to rosbridge %s; reconnecting (the last results are published again)",
                  self.url)

    def _on_ready(self, _proto: Any) -> None:
        log.warning("reconnected to rosbridge %s", self.url)
        threading.Thread(target=self.service.republish, daemon=True).start()

    def _stop_reconnecting(self) -> None:
        stop = getattr(self.ros.factory, "stopTrying", None)
        if stop is not None:
            stop()

    def close(self) -> None:
        self.service.close()
        if self.ros is not None:
            self._stop_reconnecting()
            if self.ros.is_connected:
                self.ros.close()


class BridgeCommand(Command):
    """``selros ros-bridge --host H --port 9090 --recipe R``."""

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("--host", required=True, help="rosbridge host (the robot)")
        parser.add_argument("--port", type=int, default=9090, help="rosbridge websocket port")
        parser.add_argument("--recipe", required=True, help="recipe to run on every map (its input: is ignored)")
        parser.add_argument("--debounce", type=float, default=1.0, metavar="SECONDS",
                            help="a map must stay the latest this long before it is segmented")
        parser.add_argument("--frame", default="", help="frame of the results (default: the map's frame)")
        parser.add_argument("--trigger-service", default="/selros/trigger", help="std_srvs/Trigger: run now")
        parser.add_argument("--connect-timeout", type=float, default=10.0, metavar="SECONDS")
        for key, info in Topics.model_fields.items():
            parser.add_argument(f"--{key}-topic", default=info.default, help=info.description)

    def run(self, args: argparse.Namespace) -> None:
        topics = Topics(**{key: getattr(args, f"{key}_topic") for key in Topics.model_fields})
        client = RosBridgeClient(args.host, args.port, args.recipe, topics, args.debounce, args.frame,
                                 args.trigger_service, args.connect_timeout)
        client.start()
        print(f"serving {client.service.recipe.name} over rosbridge {client.url}: {topics.map} -> "
              f"{', '.join(topic for topic, _ in topics.outputs().values())}; trigger {args.trigger_service}; "
              "Ctrl-C (SIGINT) or SIGTERM stops", flush=True)
        stop = threading.Event()
        # Handlers of our own: a process started in the background of a shell, or by a supervisor,
        # may inherit SIGINT ignored, and a supervisor stops it with SIGTERM.
        previous = {number: signal.signal(number, lambda *_: stop.set()) for number in (signal.SIGINT, signal.SIGTERM)}
        try:
            stop.wait()
        finally:
            for number, handler in previous.items():
                signal.signal(number, handler)
            client.close()
