"""Registers the ROS plugins (imports neither rosbags nor roslibpy nor rclpy)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec

BAG_READER = "selros_ros.bags:BagMapReader"


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("environment", "rosbag", "selros_ros.bags:RosbagEnvironment",
                   "the nav_msgs/OccupancyGrid of a ROS 1 / ROS 2 bag (params bag, topic, stamp)"),
        PluginSpec("dataset", "rosbag", "selros_ros.bags:RosbagFolder",
                   "rosbag:DIR, every bag of a folder is a home (its /map topic)"),
        PluginSpec("map-reader", ".bag", BAG_READER, "ROS 1 bag: its OccupancyGrid on --topic (default /map)"),
        PluginSpec("map-reader", ".mcap", BAG_READER, "ROS 2 MCAP bag file: its OccupancyGrid on --topic"),
        PluginSpec("map-reader", ".db3", BAG_READER, "ROS 2 sqlite3 bag file: its OccupancyGrid on --topic"),
        PluginSpec("map-reader", "metadata.yaml", BAG_READER, "rosbag2 folder: its OccupancyGrid on --topic"),
        PluginSpec("exporter", "bag", "selros_ros.bags:BagExporter",
                   "also write the results as ROS messages: OUT.mcap, OUT.bag (ROS 1) or a new rosbag2 folder"),
        PluginSpec("command", "ros-bridge", "selros_ros.bridge:BridgeCommand",
                   "serve a recipe over rosbridge: segment every /map, publish rooms, names, outlines"),
    ]
