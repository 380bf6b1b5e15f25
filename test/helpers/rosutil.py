"""Small helpers shared by the integration tests (the process helpers live in
coverage_nav.ros.processes)."""
import time

from coverage_nav.ros.processes import RosProcesses, free_port  # noqa: F401


def wait_for(predicate, timeout: float = 10.0, period: float = 0.05) -> bool:
    """Poll ``predicate`` (wall time) until it is true or ``timeout`` s pass."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return False
