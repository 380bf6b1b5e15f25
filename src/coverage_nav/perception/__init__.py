"""Perception, ROS-free: moving obstacles tracked in the obstacle cloud (``tracks``)."""
