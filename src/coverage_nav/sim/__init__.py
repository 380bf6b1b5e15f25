"""Headless simulator of the robot and its world (ROS-free). See simulator.Simulator."""
