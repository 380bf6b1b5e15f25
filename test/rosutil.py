"""Kept for tests that import it by name: the helpers live in coverage_nav.ros.processes."""
from coverage_nav.ros.processes import RosProcesses, free_port  # noqa: F401
