"""coverage_nav: coverage navigation for skid-steer outdoor vehicles (ROS-free cores).

The generated messages (coverage_nav.msg, coverage_nav.srv) live in the catkin devel
space; extend_path merges that folder with this one whichever comes first on sys.path.
"""
__path__ = __import__("pkgutil").extend_path(__path__, __name__)
