"""How regularly the mission tree was ticked (ROS-free): the coordinator's control loop.

Every behaviour that drives the base straight (GiveWay, Unstick, the arcs) acts once per
tick; a tick that comes late leaves the last command running for longer than it was
computed for. On a loaded machine at a real-time factor above 1 the ticks fall behind in
sim time, and the report says by how much, so that a near miss can be told from a slow loop.
"""
from __future__ import annotations

import numpy as np


class TickTiming:
    """Intervals between ticks (s, on the clock handed to ``tick``)."""

    def __init__(self, period: float, late_factor: float = 3.0):
        self.period = float(period)                 # s, the nominal interval (1 / tick_rate)
        self.late_after = late_factor * self.period  # s, a longer interval is a late tick
        self.last = None
        self.intervals = []

    def tick(self, now: float) -> float | None:
        """Notes a tick at ``now``; the interval since the last one when it was late."""
        last, self.last = self.last, float(now)
        if last is None or now < last:              # the first tick, or the clock went back
            return None
        gap = float(now) - last
        self.intervals.append(gap)
        return gap if gap > self.late_after else None

    def figures(self) -> dict:
        """Report figures: ticks, late ticks, the largest and the 99th-percentile interval."""
        if not self.intervals:
            return {"ticks": 0, "ticks_late": 0, "tick_interval_max_s": None, "tick_interval_p99_s": None}
        gaps = np.asarray(self.intervals)
        return {"ticks": int(len(gaps) + 1), "ticks_late": int((gaps > self.late_after).sum()),
                "tick_interval_max_s": float(gaps.max()), "tick_interval_p99_s": float(np.percentile(gaps, 99))}
