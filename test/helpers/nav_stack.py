"""Helpers for the navigation integration tests: the sim + perception + move_base (or
rl_controller) stack on the test session's roscore, goals through the MoveBase action,
figures from topics."""
from __future__ import annotations

import math
import os
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RTF = 4.0  # the sim runs this much faster than real time (keeps the file within minutes)


CONTROLLERS = {"move_base": ("navigation.launch", "move_base"),      # launch file, action
               "rl": ("rl_controller.launch", "rl_controller")}


def start_stack(ros, world, name, rtf=RTF, map_yaml=None, controller="move_base", model=None, nav_cmd=None):
    """Sim (fake_localization) + map_server, perception and the controller: move_base
    (navigation.launch) or rl (rl_controller.launch; ``model``: its policy file, None: the
    config's); returns the processes and the controller's MoveBase client.
    `map_yaml`: serve this map (worlds written by tests name their map freely).
    `nav_cmd`: start move_base with this command instead (parameters loaded beforehand:
    a user's own configuration, coverage_nav.ros.user_nav_params)."""
    import rospy
    from move_base_msgs.msg import MoveBaseAction
    import actionlib
    launch, action = CONTROLLERS[controller]
    # Every node of the stack must run on sim time. sim.launch sets /use_sim_time, but the
    # three launches start at once: a node that reads the parameter before sim.launch has
    # set it runs on wall time for good (move_base then finds every transform "too old").
    rospy.set_param("/use_sim_time", True)
    procs = [ros.spawn(["roslaunch", "coverage_nav", "sim.launch", f"world:={world}", f"rtf:={rtf}",
                        "fake_localization:=true", f"map_server:={'false' if map_yaml else 'true'}"],
                       f"{name}_sim"),
             ros.spawn(["roslaunch", "coverage_nav", "perception.launch"], f"{name}_perception"),
             ros.spawn(nav_cmd or ["roslaunch", "coverage_nav", launch] + ([f"model:={model}"] if model else []),
                       f"{name}_nav")]
    if map_yaml:
        procs.append(ros.spawn(["rosrun", "coverage_nav", "map_server", map_yaml], f"{name}_map"))
    client = actionlib.SimpleActionClient(action, MoveBaseAction)
    assert client.wait_for_server(rospy.Duration(60)), ros.log(f"{name}_nav")
    # Wait until scans flow (the costmaps are current) before the first goal.
    from sensor_msgs.msg import LaserScan
    rospy.wait_for_message("/scan_bounded", LaserScan, timeout=60)
    return procs, client


def make_goal(x, y, yaw, frame="map"):
    from move_base_msgs.msg import MoveBaseGoal
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.pose.position.x = x
    g.target_pose.pose.position.y = y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2)
    return g


_clock = None


def sim_now() -> float:
    """Sim time from /clock. The test process may run rospy on wall time (it is started
    before any sim sets /use_sim_time), so sim durations are measured here."""
    global _clock
    import rospy
    from rosgraph_msgs.msg import Clock
    if _clock is None:
        _clock = {"t": None}
        rospy.Subscriber("/clock", Clock, lambda m: _clock.__setitem__("t", m.clock.to_sec()))
    deadline = time.time() + 30.0
    while _clock["t"] is None and time.time() < deadline:
        time.sleep(0.01)
    assert _clock["t"] is not None, "no /clock"
    return _clock["t"]


def drive(client, x, y, yaw, timeout_sim=120.0):
    """Sends a goal and waits; returns (state, text, sim seconds)."""
    import rospy
    t0 = sim_now()
    client.send_goal(make_goal(x, y, yaw))
    deadline = time.time() + timeout_sim / 2.0 + 30.0
    while not client.wait_for_result(rospy.Duration(0.5)):
        if sim_now() - t0 > timeout_sim or time.time() > deadline:
            client.cancel_goal()
            client.wait_for_result(rospy.Duration(5))
            break
    return client.get_state(), client.get_goal_status_text(), sim_now() - t0


class Watch:
    """Keeps the latest ground truth, collisions and every /cmd_vel with its sim time."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import LaserScan
        from std_msgs.msg import UInt32
        self.collisions = 0
        self.truth = None
        self.track = []  # (x, y) of every ground-truth message (clear it before a drive)
        self.cmds = []
        self.last_scan = None
        self.clock = 0.0  # sim time from /clock (this process may run on wall time)
        from rosgraph_msgs.msg import Clock
        self.subs = [rospy.Subscriber("/clock", Clock, self._clock),
                     rospy.Subscriber("/sim/collisions", UInt32, self._col),
                     rospy.Subscriber("/ground_truth/odom", Odometry, self._truth),
                     rospy.Subscriber("/cmd_vel", Twist, self._cmd),
                     rospy.Subscriber("/scan_bounded", LaserScan, self._scan)]

    def _clock(self, m):
        self.clock = m.clock.to_sec()

    def _col(self, m):
        self.collisions = m.data

    def _truth(self, m):
        p = m.pose.pose
        self.truth = (p.position.x, p.position.y, 2 * math.atan2(p.orientation.z, p.orientation.w),
                      m.twist.twist.linear.x, m.twist.twist.angular.z)
        self.track.append(self.truth[:3])

    def _cmd(self, m):
        self.cmds.append((self.clock, m.linear.x, m.angular.z))

    def _scan(self, m):
        self.last_scan = self.clock  # arrival (sim time): when the stream stops, it counts

    def first_zero_after(self, t):
        for ts, v, w in self.cmds:
            if ts >= t - 1e-6 and abs(v) < 1e-9 and abs(w) < 1e-9:
                return ts
        return None

    def close(self):
        for s in self.subs:
            s.unregister()


def world_path(world) -> str:
    """maps/<world>.world.yaml, or `world` itself when it is a path to a world file."""
    return world if str(world).endswith(".yaml") else os.path.join(ROOT, "maps", f"{world}.world.yaml")


def _load_world(world):
    """(world doc, map YAML doc, image rows bottom-up) of a world file."""
    import yaml
    from PIL import Image
    wpath = world_path(world)
    with open(wpath) as f:
        w = yaml.safe_load(f)
    mpath = os.path.join(os.path.dirname(wpath), w["map"])
    with open(mpath) as f:
        m = yaml.safe_load(f)
    img = np.array(Image.open(os.path.join(os.path.dirname(mpath), m["image"])))[::-1]
    return w, m, img


def make_house_world(folder, index=0, seed=0, scale=2, clearance=0.8) -> str:
    """A house-like world: synthetic floor plan `index` of coverage_nav.datasets (rooms,
    doors, corridors, pillars) enlarged `scale` times, so that its doors (0.8-1.0 m for a
    small robot) let the 0.80 x 0.84 m Panther through: 1.6-2.0 m doors, rooms of 3 m and
    more, 0.2 m walls. Writes <folder>/house.yaml + .pgm + house.world.yaml; returns the
    world path. The robot starts at the free cell farthest from any wall."""
    import yaml
    from scipy import ndimage
    from coverage_nav.datasets import synthetic
    from coverage_nav.datasets.houseexpo import render
    from coverage_nav.mapio import GridMap, save_map
    g = render(synthetic.generate(index, seed), pixels_per_metre=20, pad=10)  # 0.05 m cells
    data = np.kron(np.asarray(g.data), np.ones((scale, scale), np.int8)).astype(np.int8)
    origin = (g.origin[0] * scale, g.origin[1] * scale, 0.0)
    save_map(GridMap(data, g.resolution, origin), os.path.join(str(folder), "house"))
    doc = {"map": "house.yaml"}
    wpath = os.path.join(str(folder), "house.world.yaml")
    with open(os.path.join(str(folder), "house.yaml")) as f:
        m = yaml.safe_load(f)
    from PIL import Image
    img = np.array(Image.open(os.path.join(str(folder), m["image"])))[::-1]
    dist = ndimage.distance_transform_edt(img > 250) * m["resolution"]
    r, c = np.unravel_index(np.argmax(dist), dist.shape)
    assert dist[r, c] >= clearance, "house too cramped for the robot"
    res, (ox, oy) = m["resolution"], m["origin"][:2]
    h, w = img.shape
    doc["robot"] = {"start": [float(ox + (c + 0.5) * res), float(oy + (r + 0.5) * res), 0.0]}
    doc["area"] = [[ox, oy], [ox + w * res, oy], [ox + w * res, oy + h * res], [ox, oy + h * res]]
    doc["area"] = [[float(a), float(b)] for a, b in doc["area"]]
    with open(wpath, "w") as f:
        yaml.safe_dump(doc, f)
    return wpath


def reachable_goals(world, n, seed, clearance=0.8, min_dist=3.0):
    """Random goals in free space reachable from the world's start, at least `clearance`
    from walls (the footprint's circumscribed radius plus a margin)."""
    import yaml
    from PIL import Image
    from scipy import ndimage
    w, m, img = _load_world(world)
    free = img > 250
    res, (ox, oy) = m["resolution"], m["origin"][:2]
    dist = ndimage.distance_transform_edt(free) * res
    ok = dist >= clearance
    labels, _ = ndimage.label(ok)
    sx, sy = w["robot"]["start"][:2]
    start_label = labels[int((sy - oy) / res), int((sx - ox) / res)]
    cells = np.argwhere(labels == start_label)
    rng = np.random.default_rng(seed)
    goals, prev = [], (sx, sy)
    while len(goals) < n:
        r, c = cells[rng.integers(len(cells))]
        x, y = ox + (c + 0.5) * res, oy + (r + 0.5) * res
        if math.hypot(x - prev[0], y - prev[1]) < min_dist:
            continue
        goals.append((x, y, float(rng.uniform(-math.pi, math.pi))))
        prev = (x, y)
    return goals


def geodesic_length(world, a, b):
    """Shortest free-space distance between two points (8-connected, on the map)."""
    import heapq
    import yaml
    from PIL import Image
    _, m, img = _load_world(world)
    free = img > 250
    res, (ox, oy) = m["resolution"], m["origin"][:2]
    h, wd = free.shape
    s = (int((a[1] - oy) / res), int((a[0] - ox) / res))
    g = (int((b[1] - oy) / res), int((b[0] - ox) / res))
    dist = {s: 0.0}
    q = [(0.0, s)]
    while q:
        d, (r, c) = heapq.heappop(q)
        if (r, c) == g:
            return d * res
        if d > dist.get((r, c), 1e18):
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (dr or dc) and 0 <= rr < h and 0 <= cc < wd and free[rr, cc]:
                    nd = d + (1.4142 if dr and dc else 1.0)
                    if nd < dist.get((rr, cc), 1e18):
                        dist[(rr, cc)] = nd
                        heapq.heappush(q, (nd, (rr, cc)))
    return math.hypot(b[0] - a[0], b[1] - a[1])


def publish_area(points, frame="map"):
    """Latches /coverage_area (what the coordinator does); [] = no area. Returns the publisher."""
    import rospy
    from geometry_msgs.msg import Point32, PolygonStamped
    global _area_pub
    if _area_pub is None:
        _area_pub = rospy.Publisher("/coverage_area", PolygonStamped, queue_size=1, latch=True)
    msg = PolygonStamped()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    msg.polygon.points = [Point32(x=float(x), y=float(y), z=0.0) for x, y in points]
    _area_pub.publish(msg)
    return _area_pub


_area_pub = None


def footprint_margin_inside(poly, pose, half_x=0.40, half_y=0.42):
    """Smallest signed distance (m) of the footprint's corners to the polygon's edges
    (negative: a corner is outside)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    worst = math.inf
    for cx, cy in ((half_x, half_y), (-half_x, half_y), (-half_x, -half_y), (half_x, -half_y)):
        px, py = x + c * cx - s * cy, y + s * cx + c * cy
        d = min(_segment_distance(px, py, poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly)))
        worst = min(worst, d if _inside(poly, px, py) else -d)
    return worst


def _inside(poly, x, y):
    """Even-odd rule."""
    inside = False
    for (ax, ay), (bx, by) in zip(poly, poly[-1:] + poly[:-1]):
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


def _segment_distance(px, py, a, b):
    ex, ey = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((px - a[0]) * ex + (py - a[1]) * ey) / (ex * ex + ey * ey)))
    return math.hypot(px - a[0] - t * ex, py - a[1] - t * ey)
