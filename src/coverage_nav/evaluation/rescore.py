"""Re-score a recorded mission (mission.bag) without ROS, with the ``rosbags`` library:
the same figures as the live report (evaluation.mission_report), so a change to the scoring can
be checked against old runs."""
from __future__ import annotations

import math

import numpy as np
from rosbags.rosbag1 import Reader, ReaderError
from rosbags.typesys import Stores, get_typestore

from coverage_nav.evaluation.mission_report import boundary_violation, swept_coverage
from coverage_nav.gridmap import GridMap


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _grid(msg) -> GridMap:
    info = msg.info
    data = np.asarray(msg.data, np.int8).reshape(info.height, info.width)
    o = info.origin
    return GridMap(data, float(info.resolution), (o.position.x, o.position.y, _yaw(o.orientation)))


def read_mission(path: str) -> dict:
    """The mission's map, area, ground-truth trajectory (t, x, y, yaw) and last values."""
    store = get_typestore(Stores.ROS1_NOETIC)
    out = {"map": None, "area": None, "truth": [], "collisions": None, "believed": None,
           "true_percent": None, "plans": 0}
    try:
        _read_into(out, path, store)
    except ReaderError as exc:      # empty, truncated or not a bag: the caller names the bag
        raise ValueError(f"{path}: not a readable ROS 1 bag ({exc})") from None
    out["truth"] = np.asarray(sorted(out["truth"]), float).reshape(-1, 4)
    return out


TOPICS = ("/map", "/coverage_area", "/ground_truth/odom", "/sim/collisions", "/coverage/percent",
          "/ground_truth/coverage_percent", "/coverage_mission/plan")


def _read_into(out: dict, path: str, store) -> None:
    with Reader(path) as reader:
        # only the topics scored: others (/tf, ...) may have types the store lacks
        wanted = [c for c in reader.connections if c.topic in TOPICS]
        if not wanted:      # rosbags reads every connection when given none
            return
        for conn, _t, raw in reader.messages(connections=wanted):
            msg = store.deserialize_ros1(raw, conn.msgtype)
            topic = conn.topic
            if topic == "/map" and out["map"] is None:
                out["map"] = _grid(msg)
            elif topic == "/coverage_area":
                out["area"] = np.array([[p.x, p.y] for p in msg.polygon.points], float)
            elif topic == "/ground_truth/odom":
                p = msg.pose.pose
                t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
                out["truth"].append((t, p.position.x, p.position.y, _yaw(p.orientation)))
            elif topic == "/sim/collisions":
                out["collisions"] = int(msg.data)
            elif topic == "/coverage/percent":
                out["believed"] = float(msg.data)
            elif topic == "/ground_truth/coverage_percent":
                out["true_percent"] = float(msg.data)
            elif topic == "/coverage_mission/plan":
                out["plans"] += 1


def rescore(path: str, footprint, coverage_radius: float) -> dict:
    """Figures of docs/architecture.md §8 from the bag: ``true_coverage_percent`` recomputed by sweeping
    the disc along the recorded ground truth, ``boundary_violation_max_m``, collisions,
    ``execution_time_min`` (first to last ground-truth stamp), driven length."""
    rec = read_mission(path)
    if rec["map"] is None or rec["area"] is None:
        raise ValueError(f"{path}: no /map or /coverage_area recorded")
    truth = rec["truth"]
    if len(truth) == 0:
        raise ValueError(f"{path}: no /ground_truth/odom recorded")
    traj = truth[:, 1:]
    cov = swept_coverage(rec["map"], rec["area"], traj, coverage_radius)
    return {
        "true_coverage_percent": cov.percent(),
        "true_coverage_percent_recorded": rec["true_percent"],
        "coverage_percent": rec["believed"],
        "boundary_violation_max_m": boundary_violation(rec["area"], traj, footprint),
        "collisions": rec["collisions"],
        "execution_time_min": float(truth[-1, 0] - truth[0, 0]) / 60.0 if len(truth) > 1 else 0.0,
        "driven_length_m": float(np.hypot(*np.diff(traj[:, :2], axis=0).T).sum()) if len(traj) > 1 else 0.0,
        "plans": rec["plans"],
    }
