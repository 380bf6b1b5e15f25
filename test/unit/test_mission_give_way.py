"""GiveWay in the mission tree, with the kinematic fakes and people who avoid nothing:
the robot gets off a person's path and finishes its lane afterwards; without a person
GiveWay never runs; the footprint stays in the area."""
import math
import os
import sys
from concurrent.futures import Future
from types import SimpleNamespace

import numpy as np
import pytest
from py_trees.common import Status

sys.path.insert(0, os.path.dirname(__file__))
from coordinator_fakes import Clock, FakePlanner, FakeWorld, free_grid, lanes  # noqa: E402

from coverage_nav.coordinator.bt.give_way import GiveWay  # noqa: E402
from coverage_nav.coordinator.bt.tree import create_root  # noqa: E402
from coverage_nav.coordinator.config import MissionConfig  # noqa: E402
from coverage_nav.coordinator.interfaces import PlanAnswer  # noqa: E402
from coverage_nav.coordinator.mission import MissionGoal, MissionState  # noqa: E402
from coverage_nav.coordinator.motion.escape import AreaCheck, footprint_corners  # noqa: E402
from coverage_nav.perception.prediction import first_contact, lateral_offset  # noqa: E402
from coverage_nav.geometry import rasterize_polygon  # noqa: E402
from coverage_nav.world import Actor  # noqa: E402

DT = 0.1
AREA = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
INNER = [[0.5, 0.5], [3.5, 0.5], [3.5, 3.5], [0.5, 3.5]]     # lanes 0.5 m off the edge, as planned


def person(a, b, start_time=0.0, speed=1.0):
    """A person walking back and forth between a and b, as in maps/dynamic.world.yaml."""
    return Actor("person", 0.3, 1.8, speed, False, start_time, np.array([a, b], float))


def make(actors=(), give_way=True, start=(0.5, 0.5, 0.0)):
    grid = free_grid(9.0, origin=(-2.5, -2.5))
    clock = Clock()
    cfg = MissionConfig(blocked_wait=2.0, pose_timeout=30.0, lane_offset=0.42, pass_distance=0.35,
                        drive_runs=False, turn_clearance=0.0, headland=False)
    cfg.give_way = give_way                    # a GiveWay parameter the mission config may carry
    mission = MissionState(MissionGoal(np.asarray(AREA, float), "boustrophedon", "move_base", 4.0),
                           grid, cfg, clock=clock)
    world = FakeWorld(grid, area=AREA, start=start, actors=actors, drivable=True)
    inner = rasterize_polygon(grid, INNER)
    # Lanes at y = 0.825, 1.725, 2.625, 3.475, x from 0.525 to 3.475.
    planner = FakePlanner(grid, lambda target, n: PlanAnswer(True, lanes(target & inner, grid), "lanes"))
    root = create_root(mission, planner, world, world)
    return root, mission, world, clock


def run(root, world, clock, max_ticks=6000):
    """Ticks to the end; returns (status, largest footprint excursion out of the area, m)."""
    area, out = AreaCheck(AREA), 0.0
    for _ in range(max_ticks):
        root.tick_once()
        if root.status != Status.RUNNING:
            return root.status, out
        world.step(DT)
        clock.t += DT
        out = max(out, area.outside_by(footprint_corners(*world.pose, 0.40, 0.42)))
    raise AssertionError("the mission did not end")


def baseline_coverage() -> float:
    """C% of the same mission with nobody walking."""
    root, mission, world, clock = make()
    assert run(root, world, clock)[0] == Status.SUCCESS
    return world.coverage.percent()


def give_ways(root) -> list:
    return [n for n in root.iterate() if isinstance(n, GiveWay)]


# --- geometry ------------------------------------------------------------------------
def test_first_contact_head_on_behind_and_alongside():
    # Head-on at 2 m/s closing from 5 m, contact distance 1 m: 2 s.
    assert first_contact([5.0, 0.0], [-2.0, 0.0], 1.0, 4.0) == pytest.approx(2.0)
    assert first_contact([5.0, 0.0], [-2.0, 0.0], 1.0, 1.5) is None          # beyond the horizon
    assert first_contact([-3.0, 0.0], [-1.0, 0.0], 1.0, 10.0) is None        # walking away
    assert first_contact([5.0, 1.5], [-1.0, 0.0], 1.0, 10.0) is None         # passes 1.5 m beside
    assert first_contact([0.5, 0.0], [0.0, 0.0], 1.0, 4.0) == 0.0            # already inside
    assert first_contact([0.5, 0.0], [-1.0, 0.0], 1.0, 4.0) == 0.0           # ... and coming
    assert first_contact([0.5, 0.0], [1.0, 0.0], 1.0, 4.0) is None           # ... and leaving
    s, n = lateral_offset([2.0, 1.0], np.array([0.0, 0.0]), np.array([1.0, 0.0]))
    assert s == pytest.approx(1.0) and np.allclose(n, [0.0, 1.0])


# --- in the tree ---------------------------------------------------------------------
# Along the lane at y = 2.625, back and forth through the area every 16 s (in the dynamic
# world every 13 s through a 10 m square: here the square is 4 m, so the walk goes on
# farther beyond it, or the robot would have no time between two passes).
# Starting from the right, 5 s in, the person meets the robot head-on on that lane.
LANE_WALKER = ([10.0, 2.6], [-6.0, 2.6], 5.0)


def test_a_person_walking_along_a_lane_makes_the_robot_give_way_and_the_lane_is_finished():
    root, mission, world, clock = make([person(*LANE_WALKER)])
    status, out = run(root, world, clock)
    assert status == Status.SUCCESS
    assert world.collisions == 0
    assert world.min_clearance > 0.1            # m between footprint and person, at worst
    assert sum(g.events for g in give_ways(root)) >= 2
    assert any("give way" in text and "passed" in text for _, text in mission.events)
    assert world.coverage.percent() >= baseline_coverage() - 1.0
    assert mission.poses_skipped_failed == 0
    assert out <= 0.1


def test_without_give_way_the_same_person_walks_into_the_robot():
    root, mission, world, clock = make([person(*LANE_WALKER)], give_way=False)
    assert run(root, world, clock)[0] == Status.SUCCESS
    assert world.collisions >= 1                 # the scenario is a real test of GiveWay


def test_a_person_crossing_the_lanes_is_given_way_to():
    root, mission, world, clock = make([person([2.0, -6.0], [2.0, 10.0], start_time=1.0)])
    status, out = run(root, world, clock)
    assert status == Status.SUCCESS
    assert world.collisions == 0 and world.min_clearance > 0.05
    assert sum(g.events for g in give_ways(root)) >= 1
    assert world.coverage.percent() >= baseline_coverage() - 1.0 and out <= 0.1


def test_a_person_along_the_edge_lane_the_robot_never_leaves_the_area():
    # The bottom lane (y = 0.825) is the person's path: the robot has no room below it.
    root, mission, world, clock = make([person([-6.0, 0.9], [10.0, 0.9], start_time=3.0)])
    status, out = run(root, world, clock)
    assert status == Status.SUCCESS
    assert out <= 0.1
    assert world.collisions == 0


def test_no_person_no_give_way():
    root, mission, world, clock = make()
    assert run(root, world, clock)[0] == Status.SUCCESS
    assert sum(g.events for g in give_ways(root)) == 0
    assert world.nudges == 0 and world.cancels == 0
    assert not any("give way" in text for _, text in mission.events)


def test_a_person_far_off_the_lanes_is_ignored():
    root, mission, world, clock = make([person([-6.0, 7.0], [10.0, 7.0])])
    assert run(root, world, clock)[0] == Status.SUCCESS
    assert sum(g.events for g in give_ways(root)) == 0


def test_give_way_is_the_first_child_of_every_drive_plan():
    root, *_ = make()
    plans = [n for n in root.iterate() if n.name == "DrivePlan"]
    assert plans and all(isinstance(p.children[0], GiveWay) for p in plans)
    assert all(not p.memory for p in plans)


# --- the behaviour alone -------------------------------------------------------------
def alone(actors, start, tracks=None):
    """GiveWay ticked by itself over a FakeWorld (``tracks``: a fixed moving_obstacles())."""
    root, mission, world, clock = make(actors, start=start)
    if tracks is not None:
        world.moving_obstacles = lambda: tracks
    gw = GiveWay("GiveWay", mission, nav=world, world=world)
    return gw, mission, world, clock


def tick(gw, world, clock, seconds):
    statuses = []
    for _ in range(int(round(seconds / DT))):
        gw.tick_once()
        statuses.append(gw.status)
        world.step(DT)
        clock.t += DT
    return statuses


def test_the_robot_leaves_the_line_on_its_own_side_and_goes_on_once_passed():
    # The robot stands 0.2 m below the person's line; the person comes from 5 m.
    gw, mission, world, clock = alone([person([7.0, 2.2], [-6.0, 2.2])], start=(2.0, 2.0, 0.0))
    statuses = tick(gw, world, clock, 12.0)
    assert Status.RUNNING in statuses and statuses[-1] == Status.FAILURE
    assert world.collisions == 0 and world.min_clearance > 0.15
    assert gw.events == 1
    # Off below the line, by the contact distance at least, and back in the area.
    assert 2.2 - world.pose[1] >= 0.58 + 0.3 + 0.25 - 0.01
    assert world.pose[1] > 0.42


@pytest.mark.parametrize("yaw, up", [(math.pi / 2, True), (-math.pi / 2, False), (1.2, True)])
def test_on_the_line_the_robot_leaves_it_on_the_side_it_faces(yaw, up):
    # 0.05 m off the line of a person coming from 5 m: a robot turning round to the
    # other side was hit (dynamic_part, twice).
    gw, mission, world, clock = alone([person([7.0, 2.0], [-6.0, 2.0])], start=(2.0, 2.05, yaw))
    tick(gw, world, clock, 10.0)
    assert gw.events == 1 and world.collisions == 0 and world.min_clearance > 0.15
    off = world.pose[1] - 2.0
    assert (off if up else -off) >= 0.58 + 0.3 + 0.05


def test_on_the_line_facing_off_it_the_robot_drives_off_at_once_without_turning_round():
    # On the line of a person 6 m off, facing 126 deg (off the line, a little back towards
    # the person): straight on is the way off. Rollouts cut before the person came near
    # scored running ahead of it best, which needs a half turn first; the choice flipped as
    # the robot turned, and it turned in place on the line for 2.5 s (dynamic_part).
    yaw0 = math.radians(126.0)
    gw, mission, world, clock = alone([person([-4.0, 2.0], [9.0, 2.0])], start=(2.0, 2.0, yaw0))
    tick(gw, world, clock, 1.5)
    assert gw.status == Status.RUNNING
    assert world.pose[1] - 2.0 >= 0.4, world.pose                   # moving off from the start
    assert abs(math.remainder(world.pose[2] - yaw0, 2 * math.pi)) < math.radians(60), world.pose
    tick(gw, world, clock, 8.0)
    assert world.collisions == 0 and world.min_clearance > 0.4


def test_a_person_turning_round_does_not_send_the_robot_across_its_line():
    # 0.3 m below the line of a person just past it, who turns round after 1 s: the line's
    # normal flips with its walking direction, the robot's side must not (kept as a sign
    # of that normal, it drove up across the line into the person: dynamic_part).
    walker = SimpleNamespace(id=3, position=np.array([3.3, 2.2]), velocity=np.array([1.0, 0.0]), radius=0.3)
    gw, mission, world, clock = alone([], start=(2.0, 1.9, 0.0), tracks=[walker])
    tick(gw, world, clock, 1.0)
    assert gw.status == Status.RUNNING and world.pose[1] < 1.9
    walker.velocity = np.array([-1.0, 0.0])
    highest = world.pose[1]
    for _ in range(40):
        tick(gw, world, clock, 0.1)
        highest = max(highest, world.pose[1])
    assert highest < 1.9 and 2.2 - world.pose[1] >= 0.58 + 0.3 + 0.25 - 0.15


@pytest.mark.parametrize("yaw, w", [(math.pi / 2, 0.0), (math.pi / 2 + 0.4, 1.0)])
def test_the_escape_reverses_no_faster_than_stops_it_in_its_room_after_a_late_tick(yaw, w):
    # The robot's centre 1.2 m above the south edge, reversing towards it; the tree's ticks
    # came 0.5 s apart, the pose 0.3 s old: going on that long at v (turning at w), then
    # braking at give_way_brake, it must stop before its room ends (the footprint inside,
    # the centre 0.42 m in) whichever of its headings meanwhile it goes on along.
    gw, mission, world, clock = alone([], start=(2.0, 1.2, yaw))
    gw._gaps = [0.1, 0.5, 0.2]
    a, lat = gw.p.give_way_brake, gw.latency()
    assert math.isclose(lat, gw.p.give_way_latency + 0.5)
    pose = (2.0, 1.2, yaw)
    free = min(gw._straight_reach(pose, (math.cos(b), math.sin(b)), 1.5)
               for b in (yaw + math.pi, yaw + math.pi + w * lat))
    assert 0.3 < free < 1.4                          # the room behind ends within the look-ahead
    v = gw._braked(pose, -0.9, w)
    assert -0.9 < v < 0.0
    assert abs(v) * lat + v * v / (2.0 * a) <= free + 1e-6
    assert gw._braked(pose, 0.9, w) > abs(v)         # away from the edge: faster


def test_a_track_that_never_passes_is_ignored_after_the_timeout():
    stuck = [SimpleNamespace(id=7, position=np.array([3.5, 2.0]), velocity=np.array([-1.0, 0.0]), radius=0.3)]
    gw, mission, world, clock = alone([], start=(1.5, 2.0, 0.0), tracks=stuck)
    statuses = tick(gw, world, clock, 40.0)
    assert statuses[0] == Status.RUNNING and statuses[-1] == Status.FAILURE
    assert 29.0 <= DT * statuses.index(Status.FAILURE) <= 31.5
    assert any("ignored" in text for _, text in mission.events)


def test_an_ignored_track_that_walks_at_the_standing_robot_is_given_way_to_again():
    # Ignored after the 30 s wait, the person of dynamic_part walked into a robot 0.44 m off
    # its line. Ignoring spares the mission's progress, never the robot standing in the way.
    walker = SimpleNamespace(id=7, position=np.array([3.5, 2.0]), velocity=np.array([-1.0, 0.0]), radius=0.3)
    gw, mission, world, clock = alone([], start=(1.5, 2.0, 0.0), tracks=[walker])
    statuses = tick(gw, world, clock, 32.0)
    assert Status.FAILURE in statuses and 7 in gw.ignored          # timed out and ignored
    before = np.array(world.pose[:2], float)
    # Now it comes straight at the robot where it stands, 3 m off.
    walker.position = np.array([world.pose[0] + 3.0, world.pose[1]])
    statuses = tick(gw, world, clock, 1.0)
    assert Status.RUNNING in statuses, mission.events[-3:]
    assert np.hypot(*(np.array(world.pose[:2]) - before)) > 0.2    # it drives off the line again


class SlowFuture(Future):
    """A planner answer that comes after ``polls`` looks (the planner working meanwhile)."""

    def __init__(self, answer, polls):
        super().__init__()
        self.set_result(answer)
        self.left = polls

    def done(self):
        self.left -= 1
        return self.left < 0


def test_the_robot_gives_way_while_the_planner_works():
    # The robot waits 20 s for its first plan, standing on the person's path.
    for give_way in (True, False):
        root, mission, world, clock = make([person(*LANE_WALKER)], give_way=give_way, start=(0.8, 2.6, 0.0))
        fake = [n for n in root.iterate() if n.name == "PlanCoverage"][0].planner
        first = fake.request

        def slow_first(target, start, obstacles, first=first, fake=fake):
            polls = 200 if not fake.requests else 0
            return SlowFuture(first(target, start, obstacles).result(), polls)
        fake.request = slow_first
        status, out = run(root, world, clock)
        assert status == Status.SUCCESS
        if give_way:
            assert world.collisions == 0 and out <= 0.1
            assert any("give way" in text for t, text in mission.events if t < 20.0)
            assert mission.plans and mission.plans[0]["success"]
        else:
            assert world.collisions >= 1


def test_area_check_measures_how_far_corners_poke_out():
    l_shape = AreaCheck([[0, 0], [4, 0], [4, 2], [2, 2], [2, 4], [0, 4]])
    assert l_shape.outside_by([[1, 1], [3, 1], [1, 3]]) == 0.0
    assert l_shape.outside_by([[3, 3]]) == pytest.approx(1.0)            # in the notch
    assert l_shape.outside_by([[1, 1], [4.25, 1]]) == pytest.approx(0.25)
    assert l_shape.outside_by(footprint_corners(1.0, 0.3, 0.0, 0.4, 0.42)) == pytest.approx(0.12)
