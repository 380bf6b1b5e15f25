"""What the mapping tools (scripts/map_site, scripts/map_from_bag) need from a running
``slam`` node: its per-scan update times, loop closures, optimised trajectory and maps,
and the ground truth to score them against; then the saved map and map_quality.json.

The tools start the stack; this module only listens, waits and writes.
"""
from __future__ import annotations

import json
import os
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from std_msgs.msg import Float32, UInt32

from coverage_nav.ros.grid_msgs import quaternion_to_yaw

SLAM_NS = "/slam"


class SlamWatch:
    """Collects the slam node's figures and the ground-truth track while it maps."""

    def __init__(self, truth_topic: str | None = "/ground_truth/odom", ns: str = SLAM_NS):
        self.lock = threading.Lock()
        self.update_ms: list = []
        self.loop_closures = 0
        self.trajectory = np.zeros((0, 3))      # stamp, x, y of the optimised keyframes
        self.truth: list = []                   # stamp, x, y
        self.maps = 0
        self.subs = [rospy.Subscriber(f"{ns}/update_ms", Float32, self._on_update, queue_size=100),
                     rospy.Subscriber(f"{ns}/loop_closures", UInt32, self._on_loops, queue_size=5),
                     rospy.Subscriber(f"{ns}/trajectory", Path, self._on_path, queue_size=2),
                     rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1)]
        if truth_topic:
            self.subs.append(rospy.Subscriber(truth_topic, Odometry, self._on_truth, queue_size=50))

    def _on_update(self, msg):
        with self.lock:
            self.update_ms.append(float(msg.data))

    def _on_loops(self, msg):
        with self.lock:
            self.loop_closures = int(msg.data)

    def _on_path(self, msg):
        rows = [(p.header.stamp.to_sec(), p.pose.position.x, p.pose.position.y) for p in msg.poses]
        with self.lock:
            self.trajectory = np.asarray(rows, float).reshape(-1, 3)

    def _on_map(self, _msg):
        with self.lock:
            self.maps += 1

    def _on_truth(self, msg):
        p = msg.pose.pose.position
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), p.x, p.y))

    def wait_ready(self, timeout: float) -> None:
        """Wall time: the node is up once it advertises its update topic."""
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            if any(name == f"{SLAM_NS}/update_ms" for name, _ in rospy.get_published_topics()):
                return
            time.sleep(0.2)
        raise RuntimeError(f"the slam node did not come up within {timeout:.0f} s")

    def figures(self) -> dict:
        with self.lock:
            ms = np.asarray(self.update_ms, float)
            return {"scans_processed": int(len(ms)),
                    "update_ms_median": round(float(np.median(ms)), 3) if len(ms) else None,
                    "update_ms_p95": round(float(np.percentile(ms, 95)), 3) if len(ms) else None,
                    "update_ms_max": round(float(ms.max()), 3) if len(ms) else None,
                    "loop_closures": self.loop_closures, "maps_published": self.maps}

    def tracks(self):
        with self.lock:
            return self.trajectory.copy(), np.asarray(self.truth, float).reshape(-1, 3)

    def close(self):
        for s in self.subs:
            s.unregister()


def save_final_map(out: str, timeout: float = 10.0) -> str:
    """The map of every scan so far, from the slam node's dynamic_map service (the latched
    /map may predate the last keyframes: the node republishes only on new scans), written
    as map_saver writes it (DIR/map.yaml + .pgm, trinary); returns the YAML path. Raises
    RuntimeError naming the service when there is no map."""
    from nav_msgs.srv import GetMap

    from coverage_nav.mapio import save_map
    from coverage_nav.ros.grid_msgs import msg_to_gridmap
    try:
        rospy.wait_for_service("/dynamic_map", timeout=timeout)
        grid = msg_to_gridmap(rospy.ServiceProxy("/dynamic_map", GetMap)().map)
    except (rospy.ROSException, rospy.ServiceException, ValueError) as exc:
        raise RuntimeError(f"no map from the slam node's /dynamic_map: {exc}") from exc
    yml, _ = save_map(grid, os.path.join(out, "map"))
    return yml


def score_and_write(out: str, map_yaml: str, watch: SlamWatch, world=None, extra=None) -> dict:
    """map_quality.json (and map_overlay.png with a world) in ``out``; returns the figures."""
    from coverage_nav.evaluation.map_quality import map_quality, overlay_png, trajectory_rmse
    from coverage_nav.evaluation.mission_report import truth_grid
    from coverage_nav.mapio import load_map
    built = load_map(map_yaml)
    estimate, truth = watch.tracks()
    figures = {"map": os.path.abspath(map_yaml)}
    figures.update(watch.figures())
    figures.update(trajectory_rmse(estimate, truth))
    if world is not None:
        true_grid = truth_grid(world)
        figures.update(map_quality(built, true_grid, world.start[:2]))
        overlay_png(built, true_grid, os.path.join(out, "map_overlay.png"), estimate)
        figures["world"] = world.path
    figures.update(extra or {})
    # The tracks behind trajectory_rmse_m, for plots and for checking it.
    np.savetxt(os.path.join(out, "trajectory_slam.csv"), estimate, delimiter=",", fmt="%.4f",
               header="stamp_s,x_m,y_m", comments="")
    if len(truth):
        np.savetxt(os.path.join(out, "trajectory_truth.csv"), truth, delimiter=",", fmt="%.4f",
                   header="stamp_s,x_m,y_m", comments="")
    with open(os.path.join(out, "map_quality.json"), "w") as f:
        json.dump(figures, f, indent=1)
    return figures


def first_truth_pose(bag_path: str, topic: str = "/ground_truth/odom"):
    """(x, y, yaw) of the first ground-truth message in a bag, or None."""
    import rosbag
    with rosbag.Bag(bag_path) as bag:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            p = msg.pose.pose
            return (p.position.x, p.position.y, quaternion_to_yaw(p.orientation))
    return None


RESULT_COLUMNS = (("occupied_f1", "occupied F1", "{:.3f}"), ("free_iou", "free IoU", "{:.3f}"),
                  ("max_wall_offset_m", "max wall offset m", "{:.3f}"),
                  ("trajectory_rmse_m", "trajectory RMSE m", "{:.3f}"),
                  ("loop_closures", "loop closures", "{}"), ("scans_processed", "scans", "{}"),
                  ("update_ms_median", "update ms (median)", "{:.1f}"),
                  ("update_ms_p95", "update ms (p95)", "{:.1f}"), ("wall_s", "wall s", "{:.0f}"))


def write_results(path: str, tool: str, label: str, figures: dict, settings: dict) -> None:
    """A docs/results table of one mapping run (results_file's header: commit, machine)."""
    from coverage_nav.evaluation import results_file
    row = [label] + [results_file.cell(figures.get(k), fmt) for k, _, fmt in RESULT_COLUMNS]
    body = results_file.table(["map of"] + [h for _, h, _ in RESULT_COLUMNS], [row])
    results_file.write(path, tool, f"Mapping: {label}", settings, body, notes=[
        "Map figures against the world's true walls and free space "
        "(coverage_nav.evaluation.map_quality); update ms is the slam node's wall time per "
        "processed scan."])


def print_figures(tool: str, figures: dict) -> None:
    keys = ("occupied_f1", "free_iou", "max_wall_offset_m", "trajectory_rmse_m", "loop_closures",
            "update_ms_median", "update_ms_p95", "wall_s")
    print(f"{tool}: " + "  ".join(f"{k} {figures.get(k)}" for k in keys if k in figures))
