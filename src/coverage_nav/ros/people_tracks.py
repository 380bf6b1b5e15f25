"""people/tracks: the moving tracks of the coordinator's tracker (``ros/moving_obstacles.py``)
as coverage_nav/TrackArray, one array per obstacle cloud at that cloud's stamp, in the
tracker's frame (map), for the costmaps' people layer (``coverage_nav::PeopleLayer``).

Only the tracks the tracker calls moving (``Tracker.moving()``: motion sustained over time)
are sent; an empty array says that nothing moves, so the layer clears at once rather than
after its ``stale_after``. A track with a non-finite field or a negative radius is left out
with a throttled warning naming the field (the layer would refuse it too).
"""
from __future__ import annotations

import math

import rospy
from geometry_msgs.msg import Point, Vector3

from coverage_nav.msg import Track, TrackArray

TRACKS_TOPIC = "people/tracks"  # relative: resolved in the publisher's namespace, as move_base's


def bad_field(track) -> str:
    """Why ``track`` (``perception.tracks.Track``) cannot be sent: "" when it can, else the
    message's field at fault ("velocity.x is nan", "radius is negative (-0.2)")."""
    (x, y), (vx, vy) = track.position, track.velocity
    for name, value in (("position.x", x), ("position.y", y), ("velocity.x", vx), ("velocity.y", vy),
                        ("radius", track.radius)):
        if not math.isfinite(value):
            return f"{name} is {value}"
    if track.radius < 0.0:
        return f"radius is negative ({track.radius:g})"
    return ""


def track_array(tracks, stamp: rospy.Time, frame: str):
    """(TrackArray of the good ``tracks`` at ``stamp`` in ``frame``, ["track ID: why", ...]
    for those left out)."""
    msg = TrackArray()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    refused = []
    for t in tracks:
        why = bad_field(t)
        if why:
            refused.append(f"track {t.id}: {why}")
            continue
        (x, y), (vx, vy) = t.position, t.velocity
        msg.tracks.append(Track(id=int(t.id), position=Point(x=float(x), y=float(y)),
                                velocity=Vector3(x=float(vx), y=float(vy)), radius=float(t.radius)))
    return msg, refused


class TrackPublisher:
    """Publishes each cloud's moving tracks on ``topic``."""

    def __init__(self, topic: str = TRACKS_TOPIC):
        self.pub = rospy.Publisher(topic, TrackArray, queue_size=2)

    def publish(self, tracks, stamp: rospy.Time, frame: str) -> None:
        msg, refused = track_array(tracks, stamp, frame)
        if refused:
            rospy.logwarn_throttle(10.0, "coordinator: %s: %d of %d tracks left out: %s" % (
                self.pub.resolved_name, len(refused), len(tracks), "; ".join(refused)))
        self.pub.publish(msg)

    def close(self) -> None:
        self.pub.unregister()
