"""The drive off an edge: straight out of the virtual walls' inscribed zone, where
move_base finds no valid command and stays for good (the coordinator's Unstick)."""
from __future__ import annotations

import math


def drive_off_command(yaw: float, inward, speed: float) -> tuple:
    """(v, w) that drive a robot heading ``yaw`` off the edge whose unit inward normal is
    ``inward``: forward or backward, whichever leads off it, at ``speed``; a robot nearly
    parallel to the edge also turns (0.3 rad/s) so that the drive gets it off."""
    along = math.cos(yaw) * inward[0] + math.sin(yaw) * inward[1]
    turn = math.sin(yaw) * inward[0] - math.cos(yaw) * inward[1]   # inward to the right: < 0
    v = speed if along >= 0 else -speed
    w = 0.0 if abs(along) > 0.3 else -0.3 * math.copysign(1.0, turn) * math.copysign(1.0, v)
    return v, w
