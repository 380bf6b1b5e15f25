"""The moving-obstacle tracker on synthetic lidar returns: the near half of a walking
person (as a lidar sees it), a static box, two people crossing, walls of the map."""
import math

import numpy as np
import pytest

from coverage_nav.perception.tracks import Tracker, TrackerConfig
from coverage_nav.gridmap import GridMap

DT = 0.1
SENSOR = np.array([0.0, 0.0])


def person_points(center, radius=0.3, sensor=SENSOR, rng=None, step=0.03, noise=0.01):
    """Returns of a cylinder seen from ``sensor``: the arc facing it, with range noise."""
    rng = rng or np.random.default_rng(0)
    c = np.asarray(center, float)
    facing = math.atan2(*(sensor - c)[::-1])
    n = max(3, int(math.pi * radius / step))
    a = facing + np.linspace(-math.pi / 2, math.pi / 2, n)
    pts = c + radius * np.c_[np.cos(a), np.sin(a)]
    return pts + rng.normal(0.0, noise, pts.shape)


def box_points(center, size=1.0, sensor=SENSOR, rng=None, step=0.03, noise=0.01):
    """Returns of the two faces of an axis-aligned square box that face ``sensor``."""
    rng = rng or np.random.default_rng(0)
    c = np.asarray(center, float)
    h = size / 2
    s = np.arange(-h, h + 1e-9, step)
    sx = math.copysign(h, sensor[0] - c[0])
    sy = math.copysign(h, sensor[1] - c[1])
    pts = np.vstack([np.c_[np.full_like(s, sx), s], np.c_[s, np.full_like(s, sy)]]) + c
    return pts + rng.normal(0.0, noise, pts.shape)


def walk(tracker, frames, seconds, rng):
    """``frames(t) -> points`` fed every DT for ``seconds``."""
    for k in range(int(round(seconds / DT))):
        t = k * DT
        tracker.update(frames(t, rng), t)


def test_a_walking_person_is_tracked_to_within_0_15_m_per_s():
    rng = np.random.default_rng(1)
    tr = Tracker()
    start, vel = np.array([-1.5, 5.0]), np.array([1.0, 0.0])
    walk(tr, lambda t, r: person_points(start + vel * t, sensor=np.array([4.0, 2.0]), rng=r), 6.0, rng)
    moving = tr.moving()
    assert len(moving) == 1
    m = moving[0]
    assert np.linalg.norm(m.velocity - vel) < 0.15
    truth = start + vel * (6.0 - DT)
    # The centroid of the near arc lies ~2r/pi towards the sensor: within a radius.
    assert np.linalg.norm(m.position - truth) < 0.3
    assert 0.2 <= m.radius <= 0.45


def test_velocity_settles_and_a_walker_is_reported_once_its_motion_held_a_second():
    rng = np.random.default_rng(2)
    tr = Tracker()
    vel = np.array([0.0, -1.0])
    frames = lambda t, r: person_points(np.array([3.0, 8.0]) + vel * t, rng=r)  # noqa: E731
    walk_from(tr, frames, 0.0, 0.7, rng)
    assert tr.moving() == []                     # seen walking for 0.6 s (motion_window 1 s): not yet
    walk_from(tr, frames, 0.7, 1.2, rng)
    assert len(tr.moving()) == 1
    assert np.linalg.norm(tr.moving()[0].velocity - vel) < 0.25


def test_a_static_box_is_not_moving_while_the_robot_drives_past():
    rng = np.random.default_rng(3)
    tr = Tracker()
    box = np.array([5.0, 3.0])
    # The sensor drives past at 1 m/s: the visible faces and so the centroid change.
    walk(tr, lambda t, r: box_points(box, sensor=np.array([1.0 + t, 1.5]), rng=r), 8.0, rng)
    assert tr.moving() == []
    assert len(tr.confirmed()) == 1
    assert tr.confirmed()[0].speed < 0.2


def test_a_standing_person_is_not_moving():
    rng = np.random.default_rng(4)
    tr = Tracker()
    walk(tr, lambda t, r: person_points([2.0, 2.0], rng=r, noise=0.02), 5.0, rng)
    assert tr.moving() == [] and len(tr.confirmed()) == 1


def test_two_people_crossing_keep_their_tracks_and_velocities():
    rng = np.random.default_rng(5)
    tr = Tracker()
    sensor = np.array([5.0, 0.0])
    va, vb = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    a0, b0 = np.array([2.0, 5.0]), np.array([5.0, 2.2])      # cross near (5, 5), 0.2 s apart

    def frames(t, r):
        return np.vstack([person_points(a0 + va * t, sensor=sensor, rng=r),
                          person_points(b0 + vb * t, sensor=sensor, rng=r)])

    walk(tr, frames, 2.0, rng)
    before = {tuple(np.round(t.velocity)): t.id for t in tr.moving()}
    assert len(before) == 2
    walk_from(tr, frames, 2.0, 6.0, rng)
    moving = tr.moving()
    assert len(moving) == 2
    for t in moving:
        true = va if t.velocity[0] > t.velocity[1] else vb
        assert np.linalg.norm(t.velocity - true) < 0.15
        # The same track (id) as before the crossing.
        assert before[tuple(np.round(true))] == t.id


def walk_from(tracker, frames, t0, t1, rng):
    for k in range(int(round((t1 - t0) / DT))):
        t = t0 + k * DT
        tracker.update(frames(t, rng), t)


def test_points_on_mapped_walls_are_ignored():
    data = np.zeros((100, 100), np.int8)
    data[:, 60] = 100                                   # a wall at x = 3.0 m
    tr = Tracker()
    tr.set_map(GridMap(data, 0.05, (0.0, 0.0)))
    wall = np.c_[np.full(40, 3.02), np.linspace(1.0, 3.0, 40)]
    rng = np.random.default_rng(6)
    walk(tr, lambda t, r: np.vstack([wall + r.normal(0, 0.01, wall.shape),
                                     person_points([1.0, 1.0 + t], rng=r)]), 3.0, rng)
    assert len(tr.confirmed()) == 1
    assert abs(tr.confirmed()[0].velocity[1] - 1.0) < 0.15


def test_tracks_unseen_for_max_age_are_dropped():
    rng = np.random.default_rng(7)
    tr = Tracker(TrackerConfig(max_age=0.5))
    walk(tr, lambda t, r: person_points([2.0 + t, 2.0], rng=r), 2.0, rng)
    assert len(tr.moving()) == 1
    for k in range(4):
        tr.update(np.zeros((0, 2)), 2.0 + k * DT)
    assert len(tr.moving()) == 1                       # hidden 0.3 s: kept (coasting)
    for k in range(4, 8):
        tr.update(np.zeros((0, 2)), 2.0 + k * DT)
    assert tr.tracks == []


def test_noise_and_large_walls_make_no_tracks():
    rng = np.random.default_rng(8)
    tr = Tracker()
    wall = np.c_[np.linspace(0.0, 6.0, 200), np.full(200, 4.0)]   # an unmapped wall, 6 m long
    walk(tr, lambda t, r: np.vstack([wall, r.uniform(-10, 10, (2, 2))]), 2.0, rng)
    assert tr.confirmed() == []


def test_the_ros_feed_reads_x_y_of_a_flat_cloud():
    from coverage_nav.ros.conversions import array_to_pointcloud2
    from coverage_nav.ros.moving_obstacles import cloud_xy
    import rospy
    arr = np.zeros(3, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("intensity", "<f4")])
    arr["x"], arr["y"] = [1.0, np.nan, 3.0], [2.0, 0.0, -1.5]
    xy = cloud_xy(array_to_pointcloud2(arr, rospy.Time(0), "base_link"))
    assert np.allclose(xy, [[1.0, 2.0], [3.0, -1.5]])
    empty = array_to_pointcloud2(arr[:0], rospy.Time(0), "base_link")
    assert cloud_xy(empty).shape == (0, 2)


def test_a_person_turning_round_stays_a_moving_track():
    rng = np.random.default_rng(9)
    tr = Tracker()

    def at(t):                       # +x at 1 m/s to x = 3 (t = 3 s), then back
        return np.array([min(t, 6.0 - t), 2.0])
    ids, slowest = set(), np.inf
    for k in range(60):
        t = k * DT
        tr.update(person_points(at(t), sensor=np.array([1.0, -2.0]), rng=rng), t)
        if t > 1.0:
            moving = tr.moving()
            assert len(moving) == 1, t           # never dropped while it turns
            ids.add(moving[0].id)
            slowest = min(slowest, moving[0].speed)
            assert moving[0].peak_speed > 0.8
            # The path line never swings off the walk while it turns (GiveWay sides by it).
            assert abs(moving[0].direction[0]) > 0.95, (t, moving[0].direction)
    assert len(ids) == 1 and slowest < 0.5        # it slowed down nearly to a stop
    m = tr.moving()[0]
    assert np.linalg.norm(m.velocity - [-1.0, 0.0]) < 0.2
    assert m.direction[0] < -0.9


@pytest.mark.parametrize("sensor", [(1.0, -2.0), (3.5, 0.8), (-2.0, 3.0)])
def test_the_path_line_holds_within_4_degrees_through_the_turn(sensor):
    # The axis of where the person walked, not the velocity's direction: at the end of a
    # walk the velocity swings, and a robot picking its side of that line drove into the
    # person (dynamic_part). The sensor near the turn sees the near half from all sides.
    rng = np.random.default_rng(3)
    tr = Tracker()

    def at(t):                       # +x at 1 m/s from x = -2 to 3 (t = 5 s), then back
        return np.array([min(t - 2.0, 8.0 - t), 2.0])
    worst = 0.0
    for k in range(100):
        t = k * DT
        tr.update(person_points(at(t), sensor=np.array(sensor), rng=rng, noise=0.03), t)
        if t > 2.5 and tr.moving():
            d = tr.moving()[0].direction
            worst = max(worst, math.degrees(math.acos(min(1.0, abs(d[0]) / max(np.hypot(*d), 1e-9)))))
    assert worst < 4.0, worst
    assert tr.moving()[0].direction[0] < -0.99       # pointed the way it walks back


def lidar(sensor, segments=(), discs=(), beams=720, max_range=15.0, rng=None, noise=0.01):
    """2-D lidar returns from ``sensor``: per beam the nearest of ``segments`` ((a, b)
    pairs) and ``discs`` ((centre, radius)); what lies behind is hidden."""
    rng = rng or np.random.default_rng(0)
    s = np.asarray(sensor, float)
    ang = np.linspace(-math.pi, math.pi, beams, endpoint=False)
    d = np.c_[np.cos(ang), np.sin(ang)]
    r = np.full(beams, np.inf)
    for a, b in segments:
        a, b = np.asarray(a, float), np.asarray(b, float)
        e = b - a
        den = d[:, 0] * e[1] - d[:, 1] * e[0]
        w = a - s
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[0] * e[1] - w[1] * e[0]) / den          # along the beam
            u = (w[0] * d[:, 1] - w[1] * d[:, 0]) / den    # along the segment
        hit = (np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1)
        r = np.where(hit & (t < r), t, r)
    for c, rad in discs:
        w = s - np.asarray(c, float)
        b = d @ w
        disc = b * b - (w @ w - rad * rad)
        t = -b - np.sqrt(np.maximum(disc, 0.0))
        r = np.where((disc >= 0) & (t > 0) & (t < r), t, r)
    keep = r <= max_range
    return s + (r[keep] + rng.normal(0.0, noise, keep.sum()))[:, None] * d[keep]


def box_segments(centre, size, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    h = size / 2
    corners = np.array([[h, h], [-h, h], [-h, -h], [h, -h]]) @ np.array([[c, s], [-s, c]]) + centre
    return [(corners[k], corners[(k + 1) % 4]) for k in range(4)]


def lawnmower(lo, hi, spacing, speed, dt):
    """Sensor positions of a robot driving boustrophedon lanes over [lo, hi]^2."""
    pts = []
    for k, y in enumerate(np.arange(lo, hi + 1e-9, spacing)):
        xs = np.arange(lo, hi + 1e-9, speed * dt)
        pts += [(x, y) for x in (xs if k % 2 == 0 else xs[::-1])]
    return np.array(pts)


@pytest.mark.parametrize("speed, yaw", [(0.5, 0.3), (1.0, 0.3), (1.0, 0.8)])
def test_the_unmapped_box_of_obstacle_part_never_becomes_a_walker(speed, yaw):
    """The 1.5 m box at (5, 5) (obstacle_part: yaw 0.3), seen from a robot covering
    [2.5, 7.5]^2 with lanes 0.9 m apart (it sees every face in turn). Without the static
    evidence it was a walker in 109 of 450 updates, at up to 1.3 m/s."""
    rng = np.random.default_rng(10)
    tr = Tracker()
    walls = box_segments(np.array([5.0, 5.0]), 1.5, yaw)
    path = lawnmower(2.5, 7.5, 0.9, speed, DT)
    inside = np.array([not (abs(p[0] - 5.0) < 1.3 and abs(p[1] - 5.0) < 1.3) for p in path])
    path = path[inside]                       # lanes stop short of the box
    moving_updates, fastest = 0, 0.0
    for k, s in enumerate(path):
        tr.update(lidar(s, walls, rng=rng), k * DT)
        moving_updates += bool(tr.moving())
        fastest = max([fastest] + [t.speed for t in tr.confirmed()])
    assert moving_updates == 0, fastest
    assert len(tr.confirmed()) == 1


def test_a_walker_past_the_box_is_a_moving_track_within_2_s():
    """The same box, the robot standing beside it; a person walking along y = 8 at 1 m/s."""
    rng = np.random.default_rng(11)
    tr = Tracker()
    walls = box_segments(np.array([5.0, 5.0]), 1.5, 0.3)
    sensor = np.array([2.5, 6.3])
    first = None
    for k in range(80):
        t = k * DT
        tr.update(lidar(sensor, walls, [(np.array([1.0 + t, 8.0]), 0.3)], rng=rng), t)
        if tr.moving() and first is None:
            first = t
    moving = tr.moving()
    assert first is not None and first <= 2.0
    assert len(moving) == 1 and np.linalg.norm(moving[0].velocity - [1.0, 0.0]) < 0.2
