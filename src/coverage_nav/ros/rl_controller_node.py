"""rl_controller node: the /rl_controller MoveBase action over coverage_nav.rl.controller.

The same action type as /move_base, so the coordinator's ``navigation: rl`` sends its
goals here unchanged. Inputs: the flat cloud (``cloud_topic``, /points_2d_bounded, in
``robot_base_frame``), TF ``global_frame`` -> ``robot_base_frame`` (the pose), /odom (the
base's velocity) and the latched /map (each goal's geodesic field). Output: ``cmd_vel_topic``
at ``controller_frequency`` while a goal runs, nothing while idle (the coordinator's own
drives use /cmd_vel between goals). A cancel publishes zero at once, in its own callback.

Results carry the reason and the goal's counts in their text (clamp interventions,
inference ms mean and max, time turning in place); ``~inference_ms`` (std_msgs/Float32,
latched) is the mean inference time over all goals so far, published at each goal's end.
Parameters: config/rl_controller.yaml. A missing or invalid model file ends the node with
exit status 1 and an error naming the path.
"""
from __future__ import annotations

import math
import os
import sys
import threading

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PolygonStamped, PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float32

from coverage_nav.rl.controller import (STALE, GoalError, Phase, RLController, RLControllerConfig,
                                        Sensors, check_policy, field_grid, goal_from_pose, make_field)
from coverage_nav.robot_config import RobotConfigError
from coverage_nav.ros.robot_params import robot_from_params
from coverage_nav.ros.grid_msgs import msg_to_gridmap, quaternion_to_yaw, yaw_to_quaternion
from coverage_nav.ros.moving_obstacles import cloud_xy
from coverage_nav.ros.processes import ROOT

# The node's own parameters (config/rl_controller.yaml has the same, documented); the
# rest of the private namespace is RLControllerConfig.
NODE_DEFAULTS = {
    "model_path": os.path.join(ROOT, "models", "rl_controller", "policy.pt"),
    "controller_frequency": 10.0,
    "cmd_vel_topic": "/cmd_vel",
    "cloud_topic": "/points_2d_bounded",
    "odom_topic": "/odom",
    "map_topic": "/map",
    "area_topic": "/coverage_area",
    "global_frame": "map",
    "robot_base_frame": "base_link",
}


class ModelError(RuntimeError):
    """The policy file cannot be used; the message names the path."""


def load_policy(path: str):
    """The policy at ``path``, or ModelError naming the path. One torch thread: beside a
    busy core, two made one inference 15 ms instead of 0.05-0.5."""
    if not os.path.isfile(path):
        raise ModelError(f"model file {path} not found (model_path)")
    import torch
    torch.set_num_threads(1)
    from coverage_nav.rl.policy import Policy
    try:
        policy = Policy.load(path)
        check_policy(policy)
        policy.act(np.zeros(policy.obs_cfg.size, np.float32))   # warm-up: the first call costs ~10 ms
    except Exception as exc:  # noqa: BLE001 - any unreadable file is the same error to the user
        raise ModelError(f"model file {path} is not a usable policy: {exc}") from None
    return policy


class RLControllerNode:
    def __init__(self):
        params = dict(rospy.get_param("~", {}))
        own = {k: params.pop(k, v) for k, v in NODE_DEFAULTS.items()}
        self.config = RLControllerConfig.from_dict(params)
        self.frequency = float(own["controller_frequency"])
        self.global_frame, self.base_frame = own["global_frame"], own["robot_base_frame"]
        self.model_path, self.map_topic = own["model_path"], own["map_topic"]
        robot = robot_from_params()
        self.core = RLController(load_policy(self.model_path), robot, self.config)
        self.data_lock = threading.Lock()    # the sensor callbacks' data
        self.cmd_lock = threading.Lock()     # a command and a cancel's zero never cross
        self.sensors = Sensors()
        self.map_msg, self._grid = None, None
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.cmd_pub = rospy.Publisher(own["cmd_vel_topic"], Twist, queue_size=1)
        self.ms_pub = rospy.Publisher("~inference_ms", Float32, queue_size=1, latch=True)
        rospy.Subscriber(own["cloud_topic"], PointCloud2, self._on_cloud, queue_size=1, buff_size=2 ** 22)
        rospy.Subscriber(own["odom_topic"], Odometry, self._on_odom, queue_size=1)
        rospy.Subscriber(own["map_topic"], OccupancyGrid, self._on_map, queue_size=1)
        rospy.Subscriber(own["area_topic"], PolygonStamped, self._on_area, queue_size=1)
        self.server = actionlib.SimpleActionServer("rl_controller", MoveBaseAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.register_preempt_callback(self._on_preempt)
        self.server.start()
        rospy.loginfo("rl_controller: ready (%s, %.0f Hz, policy %s)", rospy.resolve_name("rl_controller"),
                      self.frequency, self.model_path)

    # --- inputs ----------------------------------------------------------------------
    def _on_cloud(self, msg: PointCloud2) -> None:
        if msg.header.frame_id.lstrip("/") != self.base_frame:
            rospy.logerr_throttle(5.0, f"rl_controller: cloud in frame '{msg.header.frame_id}', "
                                       f"not '{self.base_frame}': ignored")
            return
        points = cloud_xy(msg)
        with self.data_lock:
            self.sensors.points, self.sensors.cloud_stamp = points, msg.header.stamp.to_sec()
            self.sensors.cloud_odom_pose = self.sensors.odom_pose   # where the base was, in odom

    def _on_odom(self, msg: Odometry) -> None:
        t = msg.twist.twist
        p = msg.pose.pose
        with self.data_lock:
            self.sensors.odom_pose = (p.position.x, p.position.y, quaternion_to_yaw(p.orientation))
            self.sensors.vel, self.sensors.odom_stamp = (t.linear.x, t.angular.z), msg.header.stamp.to_sec()

    def _on_area(self, msg: PolygonStamped) -> None:
        """The coverage area, kept in global_frame (an empty polygon clears it)."""
        pts = np.array([(p.x, p.y) for p in msg.polygon.points], dtype=float).reshape(-1, 2)
        frame = msg.header.frame_id.lstrip("/") or self.global_frame
        if len(pts) and frame != self.global_frame:
            try:
                t = self.tf.lookup_transform(self.global_frame, frame, rospy.Time(0), rospy.Duration(1.0)).transform
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as exc:
                rospy.logerr(f"rl_controller: /coverage_area in '{frame}' cannot be put in "
                             f"'{self.global_frame}' ({exc}): ignored")
                return
            yaw = quaternion_to_yaw(t.rotation)
            c, s_ = math.cos(yaw), math.sin(yaw)
            pts = pts @ np.array([[c, s_], [-s_, c]]) + (t.translation.x, t.translation.y)
        if len(pts) and (len(pts) < 3 or not np.isfinite(pts).all()):
            rospy.logerr(f"rl_controller: /coverage_area has {len(pts)} points or non-finite ones: ignored")
            return
        with self.data_lock:
            self.sensors.area = pts if len(pts) else None
        rospy.loginfo(f"rl_controller: coverage area of {len(pts)} points: its edges are walls")

    def _on_map(self, msg: OccupancyGrid) -> None:
        with self.data_lock:
            self.map_msg = msg

    def _snapshot(self) -> Sensors:
        """The latest inputs, the pose looked up now (a failed lookup keeps the last one,
        which then ages into "stale")."""
        try:
            t = self.tf.lookup_transform(self.global_frame, self.base_frame, rospy.Time(0))
            tr = t.transform
            pose = (tr.translation.x, tr.translation.y, quaternion_to_yaw(tr.rotation))
            with self.data_lock:
                self.sensors.pose, self.sensors.pose_stamp = pose, t.header.stamp.to_sec()
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            pass
        with self.data_lock:
            return Sensors(**vars(self.sensors))

    # --- goals -----------------------------------------------------------------------
    def _goal_in_map(self, target: PoseStamped) -> tuple:
        """(x, y, yaw) of the goal in global_frame, or GoalError with the reason."""
        p, q = target.pose.position, target.pose.orientation
        x, y, yaw = goal_from_pose((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        frame = target.header.frame_id.lstrip("/") or self.global_frame
        if frame == self.global_frame:
            return x, y, yaw
        try:
            t = self.tf.lookup_transform(self.global_frame, frame, rospy.Time(0), rospy.Duration(0.2))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as exc:
            raise GoalError(f"cannot transform the goal from frame '{frame}' to '{self.global_frame}': {exc}")
        tr = t.transform
        a = quaternion_to_yaw(tr.rotation)
        c, s = math.cos(a), math.sin(a)
        return tr.translation.x + c * x - s * y, tr.translation.y + s * x + c * y, yaw + a

    def _field(self, goal_xy):
        """The goal's geodesic field on the latest /map (its pooled grid cached per map)."""
        with self.data_lock:
            msg, area = self.map_msg, self.sensors.area
        if msg is None:
            raise GoalError(f"no map received on {self.map_topic}")
        if self._grid is None or self._grid[0] is not msg:
            grid = msg_to_gridmap(msg)
            if abs(grid.origin[2]) > 1e-6:
                raise GoalError("the map's origin is rotated (yaw != 0): not supported")
            self._grid = (msg, field_grid(grid.data, grid.resolution, grid.origin,
                                          self.config.occupied_threshold, self.config.field_resolution))
        return make_field(self._grid[1], goal_xy, self.config.path_soft_clearance, area)

    def execute(self, goal) -> None:
        try:
            target = self._goal_in_map(goal.target_pose)
            field = self._field(target[:2])
        except GoalError as exc:
            rospy.logwarn("rl_controller: goal refused: %s", exc)
            self.server.set_aborted(MoveBaseResult(), str(exc))
            return
        rospy.loginfo("rl_controller: new goal (%.2f, %.2f, %.2f)", *target)
        with self.cmd_lock:
            self.core.start(target, field, rospy.get_time())
        self._run()

    def _run(self) -> None:
        rate = rospy.Rate(self.frequency)
        while True:
            with self.cmd_lock:
                if rospy.is_shutdown() or self.server.is_preempt_requested():
                    self._cancel_locked()
                    break
                sensors = self._snapshot()
                cmd = self.core.step(sensors, rospy.get_time())
                self._publish(cmd.v, cmd.w)
            if cmd.status == STALE:
                rospy.logwarn_throttle(2.0, f"rl_controller: stopped: {cmd.reason}")
            if cmd.status in (Phase.SUCCEEDED.value, Phase.ABORTED.value):
                return self._finish(cmd)
            self._feedback(sensors.pose)
            try:
                rate.sleep()
            except rospy.ROSTimeMovedBackwardsException:
                pass
            except rospy.ROSInterruptException:
                with self.cmd_lock:
                    self._cancel_locked()
                break
        text = "canceled; " + self.core.summary()
        rospy.loginfo("rl_controller: %s", text)
        self.ms_pub.publish(Float32(self.core.inference.mean))
        self.server.set_preempted(MoveBaseResult(), text)

    def _cancel_locked(self) -> None:
        """Ends the goal (cmd_lock held): zero, unless a new goal takes over at once."""
        self.core.cancel()
        if not self.server.is_new_goal_available():
            self._publish(0.0, 0.0)

    def _finish(self, cmd) -> None:
        text = f"{cmd.reason}; {self.core.summary()}"
        self.ms_pub.publish(Float32(self.core.inference.mean))
        if cmd.status == Phase.SUCCEEDED.value:
            rospy.loginfo("rl_controller: %s", text)
            self.server.set_succeeded(MoveBaseResult(), text)
        else:
            rospy.logwarn("rl_controller: aborted: %s", text)
            self.server.set_aborted(MoveBaseResult(), text)

    def _on_preempt(self) -> None:
        """A cancel: zero now, before the next cycle (a new goal replacing this one does
        not stop the robot; its first command follows)."""
        if self.server.is_new_goal_available():
            return
        with self.cmd_lock:
            self._publish(0.0, 0.0)

    # --- outputs ---------------------------------------------------------------------
    def _publish(self, v: float, w: float) -> None:
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = float(v), float(w)
        self.cmd_pub.publish(cmd)

    def _feedback(self, pose) -> None:
        if pose is None or not np.isfinite(pose).all():
            return
        fb = MoveBaseFeedback()
        fb.base_position.header.stamp = rospy.Time.now()
        fb.base_position.header.frame_id = self.global_frame
        fb.base_position.pose.position.x, fb.base_position.pose.position.y = pose[0], pose[1]
        fb.base_position.pose.orientation = yaw_to_quaternion(pose[2])
        self.server.publish_feedback(fb)


def main() -> int:
    rospy.init_node("rl_controller")
    try:
        RLControllerNode()
    except (ModelError, RobotConfigError, ValueError) as exc:
        rospy.logfatal("rl_controller: refusing to start: %s", exc)
        print(f"rl_controller: refusing to start: {exc}", file=sys.stderr)
        return 1
    rospy.spin()
    return 0
