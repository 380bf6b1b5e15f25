"""The people figures of a run (issue 20; coverage_nav.sim.people and the mission report's
fields): contacts with actors while the robot moved, the nearest its footprint came to an
actor's disc while moving, the time it stood with an actor near; on synthetic trajectories,
in the simulator, and the report's reading of /sim/people and /safety/state."""
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from coverage_nav.evaluation.mission_report import FIGURES, markdown, people_and_safety, safety_counts
from coverage_nav.robot_config import load_robot_config
from coverage_nav.sim.people import PeopleWatch, people_figures, polygon_distance

FOOTPRINT = load_robot_config().footprint            # 0.80 x 0.84 m


class Standing:
    """An actor at ``xy`` during [t0, t1), far away otherwise."""

    def __init__(self, xy, t0=-math.inf, t1=math.inf, radius=0.3):
        self.xy, self.t0, self.t1, self.radius = tuple(xy), t0, t1, radius

    def position(self, t):
        return self.xy if self.t0 <= t < self.t1 else (100.0, 100.0)


def drive_stand_drive():
    """As the simulator writes it (a row per 2.5 cm): +x at 1 m/s from (0, 0) to (10, 0),
    standing there 20 s (no rows), then on at 1 m/s to (15, 0)."""
    xs = np.arange(0.0, 10.0 + 1e-9, 0.025)
    first = np.c_[xs, xs, np.zeros_like(xs), np.zeros_like(xs)]
    xs2 = np.arange(10.025, 15.0 + 1e-9, 0.025)
    second = np.c_[30.0 + (xs2 - 10.0), xs2, np.zeros_like(xs2), np.zeros_like(xs2)]
    return np.vstack([first, second])


def test_polygon_distance_is_zero_inside_and_euclidean_outside():
    sq = np.array([[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]])          # ccw
    assert polygon_distance(sq, (0.2, -0.5)) == 0.0
    assert polygon_distance(sq, (3.0, 0.0)) == pytest.approx(2.0)
    assert polygon_distance(sq, (4.0, 5.0)) == pytest.approx(5.0)


def test_figures_of_a_drive_a_stand_and_a_drive():
    traj = drive_stand_drive()
    beside = Standing((5.0, 1.5))                     # passed while moving, 1.5 m off the line
    at_stop = Standing((11.0, 1.3), 15.0, 25.0)       # beside the standing robot for 10 s
    fig = people_figures(traj, [beside, at_stop], FOOTPRINT, [(20.0, "actors[1]", 0.0)])
    assert fig["contacts_total"] == 1 and fig["contacts_moving"] == 0     # it walked into the robot
    assert fig["min_distance_to_people_m"] == pytest.approx(1.5 - 0.42 - 0.3, abs=0.01)
    assert fig["time_stopped_for_people_s"] == pytest.approx(10.0, abs=0.1)


def test_a_contact_without_its_speed_takes_the_trajectorys():
    traj = drive_stand_drive()
    fig = people_figures(traj, [], FOOTPRINT, [(5.0, "actors[0]"), (20.0, "actors[0]"), (32.0, "actors[0]")])
    assert fig["contacts_total"] == 3 and fig["contacts_moving"] == 2     # the one at 20 s: it stood
    assert fig["min_distance_to_people_m"] == 0.0                          # touched while moving
    assert fig["time_stopped_for_people_s"] == 0.0


def test_a_person_far_from_the_standing_robot_is_no_stop_for_people():
    traj = drive_stand_drive()
    fig = people_figures(traj, [Standing((10.0, 3.5))], FOOTPRINT)       # 3.08 m off the footprint
    assert fig["time_stopped_for_people_s"] == 0.0
    fig = people_figures(traj, [Standing((10.0, 2.8))], FOOTPRINT)       # 2.08 m off it
    assert fig["time_stopped_for_people_s"] == pytest.approx(20.0, abs=0.1)
    assert fig["min_distance_to_people_m"] == pytest.approx(2.8 - 0.42 - 0.3, abs=0.01)


def test_the_watch_counts_touching_as_zero_distance():
    w = PeopleWatch(FOOTPRINT)
    w.sample(0.0, (0.0, 0.0, 0.0), 0.5, [(0.5, 0.0, 0.3)])                 # overlapping
    w.sample(0.1, (0.0, 0.0, 0.0), 0.5, [(3.0, 0.0, 0.3)])
    assert w.figures()["min_distance_to_people_m"] == 0.0


# --- in the simulator --------------------------------------------------------------------
def crossing_sim(tmp_path, x=2.0):
    """A person walking across the robot's line at ``x`` (the robot at the origin, heading +x)."""
    from sim_helpers import make_sim
    actor = {"type": "person", "radius": 0.3, "speed": 1.0, "loop": False, "waypoints": [[x, -3.0], [x, 3.0]]}
    return make_sim(tmp_path, lidar=False, actors=[actor], area=[[-3, -3], [4, -3], [4, 3], [-3, 3]])


def test_the_simulator_counts_a_contact_while_driving_into_a_walker(tmp_path):
    sim = crossing_sim(tmp_path)
    sim.run(5.0, 0.5, 0.0)
    fig = sim.people.figures()
    assert fig["contacts_total"] >= 1 and fig["contacts_moving"] == fig["contacts_total"]
    assert fig["min_distance_to_people_m"] == 0.0
    assert sim.people.contacts[0][1] == "actors[0]" and sim.people.contacts[0][2] > 0.4


def test_the_simulator_counts_a_walker_walking_into_the_standing_robot_as_not_moving(tmp_path):
    sim = crossing_sim(tmp_path, x=0.2)                          # the walk runs through the robot
    sim.run(6.0)
    fig = sim.people.figures()
    assert fig["contacts_total"] == 1 and fig["contacts_moving"] == 0
    assert fig["min_distance_to_people_m"] is None             # it never moved
    assert 3.0 < fig["time_stopped_for_people_s"] <= 6.0


def test_the_simulators_summary_holds_the_people_figures(tmp_path):
    from coverage_nav.sim.report import _save_data
    sim = crossing_sim(tmp_path)
    sim.run(5.0, 0.5, 0.0)
    paths = {n: str(tmp_path / n) for n in ("trajectory.csv", "summary.json")}
    _save_data(sim, np.array(sim.trajectory).reshape(-1, 7), sim.coverage_percent(), paths)
    summary = json.load(open(paths["summary.json"]))
    assert summary["people"] == json.loads(json.dumps(sim.people.figures()))
    assert summary["actor_contacts"][0][1] == "actors[0]"
    # The post-hoc figures of the recorded trajectory agree with the live ones.
    traj = np.loadtxt(paths["trajectory.csv"], delimiter=",", skiprows=1, ndmin=2)
    again = people_figures(traj, sim.world.actors, FOOTPRINT, summary["actor_contacts"])
    assert again["contacts_moving"] == summary["people"]["contacts_moving"]
    assert again["min_distance_to_people_m"] == pytest.approx(0.0, abs=0.05)


# --- the mission report's fields -------------------------------------------------------
def test_safety_counts_read_json_and_message_fields_and_refuse_the_rest():
    assert safety_counts({"state": "clear", "stops": 3, "slowdowns": 7}) == (3, 7, None, None)
    assert safety_counts(SimpleNamespace(stops=2, slowdowns=0, state="stop", stop_time=1.5,
                                         slow_time=0)) == (2, 0, 1.5, 0.0)
    assert safety_counts({"stops": 1}) == (1, None, None, None)
    assert safety_counts({"slow_time": "long", "stop_time": float("inf")}) is None
    assert safety_counts({"state": "clear"}) is None and safety_counts(SimpleNamespace()) is None
    assert safety_counts({"stops": "many", "slowdowns": -1}) is None
    assert safety_counts({"stops": True, "slowdowns": float("nan")}) is None


def test_people_and_safety_fields_are_null_without_their_topics():
    out = people_and_safety(None, None)
    assert set(out) == {"contacts_moving", "contacts_total", "min_distance_to_people_m",
                        "time_stopped_for_people_s", "safety_stops", "safety_slowdowns",
                        "safety_stop_time_s", "safety_slow_time_s"}
    assert all(v is None for v in out.values())
    people = {"contacts_total": 2, "contacts_moving": 0, "min_distance_to_people_m": 0.61,
              "time_stopped_for_people_s": 12.5}
    out = people_and_safety(people, (5, 9, 30.0, 12.0), (2, 4, 10.0, 2.0))
    assert out == {**people, "safety_stops": 3, "safety_slowdowns": 5,     # this mission's
                   "safety_stop_time_s": 20.0, "safety_slow_time_s": 10.0}
    assert people_and_safety(people, (5, 9), (2, 4))["safety_stop_time_s"] is None  # an older limiter
    assert people_and_safety(people, (1, 9), (2, 4))["safety_stops"] == 1   # the limiter restarted
    assert people_and_safety(people, (5, None), None)["safety_slowdowns"] is None
    assert {"contacts_moving", "safety_stops"} <= set(FIGURES)
    assert "| contacts_moving | 0 |" in markdown(out)


def test_terrain_figures_are_copied_from_sim_terrain_and_null_without_it():
    from coverage_nav.evaluation.mission_report import terrain_report
    assert terrain_report(None) == {"max_tilt_deg": None, "dropoff_crossings": None, "tipped_over": None}
    got = terrain_report({"max_tilt_deg": 12.5, "dropoff_crossings": 1, "tipped_over": None, "extra": 3})
    assert got == {"max_tilt_deg": 12.5, "dropoff_crossings": 1, "tipped_over": None}
