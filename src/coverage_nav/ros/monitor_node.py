"""coverage_monitor: sweeps the coverage disc along the localized pose (TF map->base_link)
into /coverage/grid (OccupancyGrid: 100 covered, 0 to cover, -1 outside the area) and
/coverage/percent. The area is /coverage_area (latched), else all free cells of /map.
/coverage/reset (std_srvs/Trigger) forgets what was covered.

It is what the robot believes; the simulator's recorder (/ground_truth/coverage_percent)
is the truth. Both use coverage_nav.coverage.CoverageGrid with the same disc, so on a
perfect localization they agree cell for cell.
"""
from __future__ import annotations

import math
import threading

import rospy
import tf2_ros
from geometry_msgs.msg import PolygonStamped
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Float32
from std_srvs.srv import Trigger, TriggerResponse

from coverage_nav.coverage import CoverageFootprint, CoverageGrid
from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.ros.grid_msgs import gridmap_to_msg, msg_to_gridmap, quaternion_to_yaw
from coverage_nav.ros.robot_params import robot_from_params


class CoverageMonitor:
    def __init__(self):
        p = lambda name: rospy.get_param("~" + name)  # noqa: E731 - all come from the yaml
        self.radius = robot_from_params().coverage_radius
        self.map_frame, self.base_frame = p("map_frame"), p("base_frame")
        self.jump = float(p("jump_distance"))
        self.lock = threading.Lock()
        self.grid = None            # GridMap of /map
        self.area = None            # polygon or None
        self.coverage = None        # CoverageGrid
        self.last = None
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.pub_grid = rospy.Publisher("/coverage/grid", OccupancyGrid, queue_size=1, latch=True)
        self.pub_pct = rospy.Publisher("/coverage/percent", Float32, queue_size=1, latch=True)
        rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1)
        rospy.Subscriber("/coverage_area", PolygonStamped, self._on_area, queue_size=1)
        rospy.Service("/coverage/reset", Trigger, self._on_reset)
        rospy.Timer(rospy.Duration(1.0 / float(p("rate"))), self._sample)
        rospy.Timer(rospy.Duration(1.0 / float(p("publish_rate"))), self._publish)

    # --- inputs ------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid = msg_to_gridmap(msg)
        except ValueError as exc:
            rospy.logerr("coverage_monitor: bad /map: %s", exc)
            return
        with self.lock:
            self.grid = grid
            self._rebuild()

    def _on_area(self, msg: PolygonStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self.map_frame:
            rospy.logerr("coverage_monitor: /coverage_area in frame '%s', expected '%s'; ignored",
                         msg.header.frame_id, self.map_frame)
            return
        try:
            area = validate_polygon([[q.x, q.y] for q in msg.polygon.points], "/coverage_area")
        except PolygonError as exc:
            rospy.logerr("coverage_monitor: %s; ignored", exc)
            return
        with self.lock:
            self.area = area
            self._rebuild()

    def _rebuild(self) -> None:
        """A new map or area starts the coverage afresh (caller holds the lock)."""
        if self.grid is None:
            return
        mask = self.grid.free_mask()
        if self.area is not None:
            mask &= rasterize_polygon(self.grid, self.area)
        self.coverage = CoverageGrid(self.grid, mask, CoverageFootprint(radius=self.radius))
        self.last = None
        rospy.loginfo("coverage_monitor: %d cells to cover", int(mask.sum()))

    def _on_reset(self, _req):
        with self.lock:
            if self.coverage is None:
                return TriggerResponse(success=False, message="no /map yet")
            self.coverage.reset()
            self.last = None
        self._publish(None)
        return TriggerResponse(success=True, message="coverage reset")

    # --- the loop ----------------------------------------------------------------------
    def _pose(self):
        try:
            t = self.tf.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException):
            return None
        tr = t.transform
        return tr.translation.x, tr.translation.y, quaternion_to_yaw(tr.rotation)

    def _sample(self, _event) -> None:
        pose = self._pose()
        if pose is None:
            return
        with self.lock:
            if self.coverage is None:
                return
            if self.last is not None and math.hypot(pose[0] - self.last[0], pose[1] - self.last[1]) > self.jump:
                self.coverage.break_trajectory()
            self.coverage.add_pose(*pose)
            self.last = pose

    def _publish(self, _event) -> None:
        with self.lock:
            if self.coverage is None:
                return
            occ = self.coverage.as_occupancy()
            pct = self.coverage.percent()
            grid = self.grid.like(occ)
        self.pub_grid.publish(gridmap_to_msg(grid, rospy.Time.now(), self.map_frame))
        self.pub_pct.publish(Float32(pct))


def main() -> int:
    rospy.init_node("coverage_monitor")
    CoverageMonitor()
    rospy.spin()
    return 0
