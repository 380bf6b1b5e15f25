"""Moving vs static in the tracker (issue 20): sustained motion over time, not the Kalman
velocity. A static box whose visible faces change as the robot drives past never becomes a
walker; people walking at 0.5 and 1.2 m/s, a person walking off after a minute standing
and a machine are moving within 1.5 s."""
import math

import numpy as np
import pytest

from coverage_nav.perception.tracks import Tracker, TrackerConfig, sustained_motion
from test_mission_tracks import DT, box_segments, lidar

NO_STATIC_EVIDENCE = {"static_dwell": 1e9}     # the motion test alone must hold


def rect_segments(centre, sx, sy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) / 2.0
    corners = local @ np.array([[c, s], [-s, c]]) + centre
    return [(corners[k], corners[(k + 1) % 4]) for k in range(4)]


def first_moving(tracker, frames, t0, t1):
    """Feeds ``frames(t)`` every DT over [t0, t1); the first t with a moving track (None)."""
    first = None
    for k in range(int(round((t1 - t0) / DT))):
        t = t0 + k * DT
        tracker.update(frames(t), t)
        if first is None and tracker.moving():
            first = t
    return first


# --- a static box ----------------------------------------------------------------------
@pytest.mark.parametrize("evidence", [{}, NO_STATIC_EVIDENCE], ids=["default", "motion_test_alone"])
@pytest.mark.parametrize("yaw", [0.0, 0.5, math.pi / 4, math.pi / 2])
@pytest.mark.parametrize("speed, gap", [(1.0, 1.5), (0.5, 1.5), (1.0, 0.6)])
def test_a_static_box_passed_at_1_5_m_is_never_a_moving_track(yaw, speed, gap, evidence):
    """A 1.2 x 0.8 m box; the robot's lidar drives past on a straight lane whose nearest
    point to the box is ``gap`` away (1.5 m; 0.6 m: 0.18 m between it and the footprint),
    from 8 m before to 8 m after it: only the faces in view return points (the centroid
    wandered 1.2 m along the lane over the pass)."""
    rng = np.random.default_rng(20)
    walls = rect_segments(np.zeros(2), 1.2, 0.8, yaw)
    lane_y = -(max(abs(p[1]) for seg in walls for p in seg) + gap)
    tr = Tracker(TrackerConfig(**evidence))
    updates, moving, fastest = 0, 0, 0.0
    for k in range(int(round(16.0 / speed / DT))):
        t = k * DT
        tr.update(lidar(np.array([-8.0 + speed * t, lane_y]), walls, beams=512, rng=rng), t)
        updates += 1
        moving += len(tr.moving())
        fastest = max([fastest] + [x.speed for x in tr.confirmed()])
    assert moving == 0, fastest
    assert len(tr.confirmed()) == 1


def flat(xy, cell=0.05):
    """As cloud_filter's /points_2d: one point per 5 cm cell."""
    _, keep = np.unique(np.floor(xy / cell).astype(np.int64), axis=0, return_index=True)
    return xy[np.sort(keep)]


def sim_obstacle_points(sim, pose, t):
    """The simulator's 3-D lidar (32 x 512) at ``pose``: its obstacle and actor returns in
    the map, flattened."""
    from coverage_nav.sim.cloud import ACTOR, OBSTACLE
    cloud = sim.lidar.scan(pose, t, sim.actor_states(t))
    keep = (cloud.label == OBSTACLE) | (cloud.label == ACTOR)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    xy = cloud.xyz[keep][:, :2].astype(float) + np.asarray(sim.robot.lidar.mount[:2], float)
    return flat(xy @ np.array([[c, s], [-s, c]]) + pose[:2])


@pytest.mark.parametrize("yaw", [0.0, 0.3, 0.8, math.pi / 2])
@pytest.mark.parametrize("gap", [1.5, 0.6])
def test_a_static_box_in_the_simulator_passed_at_1_m_s_is_never_a_moving_track(tmp_path, yaw, gap):
    """The same with the project's simulator, a 1.2 x 0.8 x 1.0 m box: far off, its faces
    at a grazing angle give single lidar columns, which slide along them as the robot drives."""
    from sim_helpers import make_sim
    half = 0.5 * (abs(1.2 * math.sin(yaw)) + abs(0.8 * math.cos(yaw)))
    lane = -(half + gap)
    sim = make_sim(tmp_path, obstacles=[{"type": "box", "x": 0.0, "y": 0.0, "yaw": yaw, "size": [1.2, 0.8, 1.0]}],
                   robot={"start": [-8.0, lane, 0.0]}, area=[[-9, -4], [9, -4], [9, 1], [-9, 1]])
    tr = Tracker()
    moving, seen = 0, 0
    for k in range(160):
        t = k * DT
        tr.update(sim_obstacle_points(sim, (-8.0 + t, lane, 0.0), t), t)
        seen += bool(tr.confirmed())
        moving += len(tr.moving())
    assert seen > 100 and moving == 0


@pytest.mark.parametrize("kind, radius, speed", [("person", 0.3, 0.5), ("person", 0.3, 1.2), ("machine", 1.1, 1.5)])
@pytest.mark.parametrize("distance", [3.0, 8.0])
def test_people_and_machines_in_the_simulator_are_moving_within_1_5_s(tmp_path, kind, radius, speed, distance):
    """Walking across the view of the simulator's lidar on a robot driving at 1 m/s."""
    from sim_helpers import make_sim
    start = np.array([-speed * 1.5, distance])
    sim = make_sim(tmp_path, actors=[{"type": kind, "radius": radius, "speed": speed, "loop": False,
                                      "waypoints": [start.tolist(), (start + [60.0 * speed, 0.0]).tolist()]}],
                   robot={"start": [-3.0, -3.0, 0.0]}, area=[[-4, -4], [4, -4], [4, 4], [-4, 4]])
    tr = Tracker()
    first = first_moving(tr, lambda t: sim_obstacle_points(sim, (-3.0 + t, -3.0, 0.0), t), 0.0, 2.0)
    assert first is not None and first <= 1.5, first
    v = tr.moving()[0].velocity                  # the way it goes (a machine's speed lags: 0.9 of 1.5 m/s)
    assert v[0] > 0.95 * np.hypot(*v) and np.hypot(*v) > 0.5 * speed


# --- people and machines ---------------------------------------------------------------
WALKS = {"across": (np.array([-2.0, 4.0]), np.array([1.0, 0.0])),
         "towards": (np.array([0.5, 7.0]), np.array([0.0, -1.0])),
         "away": (np.array([-0.5, 2.0]), np.array([0.2, 1.0]) / math.hypot(0.2, 1.0))}


@pytest.mark.parametrize("walk", sorted(WALKS))
@pytest.mark.parametrize("speed", [0.5, 1.2])
def test_a_walking_person_is_moving_within_1_5_s(speed, walk):
    rng = np.random.default_rng(21)
    start, heading = WALKS[walk]
    tr = Tracker()
    first = first_moving(tr, lambda t: lidar(np.zeros(2), discs=[(start + speed * heading * t, 0.3)], rng=rng),
                         0.0, 3.0)
    assert first is not None and first <= 1.5, first
    m = tr.moving()
    assert len(m) == 1 and np.linalg.norm(m[0].velocity - speed * heading) < 0.25


@pytest.mark.parametrize("speed", [0.5, 1.2])
def test_a_person_standing_a_minute_then_walking_off_is_moving_within_1_5_s(speed):
    """Seen from a robot standing 3 m away, the person stands 60 s (never moving), then
    walks off across the robot's view."""
    rng = np.random.default_rng(22)
    here, heading = np.array([3.0, 0.5]), np.array([0.0, 1.0])

    def person(t):
        return here + heading * speed * max(0.0, t - 60.0)
    tr = Tracker()
    sensor = np.zeros(2)
    assert first_moving(tr, lambda t: lidar(sensor, discs=[(person(t), 0.3)], rng=rng, noise=0.02), 0.0, 60.0) is None
    assert len(tr.confirmed()) == 1
    first = first_moving(tr, lambda t: lidar(sensor, discs=[(person(t), 0.3)], rng=rng, noise=0.02), 60.0, 63.0)
    assert first is not None and first - 60.0 <= 1.5, first
    assert [t.id for t in tr.moving()] == [tr.confirmed()[0].id]       # the same track walked off


@pytest.mark.parametrize("speed, within", [(1.5, 1.5), (1.0, 1.5), (0.5, 3.0)])
def test_a_machine_is_moving_within_1_5_s_with_its_larger_radius(speed, within):
    """A machine actor (a 1.1 m disc) driving past the robot 5 m away (a slow one, its
    centroid's wander as large as a box's, in 3 s)."""
    rng = np.random.default_rng(23)
    start, heading = np.array([-4.0, 5.0]), np.array([1.0, 0.0])
    tr = Tracker()
    first = first_moving(tr, lambda t: lidar(np.zeros(2), discs=[(start + speed * heading * t, 1.1)], rng=rng),
                         0.0, within + 0.5)
    assert first is not None and first <= within, first
    m = tr.moving()
    assert len(m) == 1 and 1.0 <= m[0].radius <= 1.5
    assert np.linalg.norm(m[0].velocity - speed * heading) < 0.3


@pytest.mark.parametrize("sensor", [(0.0, 0.0), (-4.0, 3.0), (-6.0, 4.3)])
def test_two_people_abreast_stay_moving_though_their_clusters_merge(sensor):
    """0.65 m apart centre to centre at 1 m/s: seen from behind, their near halves make one
    cluster, which both tracks share (coasting, as when two people cross); its motion is theirs
    (merged from 0.5 s on, moving from 2.2 s: a second of the merged cluster's trail)."""
    rng = np.random.default_rng(26)
    tr = Tracker()
    for k in range(70):
        t = k * DT
        a = np.array([-3.0 + t, 4.0])
        tr.update(lidar(np.array(sensor), discs=[(a, 0.3), (a + [0.0, 0.65], 0.3)], rng=rng), t)
        if t >= 2.5:
            moving = tr.moving()
            assert moving, t
            assert all(np.linalg.norm(m.velocity - [1.0, 0.0]) < 0.3 for m in moving), t


def test_a_walker_passing_the_box_is_moving_and_the_box_is_not():
    """The robot drives past a box while a person walks the other way beside it."""
    rng = np.random.default_rng(24)
    walls = box_segments(np.array([5.0, 5.0]), 1.2, 0.4)
    tr = Tracker()
    for k in range(60):
        t = k * DT
        sensor = np.array([1.0 + 0.8 * t, 3.2])
        tr.update(lidar(sensor, walls, [(np.array([9.0 - 0.8 * t, 1.5]), 0.3)], rng=rng), t)
        assert all(m.position[1] < 2.0 for m in tr.moving()), t
    moving = tr.moving()
    assert len(moving) == 1 and np.linalg.norm(moving[0].velocity - [-0.8, 0.0]) < 0.2
    assert len(tr.confirmed()) == 2


# --- the test itself -------------------------------------------------------------------
def trail(times, xy, spread=0.35):
    xy = np.asarray(xy, float)
    return np.c_[times, xy, np.full(len(times), spread)]


def test_sustained_motion_wants_distance_time_size_and_a_steady_walk():
    c = TrackerConfig()
    t = np.arange(0.0, 1.21, 0.1)
    walk = np.c_[0.5 * t, np.zeros_like(t)]                      # 0.5 m/s
    assert sustained_motion(trail(t, walk), c)
    assert not sustained_motion(trail(t[:9], walk[:9]), c)     # 0.8 s: too short
    assert not sustained_motion(trail(t, walk, spread=0.8), c)  # 0.6 m is within a 0.8 m body's wander
    jump = np.where(t[:, None] < 0.6, 0.0, 1.0) * [0.6, 0.0]   # a face comes into view
    assert not sustained_motion(trail(t, jump), c)
    rng = np.random.default_rng(25)
    assert not sustained_motion(trail(t, rng.normal(0.0, 0.05, (len(t), 2))), c)
    back = np.c_[np.where(t < 0.8, t, 1.6 - t), np.zeros_like(t)]  # out 0.8 m, back 0.4 m
    assert not sustained_motion(trail(t, back), c)
    slow = np.arange(0.0, 3.01, 0.1)                           # 0.2 m/s for 3 s: 0.6 m
    assert sustained_motion(trail(slow, np.c_[0.2 * slow, 0 * slow]), c)
