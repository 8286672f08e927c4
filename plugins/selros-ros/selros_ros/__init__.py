"""SeLRoS for ROS: bags in and out (rosbags), a ROS 2 node (rclpy) and a rosbridge client (roslibpy)."""
