# Rooms of a map recorded in a ROS bag, results written back as ROS messages.
#   python -m selros_ros.sample_bag run.mcap --seed 7        (a bag to try it with, from a generated home)
#   selros run examples/ros_bag.yaml --set input.environment.params.bag=run.mcap --bag out/ros_bag.mcap
# The bag: a ROS 1 .bag, a ROS 2 .mcap / .db3 file or a rosbag2 folder; the map: the last
# nav_msgs/OccupancyGrid on the topic, or the one recorded nearest `stamp` (seconds since the epoch).
# The same recipe serves the ROS 2 node and `selros ros-bridge` (they ignore input:).
name: ros_bag
description: a map from a ROS bag -> VRF -> offline reasoner on the room facts -> merge; results as ROS messages
input:
  environment:
    name: rosbag
    params: {bag: run.mcap, topic: /map, stamp: null}
segmenter: {name: vrf}
viewpoint: {method: inside}
detector: null        # a bag holds the map only: the rooms are named from their size, shape and neighbours
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros}}
backend: {name: offline}
merger: {name: adjacency}
