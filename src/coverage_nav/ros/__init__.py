"""Thin rospy adapters: message conversions and node classes over the ROS-free cores."""
