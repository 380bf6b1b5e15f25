"""Perception, ROS-free: moving obstacles tracked in the obstacle cloud (``tracks``) and
their prediction against the robot (``prediction``)."""
