"""coordinator node: the /coverage_mission action server around the behaviour tree of
coverage_nav.coordinator.bt.tree. Per goal: publish /coverage_area (latched, the virtual
walls), reset the coverage monitor, tick the tree on sim time, send feedback, and at the
end, whatever happened, stop the robot and write the report (and mission.bag). For rviz, a
latched MarkerArray on /coverage_mission/markers (coordinator.markers: area, sub-areas, plan,
next pose, state), published only when one of them changes.

Private parameters: config/coordinator.yaml (`mission:` and the node's own), plus
~report_dir (a fixed folder for the next missions, as run_sim_mission sets it). A relative
~report_root or ~report_dir is under $ROS_HOME (~/.ros), where roslaunch runs its nodes.
"""
from __future__ import annotations

import datetime
import os
import time
import traceback

import actionlib
import numpy as np
import py_trees
import rospy
import rospkg
from geometry_msgs.msg import Point, PolygonStamped, PoseWithCovarianceStamped, Twist
from nav_msgs.msg import OccupancyGrid, Path
from py_trees.common import Status
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from coverage_nav.coordinator.bt.tree import create_root
from coverage_nav.coordinator.config import MissionConfig, give_way_config
from coverage_nav.coordinator import markers
from coverage_nav.coordinator.localization import LocalizationWatch, LocalizationWatchConfig
from coverage_nav.coordinator.mission import MissionGoal, MissionState
from coverage_nav.coordinator.stages.area_check import MissionError, check_goal
from coverage_nav.coordinator.tick_timing import TickTiming
from coverage_nav.evaluation.mission_report import (boundary_violation, people_and_safety, physical_limit_min,
                                                    swept_coverage, terrain_report, write_report)
from coverage_nav.msg import CoverageMissionAction, CoverageMissionFeedback, CoverageMissionResult
from coverage_nav.planners.base import ALGORITHMS
from coverage_nav.ros.robot_params import robot_from_params
from coverage_nav.ros.grid_msgs import msg_to_gridmap
from coverage_nav.ros.mission_bag import MissionBag
from coverage_nav.ros.mission_io import (RosNavigation, RosPlanner, RosWorld, polygon_msg, stop_robot,
                                         truth_trajectory)
from coverage_nav.ros.moving_obstacles import feed_needed
from coverage_nav.ros.planner_service import poses_to_path


class Coordinator:
    def __init__(self):
        self.robot = robot_from_params()
        self.config = MissionConfig.from_dict(rospy.get_param("~mission", {}), self.robot)
        self.tick_rate = float(rospy.get_param("~tick_rate", 10.0))
        self.timing = TickTiming(1.0 / self.tick_rate)   # the running mission's tick intervals
        self.report_root = _under_ros_home(rospy.get_param("~report_root", "results"))
        self.report_dir = _under_ros_home(rospy.get_param("~report_dir", ""))
        self.record = bool(rospy.get_param("~record", True))
        self.map_msg = None
        self.safety_start = None       # the safety_limiter's counts when the mission began
        self.give_way = give_way_config(rospy.get_param("~give_way", {}), self.robot)
        moving = rospy.get_param("~moving_obstacles", {})   # the tracker: for GiveWay, people/tracks
        self.world = RosWorld("map", "base_link", rospy.get_param("~obstacle_topic", ""),
                              moving if feed_needed(moving, self.config.give_way) else None)
        self.area_pub = rospy.Publisher("/coverage_area", PolygonStamped, queue_size=1, latch=True)
        self.plan_pub = rospy.Publisher("/coverage_mission/plan", Path, queue_size=1, latch=True)
        self.marker_pub = rospy.Publisher("/coverage_mission/markers", MarkerArray, queue_size=1, latch=True)
        self.missions = 0              # goals so far: the markers' mission
        self.marker_keys = None        # (mission, static, progress) of the markers last published
        self.static_markers = []       # their converted static part (one conversion per plan)
        self.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1)
        self.localization = LocalizationWatch(
            LocalizationWatchConfig.from_dict(rospy.get_param("~localization_watch", {})))
        if self.localization.config.topic:
            rospy.Subscriber(self.localization.config.topic, PoseWithCovarianceStamped,
                             self._on_estimate, queue_size=5)
        self.server = actionlib.SimpleActionServer("/coverage_mission", CoverageMissionAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()
        rospy.loginfo("coordinator: /coverage_mission ready; reports go to %s",
                      self.report_dir or os.path.join(self.report_root, "coverage_mission-<stamp>"))

    def _on_map(self, msg):
        self.map_msg = msg

    def _on_estimate(self, msg):
        self.localization.update(msg.pose.covariance, rospy.get_time())

    # --- one mission ---------------------------------------------------------------------
    def execute(self, goal) -> None:
        started_wall = time.time()
        folder = self.report_dir or os.path.join(
            self.report_root, "coverage_mission-" + datetime.datetime.now().strftime("%Y%m%d-%H%M%S"))
        os.makedirs(folder, exist_ok=True)
        rospy.loginfo("coordinator: mission report in %s", folder)
        bag = self._start_bag(folder) if self.record else None
        mission, status, nav = None, "aborted", None
        try:
            mission, nav, status = self._run(goal)
        except Exception as exc:  # noqa: BLE001 - a mission must end with a result, never kill the node
            rospy.logerr("coordinator: mission failed: %s\n%s", exc, traceback.format_exc())
            if mission is not None:
                mission.abort(f"internal error: {exc}")
            status = "aborted"
            self._failed_reason = f"internal error: {exc}"
        finally:
            if nav is not None:
                nav.cancel()
            stop_robot(self.cmd_pub)
        self._finish(goal, mission, status, folder, bag, time.time() - started_wall)

    def _start_bag(self, folder):
        """The mission's recorder, or None (said in the log) when it cannot start: a mission
        runs and reports without its bag rather than not at all."""
        try:
            return MissionBag(os.path.join(folder, "mission.bag"))
        except (OSError, RuntimeError) as exc:
            rospy.logerr("coordinator: no mission.bag: %s", exc)
            return None

    def _mission_goal(self, goal) -> MissionGoal:
        area = np.array([[p.x, p.y] for p in goal.area.polygon.points], float).reshape(-1, 2)
        return MissionGoal(area, goal.algorithm or self.config.algorithm,
                           goal.navigation or self.config.navigation, float(goal.subarea_size))

    def _run(self, goal):
        """Ticks the tree to its end; returns (mission, nav, status)."""
        self._failed_reason = None
        deadline = time.time() + 10.0
        while self.map_msg is None and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        if self.map_msg is None:
            self._failed_reason = ("no /map received (coverage.launch map:= names the site's map_server YAML; "
                                   "map:='' needs /map from elsewhere)")
            return None, None, "aborted"
        grid = msg_to_gridmap(self.map_msg)
        mgoal = self._mission_goal(goal)
        mission = MissionState(mgoal, grid, self.config, clock=lambda: rospy.get_time(),
                               give_way_config=self.give_way)
        self.world.grid = grid
        self.world.truth = []
        self.safety_start = self.world.safety.counts   # the limiter's counts before this mission
        if _valid(mgoal, grid, self.config):
            # Only a goal that will run moves the virtual walls and the monitor's area.
            # Latched, as /map is: the mission's recorder (subscribed already) gets both.
            self.area_pub.publish(polygon_msg(mgoal.area, grid.frame_id))
        self._reset_monitor()
        server = self.config.navigation_servers.get(mgoal.navigation)
        nav = RosNavigation(server, self.config.server_timeout)
        root = create_root(mission, RosPlanner(mission, self.world), nav, self.world)
        rospy.loginfo("coordinator: mission %s / %s\n%s", mgoal.algorithm, mgoal.navigation,
                      py_trees.display.ascii_tree(root))
        rate = rospy.Rate(self.tick_rate)
        self.timing = TickTiming(1.0 / self.tick_rate)
        self.missions += 1
        plans_seen = 0
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                root.stop(Status.INVALID)
                mission.state = "cancelled"
                mission.log("cancelled")
                return mission, nav, "cancelled"
            lost = self.localization.lost(rospy.get_time())
            if lost and mission.abort_reason is None:
                rospy.logerr("coordinator: %s: stopping the mission", lost)
                mission.abort(lost)
            late = self.timing.tick(rospy.get_time())
            if late is not None:
                rospy.logwarn_throttle(5.0, "coordinator: a tick %.2f s after the last (sim; nominal %.2f s): "
                                       "the machine is too slow for this real-time factor", late, 1.0 / self.tick_rate)
            root.tick_once()
            if len(mission.plans) > plans_seen:
                plans_seen = len(mission.plans)
                self.plan_pub.publish(poses_to_path(mission.plans[-1]["poses"], "map", rospy.Time.now()))
            self._publish_markers(mission)
            self.server.publish_feedback(self._feedback(mission))
            if root.status != Status.RUNNING:
                break
            rate.sleep()
        if rospy.is_shutdown() and root.status == Status.RUNNING:
            root.stop(Status.INVALID)
            return mission, nav, "cancelled"
        return mission, nav, "succeeded" if root.status == Status.SUCCESS else "aborted"

    def _publish_markers(self, mission, state: str | None = None) -> None:
        """/coverage_mission/markers when what they show changed (coordinator.markers.marker_keys):
        the static part (area, sub-areas, plan) is converted again only for a new plan or sub-area."""
        try:
            static, progress = markers.marker_keys(mission, state)
            keys = (self.missions, static, progress)
            if keys == self.marker_keys:
                return
            frame, stamp = mission.grid.frame_id or "map", rospy.Time(0)
            if self.marker_keys is None or self.marker_keys[:2] != keys[:2]:
                self.static_markers = [marker_msg(s, frame, stamp) for s in markers.static_markers(
                    mission.goal.area, [a.polygon for a in mission.subareas], mission.subarea_index,
                    mission.poses, self.robot.footprint)]
            progress_msgs = [marker_msg(s, frame, stamp) for s in markers.progress_markers(
                mission.goal.area, mission.poses, mission.pose_index, state or mission.state,
                mission.subarea_index, mission.subarea_count)]
            clear = Marker(action=Marker.DELETEALL)   # what an earlier mission or plan drew
            clear.header.frame_id = frame
            self.marker_pub.publish(MarkerArray(markers=[clear] + self.static_markers + progress_msgs))
            self.marker_keys = keys
        except Exception as exc:  # noqa: BLE001 - drawing must never end a mission
            rospy.logwarn_throttle(10.0, "coordinator: markers not published: %s", exc)

    def _reset_monitor(self) -> None:
        """Forget what earlier missions covered; then wait for a grid of the new area."""
        since = rospy.Time.now()
        try:
            rospy.wait_for_service("/coverage/reset", timeout=5.0)
            rospy.ServiceProxy("/coverage/reset", Trigger)()
        except (rospy.ROSException, rospy.ServiceException) as exc:
            rospy.logwarn("coordinator: no coverage monitor reset (%s)", exc)
        if not self.world.wait_fresh_coverage(since, 5.0):
            rospy.logwarn("coordinator: no fresh /coverage/grid; poses are not skipped as covered")

    def _feedback(self, m: MissionState) -> CoverageMissionFeedback:
        fb = CoverageMissionFeedback()
        fb.coverage_percent = float(self.world.believed_percent or 0.0)
        fb.subarea_index, fb.subarea_count = m.subarea_index, m.subarea_count
        fb.pose_index, fb.pose_count = m.pose_index, len(m.poses)
        fb.state = m.state
        return fb

    # --- the end -------------------------------------------------------------------------
    def _finish(self, goal, mission, status, folder, bag, wall_s) -> None:
        reason = (mission.abort_reason if mission else None) or self._failed_reason or ""
        report = {}
        try:
            report = self._write_report(goal, mission, status, reason, folder, wall_s)
        except Exception as exc:  # noqa: BLE001 - the result must still go out
            rospy.logerr("coordinator: report failed: %s\n%s", exc, traceback.format_exc())
        finally:
            if bag:
                bag.close()
        result = CoverageMissionResult()
        result.coverage_percent = float(report.get("coverage_percent") or 0.0)
        result.execution_time = float(report.get("execution_time_min") or 0.0)
        if mission is not None:
            result.poses_reached, result.poses_skipped = mission.poses_reached, mission.poses_skipped
            result.replans = mission.replans
        result.report_dir = folder
        text = reason or status
        if mission is not None:
            self._publish_markers(mission, f"{status}: {reason}" if reason else status)
        rospy.loginfo("coordinator: mission %s %s; report in %s", status, reason, folder)
        if status == "succeeded":
            self.server.set_succeeded(result, text)
        elif status == "cancelled":
            self.server.set_preempted(result, text)
        else:
            self.server.set_aborted(result, text)

    def _write_report(self, goal, mission, status, reason, folder, wall_s) -> dict:
        report = {"status": status, "reason": reason, "wall_time_s": wall_s,
                  "parameters": vars(self.config), "algorithms": list(ALGORITHMS)}
        if mission is None:
            report["coverage_percent"] = 0.0
            write_report_json_only(folder, report)
            return report
        m, grid = mission, mission.grid
        traj = truth_trajectory(self.world)
        # The physical limit counts the poses the robot was sent to (skipped ones are not driven).
        poses = np.asarray(m.driven, float).reshape(-1, 3)
        start = tuple(traj[0]) if len(traj) else (self.world.robot_pose() or (0.0, 0.0, 0.0))
        area_ok = m.area_mask is not None
        report.update({
            "algorithm": m.goal.algorithm, "navigation": m.goal.navigation,
            "area": m.goal.area.tolist(), "subarea_count": m.subarea_count,
            "coverage_percent": float(self.world.believed_percent or 0.0),
            "true_coverage_percent": None if self.world.true_percent is None else float(self.world.true_percent),
            "execution_time_min": m.execution_time() / 60.0,
            "collisions": None if self.world.collisions is None else int(self.world.collisions),
            "boundary_violation_max_m": boundary_violation(m.goal.area, traj, self.robot.footprint) if len(traj) else None,
            "poses_reached": m.poses_reached, "poses_skipped": m.poses_skipped,
            "poses_skipped_covered": m.poses_skipped_covered, "poses_skipped_failed": m.poses_skipped_failed,
            "poses_skipped_give_way": m.poses_skipped_give_way,
            "replans": m.replans, "arcs_driven": m.arcs_driven, "arcs_planned": m.arcs_planned,
            **people_and_safety(self.world.people, self.world.safety.counts, self.safety_start),
            **terrain_report(self.world.terrain),
            **self.timing.figures(),
            "events": m.events,
            "plans": [{k: v for k, v in p.items() if k != "poses"} | {"n_poses": len(p["poses"])} for p in m.plans],
        })
        coverages = {}
        if area_ok:
            limit = physical_limit_min(grid, m.goal.area, poses, start, self.config.lane_offset,
                                       self.config.coverage_radius, self.robot.max_vel_x, self.robot.max_vel_theta)
            report.update(limit)
            if limit["physical_limit_min"] > 0:
                report["ratio_to_physical_limit"] = report["execution_time_min"] / limit["physical_limit_min"]
            believed = self.world.covered()
            if len(traj):
                coverages["true"] = swept_coverage(grid, m.goal.area, traj, self.robot.coverage_radius)
                report["true_coverage_swept_percent"] = coverages["true"].percent()
            if believed is not None:
                cov = swept_coverage(grid, m.goal.area, [], self.robot.coverage_radius)
                cov.covered[believed] = 1
                coverages["believed"] = cov
        write_report(folder, report, grid, m.goal.area, m.plans, [s.polygon for s in m.subareas],
                     traj, coverages)
        return report


_MARKER_TYPES = {markers.LINE_STRIP: Marker.LINE_STRIP, markers.LINE_LIST: Marker.LINE_LIST,
                 markers.POINTS: Marker.POINTS, markers.ARROW: Marker.ARROW,
                 markers.TEXT: Marker.TEXT_VIEW_FACING}


def marker_msg(spec: markers.MarkerSpec, frame: str, stamp) -> Marker:
    """visualization_msgs/Marker of a coordinator.markers.MarkerSpec (added, no lifetime)."""
    mk = Marker(ns=spec.ns, id=spec.id, type=_MARKER_TYPES[spec.kind], action=Marker.ADD, text=spec.text)
    mk.header.frame_id, mk.header.stamp = spec.frame or frame, stamp
    mk.scale.x, mk.scale.y, mk.scale.z = spec.scale
    mk.color.r, mk.color.g, mk.color.b, mk.color.a = spec.colour
    x, y, z, yaw = spec.pose
    mk.pose.position.x, mk.pose.position.y, mk.pose.position.z = x, y, z
    q = mk.pose.orientation
    q.x, q.y, q.z, q.w = markers.yaw_quaternion(yaw)
    mk.points = [Point(*p) for p in spec.points]
    return mk


def _under_ros_home(folder: str) -> str:
    """An absolute folder as it is; a relative one under $ROS_HOME (~/.ros); "" stays ""."""
    if not folder:
        return ""
    return os.path.abspath(os.path.join(rospkg.get_ros_home(), os.path.expanduser(folder)))


def _valid(goal, grid, config) -> bool:
    try:
        check_goal(goal, grid, config)
    except MissionError:
        return False
    return True


def write_report_json_only(folder, report) -> None:
    import json
    with open(os.path.join(folder, "report.json"), "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1, default=str)


def main() -> int:
    rospy.init_node("coordinator")
    Coordinator()
    rospy.spin()
    return 0
