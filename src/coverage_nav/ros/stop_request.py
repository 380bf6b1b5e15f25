"""SIGINT and SIGTERM as a flag that a node's loop polls, instead of rospy's handlers (the
simulator node's; no ROS import here, so that a script installs it before its imports).

rospy's handlers run the node's whole shutdown (unregistering at the master, closing every
connection) inside the handler, that is in the main thread at whatever line the signal
interrupted. When that line held one of rospy's non-reentrant locks (the master proxy's
during a get_param or a registration at start-up, as test_sim_shutdown_ros reproduces;
likewise a connection's queue lock during a publish), the handler waited for itself for
ever, and every later SIGINT or SIGTERM only re-entered the shutdown already under way: the
node ignored them until a SIGKILL and wrote no report. Installed first thing in scripts/sim,
the flag also catches a signal during the imports (one such SIGINT was seen lost: the node
started as if nothing had happened); the node then ends before it starts.
"""
from __future__ import annotations

import signal


class StopRequest:
    """The handler only records the signal; the loop ends, and the report and rospy's
    shutdown run from ordinary code (init_node with disable_signals=True). A second signal
    gets the default action, so a report that takes too long can still be cut short."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.signum = None

    def install(self) -> None:
        for sig in self.SIGNALS:
            signal.signal(sig, self._on_signal)

    def _on_signal(self, signum, _frame) -> None:
        self.signum = signum          # no locks, no I/O: this may run in the middle of anything
        for sig in self.SIGNALS:
            signal.signal(sig, signal.SIG_DFL)

    @property
    def requested(self) -> bool:
        return self.signum is not None
