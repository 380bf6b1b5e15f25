"""people/tracks (ros/people_tracks.py): the tracker's moving tracks as coverage_nav/TrackArray,
a walker's with its position, velocity and radius, a static box's never; tracks with a bad
field left out by name; the tracker runs only when GiveWay or people/tracks needs it."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("coverage_nav.msg")
import rospy  # noqa: E402
from test_mission_tracks import box_points, person_points, walk  # noqa: E402

from coverage_nav.perception.tracks import Tracker  # noqa: E402
from coverage_nav.ros.moving_obstacles import FEED_DEFAULTS, feed_needed  # noqa: E402
from coverage_nav.ros.people_tracks import TRACKS_TOPIC, bad_field, track_array  # noqa: E402


def test_a_walkers_moving_track_is_sent_a_static_box_never():
    rng = np.random.default_rng(4)
    tracker = Tracker()
    sensor = np.array([4.0, 1.0])
    start, vel = np.array([-1.0, 5.0]), np.array([0.9, 0.3])

    def frames(t, r):
        return np.vstack([person_points(start + vel * t, sensor=sensor, rng=r),
                          box_points((6.0, 6.0), sensor=sensor, rng=r)])
    walk(tracker, frames, 4.0, rng)
    assert len(tracker.confirmed()) == 2          # the box is tracked, but not moving
    msg, refused = track_array(tracker.moving(), rospy.Time(12, 500_000_000), "map")
    assert refused == []
    assert (msg.header.stamp.to_sec(), msg.header.frame_id) == (12.5, "map")
    assert len(msg.tracks) == 1
    t = msg.tracks[0]
    truth = start + vel * 3.9
    # The near arc's centroid lies ~2r/pi towards the sensor: within a radius of the truth.
    assert math.hypot(t.position.x - truth[0], t.position.y - truth[1]) < 0.3
    assert math.hypot(t.velocity.x - vel[0], t.velocity.y - vel[1]) < 0.15
    assert t.position.z == t.velocity.z == 0.0
    assert 0.2 <= t.radius <= 0.45
    assert t.id == tracker.moving()[0].id


def _track(id, position=(1.0, 2.0), velocity=(0.5, 0.0), radius=0.3):
    return SimpleNamespace(id=id, position=np.array(position), velocity=np.array(velocity), radius=radius)


def test_tracks_with_a_bad_field_are_left_out_by_name_the_others_sent():
    nan, inf = float("nan"), float("inf")
    tracks = [_track(1, position=(nan, 2.0)), _track(2, velocity=(0.5, inf)), _track(3, radius=-0.2),
              _track(4, radius=nan), _track(5)]
    msg, refused = track_array(tracks, rospy.Time(3), "map")
    assert refused == ["track 1: position.x is nan", "track 2: velocity.y is inf", "track 3: radius is negative (-0.2)",
                       "track 4: radius is nan"]
    assert [t.id for t in msg.tracks] == [5]
    assert (msg.tracks[0].position.x, msg.tracks[0].velocity.x, msg.tracks[0].radius) == (1.0, 0.5, pytest.approx(0.3))
    assert bad_field(_track(6)) == ""
    empty, none_refused = track_array([], rospy.Time(3), "map")
    assert empty.tracks == [] and none_refused == []      # nothing moves: the layer clears


def test_the_tracker_runs_for_give_way_or_for_people_tracks():
    assert TRACKS_TOPIC == "people/tracks"              # relative: namespaces work
    assert FEED_DEFAULTS["tracks_topic"] == ""          # the people layer is fed only on request
    assert not feed_needed({}, give_way=False)               # the default publishes nothing
    assert not feed_needed(None, give_way=False)
    assert feed_needed({"tracks_topic": TRACKS_TOPIC}, give_way=False)
    assert not feed_needed({"tracks_topic": ""}, give_way=False)
    assert feed_needed({"tracks_topic": ""}, give_way=True)
