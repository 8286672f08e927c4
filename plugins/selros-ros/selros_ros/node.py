"""``selros-ros-node``: a ROS 2 node (rclpy) that serves a recipe on every new /map.

rclpy comes with a ROS 2 installation, not from PyPI, so it is imported only when the
node starts. Everything but the rclpy calls (message conversion, the latest-map runner)
lives in :mod:`selros_ros.messages`, :mod:`selros_ros.scheduler` and
:mod:`selros_ros.service`, which the rosbridge client shares.

ROS parameters: ``recipe`` (required), ``map_topic``, ``rooms_topic``, ``names_topic``,
``outlines_topic``, ``semantic_topic``, ``frame_id`` (empty: the map's frame),
``debounce_s`` and ``trigger_service``.
"""

from __future__ import annotations

import sys
from typing import Any

from selros_core import SelrosError

from .messages import Topics, to_json
from .service import MapService

EXIT_BAD_INPUT = 2
NO_RCLPY = ("selros-ros-node needs ROS 2's rclpy, which comes with a ROS 2 installation (not from PyPI), and it "
            "cannot be imported here ({error}); source ROS 2 first, e.g. `source /opt/ros/jazzy/setup.bash`, "
            "or use `selros ros-bridge` on a machine without ROS 2")


def node_parameters() -> dict[str, Any]:
    """The node's ROS parameters and their defaults."""
    topics = {f"{key}_topic": info.default for key, info in Topics.model_fields.items()}
    return {"recipe": "", **topics, "frame_id": "", "debounce_s": 1.0, "trigger_service": "/selros/trigger"}


def main(argv: list[str] | None = None) -> int:
    try:
        import rclpy
        from nav_msgs.msg import OccupancyGrid
        from rclpy.node import Node
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
        from rosidl_runtime_py.set_message import set_message_fields
        from std_msgs.msg import String
        from std_srvs.srv import Trigger
        from visualization_msgs.msg import MarkerArray
    except ImportError as error:
        print(f"selros-ros-node: error: {NO_RCLPY.format(error=error)}", file=sys.stderr)
        return EXIT_BAD_INPUT

    latched = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)  # map_server's QoS
    classes = {"nav_msgs/msg/OccupancyGrid": OccupancyGrid, "visualization_msgs/msg/MarkerArray": MarkerArray,
               "std_msgs/msg/String": String}

    class SemanticMapNode(Node):
        def __init__(self) -> None:
            super().__init__("selros")
            values = {name: self.declare_parameter(name, default).value for name, default in node_parameters().items()}
            topics = Topics(**{key: values[f"{key}_topic"] for key in Topics.model_fields})
            self.publishers_by_key = {key: self.create_publisher(classes[msgtype], topic, latched)
                                      for key, (topic, msgtype) in topics.outputs().items()}
            self.message_classes = {key: classes[msgtype] for key, (_, msgtype) in topics.outputs().items()}
            if not values["recipe"]:
                raise SelrosError("no recipe: start the node with --ros-args -p recipe:=PATH (e.g. "
                                  "examples/ros_bag.yaml)")
            self.map_service = MapService(values["recipe"], self.publish_results, float(values["debounce_s"]),
                                          values["frame_id"])
            self.create_subscription(OccupancyGrid, topics.map, self.map_service.on_map, latched)
            self.create_service(Trigger, values["trigger_service"], self.on_trigger)
            self.get_logger().info(f"serving {self.map_service.recipe.name}: {topics.map} -> "
                                   f"{', '.join(topic for topic, _ in topics.outputs().values())}")

        def publish_results(self, messages: dict[str, dict[str, Any]]) -> None:
            for key, message in messages.items():
                ros_message = self.message_classes[key]()
                set_message_fields(ros_message, to_json(message))
                self.publishers_by_key[key].publish(ros_message)

        def on_trigger(self, request: Any, response: Any) -> Any:
            response.success, response.message = self.map_service.trigger()
            return response

    rclpy.init(args=argv)
    node = None
    try:
        node = SemanticMapNode()
        rclpy.spin(node)
    except SelrosError as error:
        print(f"selros-ros-node: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        pass
    finally:
        if node is not None:
            node.map_service.close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
