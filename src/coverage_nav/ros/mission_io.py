"""The coordinator's ROS collaborators (see coverage_nav.coordinator.interfaces): the
MoveBase action client, the /plan_coverage client, and the world as the robot knows it
(TF pose, /coverage/grid, the costmap's obstacles, moving obstacles tracked in the
obstacle cloud), plus what simulation offers for the report (ground truth, collisions,
the people figures of /sim/people) and the safety_limiter's /safety/state counts.
"""
from __future__ import annotations

import json
import threading
from concurrent.futures import ThreadPoolExecutor

import actionlib
import numpy as np
import roslib.message
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point32, Pose2D, PolygonStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import Float32, String, UInt32

from coverage_nav.coordinator.interfaces import NAV_ACTIVE, NAV_FAILED, NAV_LOST, NAV_SUCCEEDED, PlanAnswer
from coverage_nav.coordinator.stages.plan_requests import PlanPart, ReplanPolicy, planning_grid
from coverage_nav.evaluation.mission_report import safety_counts
from coverage_nav.ros.grid_msgs import gridmap_to_msg, msg_to_gridmap, quaternion_to_yaw, yaw_to_quaternion
from coverage_nav.ros.moving_obstacles import feed_from_dict

_ACTIVE = (GoalStatus.PENDING, GoalStatus.ACTIVE)


class RosNavigation:
    """One MoveBase goal at a time on ``server`` (/move_base or /rl_controller)."""

    def __init__(self, server: str | None, timeout: float, frame: str = "map"):
        self.server, self.timeout, self.frame = server, timeout, frame
        self.client = actionlib.SimpleActionClient(server, MoveBaseAction) if server else None
        self.has_goal = False
        self.cmd_pub = None

    def available(self) -> bool:
        return self.client is not None and self.client.wait_for_server(rospy.Duration(self.timeout))

    def send(self, pose) -> None:
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = self.frame
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = float(pose[0]), float(pose[1])
        goal.target_pose.pose.orientation = yaw_to_quaternion(float(pose[2]))
        self.client.send_goal(goal)
        self.has_goal = True

    def status(self) -> str:
        # No subscriber on <server>/goal any more: the server has gone.
        if self.client.action_client.pub_goal.get_num_connections() == 0:
            return NAV_LOST
        state = self.client.get_state()
        if state in _ACTIVE:
            return NAV_ACTIVE
        return NAV_SUCCEEDED if state == GoalStatus.SUCCEEDED else NAV_FAILED

    def text(self) -> str:
        if self.client.action_client.pub_goal.get_num_connections() == 0:
            return f"no subscriber on {self.server}/goal"
        return self.client.get_goal_status_text() or f"goal state {self.client.get_state()}"

    def cancel(self) -> None:
        if self.client is not None and self.has_goal:
            self.client.cancel_all_goals()

    def nudge(self, v: float, w: float) -> None:
        """A direct /cmd_vel command while no goal runs (the coordinator's Unstick)."""
        if self.cmd_pub is None:
            self.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = float(v), float(w)
        self.cmd_pub.publish(cmd)


class RosPlanner:
    """/plan_coverage calls on a worker thread (the tree keeps ticking meanwhile); which
    calls a target takes is the re-plan policy's (``stages.plan_requests.ReplanPolicy``)."""

    def __init__(self, mission, world, service: str = "/plan_coverage", policy: ReplanPolicy | None = None):
        from coverage_nav.srv import PlanCoverage
        self.mission, self.world = mission, world
        self.policy = policy or ReplanPolicy()
        self.proxy = rospy.ServiceProxy(service, PlanCoverage)
        self.pool = ThreadPoolExecutor(max_workers=1)

    def request(self, target, start, obstacles):
        m = self.mission
        grid = planning_grid(m.grid, obstacles)
        parts = self.policy.parts(target, grid.resolution, replan=m.replans_here > 0)
        return self.pool.submit(self.policy.plan, grid, parts, start, m.goal.area,
                                m.config.robot_radius, self._call)

    def _call(self, part: PlanPart) -> PlanAnswer:
        req = self._request_msg(part)
        try:
            self.proxy.wait_for_service(timeout=10.0)
            res = self.proxy(req)
        except (rospy.ServiceException, rospy.ROSException) as exc:
            return PlanAnswer(False, np.zeros((0, 3)), f"/plan_coverage: {exc}")
        poses = np.array([(p.pose.position.x, p.pose.position.y, quaternion_to_yaw(p.pose.orientation))
                          for p in res.path.poses], float).reshape(-1, 3)
        return PlanAnswer(bool(res.success), poses, res.message, res.planning_time, res.expected_coverage)

    def _request_msg(self, part: PlanPart):
        from coverage_nav.srv import PlanCoverageRequest
        m, grid = self.mission, part.grid
        req = PlanCoverageRequest()
        req.map = gridmap_to_msg(grid, rospy.Time.now())
        req.area = polygon_msg(part.area, grid.frame_id)
        req.target = gridmap_to_msg(grid.like(np.where(part.target, 100, 0).astype(np.int8)), rospy.Time.now())
        req.start = Pose2D(x=float(part.start[0]), y=float(part.start[1]), theta=float(part.start[2]))
        req.algorithm = m.goal.algorithm
        req.robot_radius, req.coverage_radius = m.config.robot_radius, m.config.coverage_radius
        return req


def polygon_msg(points, frame: str) -> PolygonStamped:
    msg = PolygonStamped()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    msg.polygon.points = [Point32(x=float(x), y=float(y), z=0.0) for x, y in np.asarray(points)]
    return msg


class SafetyState:
    """The safety_limiter's intervention counts from ``topic`` (/safety/state), whichever
    type it has: coverage_nav/SafetyState, or std_msgs/String holding JSON; ``counts`` is
    (stops, slowdowns) of the last message that had them, None before (no limiter)."""

    def __init__(self, topic: str = "/safety/state"):
        self.counts = None
        self.sub = rospy.Subscriber(topic, rospy.AnyMsg, self._on_msg, queue_size=5)

    def _on_msg(self, raw) -> None:
        kind = raw._connection_header.get("type", "")
        try:
            msg = roslib.message.get_message_class(kind)().deserialize(raw._buff)
            counts = safety_counts(json.loads(msg.data) if kind == "std_msgs/String" else msg)
        except Exception as exc:  # noqa: BLE001 - an unknown or bad message: no counts, never a crash
            rospy.logwarn_throttle(30.0, f"coordinator: /safety/state of type {kind!r} unread: {exc}")
            return
        if counts is not None:
            self.counts = counts

    def close(self) -> None:
        self.sub.unregister()


class RosWorld:
    """The robot's pose (TF), the believed coverage, the costmap's obstacles, the moving
    obstacles (people, machines: ``moving_obstacles()``, for GiveWay) and, in
    simulation, the ground truth for the report."""

    def __init__(self, map_frame: str, base_frame: str, obstacle_topic: str, moving_obstacles: dict | None = None):
        """``moving_obstacles``: the feed's settings (``moving_obstacles.feed_from_dict``:
        topic, stale_after, max_range, tracks_topic and the tracker's parameters); None: no
        feed, no tracks (neither GiveWay nor people/tracks: ~5 ms a cloud for nothing)."""
        self.map_frame, self.base_frame = map_frame, base_frame
        self.lock = threading.Lock()
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.moving = None if moving_obstacles is None else feed_from_dict(self.tf, map_frame, moving_obstacles)
        self.grid = None               # the mission's GridMap, set by the node
        self.coverage_msg = None
        self.coverage_stamp = None
        self._cache = {}               # decoded grids: name -> (key, message, array)
        self.obstacle_msg = None
        self.truth = []                # (t, x, y, yaw) ground truth at <= 10 Hz
        self.true_percent = None
        self.collisions = None
        self.people = None             # the last /sim/people figures (dict), simulation only
        self.terrain = None            # the last /sim/terrain figures (dict), terrain worlds only
        self.safety = SafetyState()
        self.believed_percent = None
        self.subs = [rospy.Subscriber("/coverage/grid", OccupancyGrid, self._on_cov, queue_size=1),
                     rospy.Subscriber("/coverage/percent", Float32, self._set, "believed_percent"),
                     rospy.Subscriber("/ground_truth/odom", Odometry, self._on_truth, queue_size=5),
                     rospy.Subscriber("/ground_truth/coverage_percent", Float32, self._set, "true_percent"),
                     rospy.Subscriber("/sim/collisions", UInt32, self._set, "collisions"),
                     rospy.Subscriber("/sim/people", String, self._on_json, "people", queue_size=5),
                     rospy.Subscriber("/sim/terrain", String, self._on_json, "terrain", queue_size=5),
                     rospy.Subscriber("/odom", Odometry, self._on_odom, queue_size=1)]
        self.odom_stamp = None
        if obstacle_topic:
            self.subs.append(rospy.Subscriber(obstacle_topic, OccupancyGrid, self._on_obstacles, queue_size=1))

    @property
    def grid(self):
        return self._grid

    @grid.setter
    def grid(self, grid) -> None:
        # The tracker ignores returns from the map's walls: a new mission map, new walls.
        self._grid = grid
        if self.moving is not None:
            self.moving.set_map(grid)

    def moving_obstacles(self) -> list:
        """Tracks faster than the tracker's min_speed; [] when the cloud is stale."""
        return [] if self.moving is None else self.moving.moving()

    def _set(self, msg, name):
        setattr(self, name, msg.data)

    def _on_json(self, msg, name):
        """A simulator's latched JSON figures (/sim/people, /sim/terrain) into ``name``; a
        message that is not a JSON object is dropped."""
        try:
            figures = json.loads(msg.data)
        except ValueError:
            return
        if isinstance(figures, dict):
            setattr(self, name, figures)

    def _on_cov(self, msg):
        with self.lock:
            self.coverage_msg, self.coverage_stamp = msg, rospy.Time.now()

    def _on_obstacles(self, msg):
        with self.lock:
            self.obstacle_msg = msg

    def _on_truth(self, msg):
        t = msg.header.stamp.to_sec()
        if self.truth and t - self.truth[-1][0] < 0.1:
            return
        p = msg.pose.pose
        self.truth.append((t, p.position.x, p.position.y, quaternion_to_yaw(p.orientation)))

    def _on_odom(self, msg):
        self.odom_stamp = msg.header.stamp.to_sec()

    def odometry_age(self):
        """s since the base's last /odom (None before the first): DriveArc, which drives
        the base straight, stops on stale odometry."""
        return None if self.odom_stamp is None else rospy.Time.now().to_sec() - self.odom_stamp

    def robot_pose(self):
        try:
            t = self.tf.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        tr = t.transform
        return tr.translation.x, tr.translation.y, quaternion_to_yaw(tr.rotation)

    def _grid_of(self, msg):
        if msg is None or self.grid is None:
            return None
        try:
            g = msg_to_gridmap(msg)
        except ValueError:
            return None
        return g if g.same_geometry(self.grid) else None

    def _decoded(self, name: str, decode):
        """``decode(grid)`` of the last message in attribute ``name``, once per message: a
        600 x 600 grid took ~13 ms to turn into an array, and the leaves ask several times a
        tick (the tick interval reached 0.4-0.7 sim s at rtf 4). The arrays are read-only."""
        with self.lock:
            msg = getattr(self, name)
        key = (id(msg), id(self.grid))
        cached = self._cache.get(name)
        if cached is not None and cached[0] == key and cached[1] is msg:
            return cached[2]
        g = self._grid_of(msg)
        value = None if g is None else decode(g)
        if value is not None:
            value.setflags(write=False)
        self._cache[name] = (key, msg, value)
        return value

    def covered(self):
        return self._decoded("coverage_msg", lambda g: g.data == 100)

    def obstacles(self):
        return self._decoded("obstacle_msg", lambda g: (g.data >= 100) & self.grid.free_mask())

    def wait_fresh_coverage(self, since, timeout: float) -> bool:
        """A /coverage/grid received after ``since`` (the reset) within ``timeout`` s wall."""
        import time
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if self.coverage_stamp is not None and self.coverage_stamp >= since:
                    return True
            time.sleep(0.05)
        return False

    def close(self):
        for s in self.subs:
            s.unregister()
        self.safety.close()
        if self.moving is not None:
            self.moving.close()


def stop_robot(pub, times: int = 3) -> None:
    """Zero /cmd_vel a few times (the base's watchdog would stop it too, later)."""
    for _ in range(times):
        pub.publish(Twist())
        rospy.sleep(0.05)


def truth_trajectory(world: RosWorld) -> np.ndarray:
    return np.array([r[1:] for r in world.truth], float).reshape(-1, 3)
