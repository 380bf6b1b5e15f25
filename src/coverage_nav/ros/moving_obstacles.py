"""The coordinator's moving-obstacle feed: the cloud_filter's flat obstacle cloud
(/points_2d: /points_obstacles flattened on a 5 cm grid, in base_link), moved into the
map frame by TF at the cloud's stamp, into ``perception.tracks.Tracker``.

``moving()`` gives the moving tracks (people and machines alike, a machine's radius larger),
predicted to now, for GiveWay: those whose motion held over time (``tracks.sustained_motion``),
not merely those with a Kalman velocity (a static box's centroid wanders as the robot drives
past it and other faces come into view). No cloud for more than
``stale_after`` s: a throttled warning and no tracks (move_base already stops on a stale
scan; a made-up threat would only make the robot dodge nothing).

Each cloud's moving tracks also go out on ``tracks_topic`` (``ros/people_tracks.py``, the
costmaps' people layer; "" for none). The feed runs when GiveWay or that topic needs it
(``feed_needed``): the tracker costs ~5 ms a cloud.
"""
from __future__ import annotations

import math
import threading
from dataclasses import fields
from types import SimpleNamespace

import numpy as np
import rospy
import tf2_ros
from sensor_msgs.msg import PointCloud2

from coverage_nav.perception.tracks import Tracker, TrackerConfig
from coverage_nav.ros.conversions import pointcloud2_to_array
from coverage_nav.ros.grid_msgs import quaternion_to_yaw
from coverage_nav.ros.people_tracks import TrackPublisher

CLOUD_TOPIC = "/points_2d"      # flat obstacle points in base_link (cloud_filter)
STALE_AFTER = 0.5               # s (sim), older clouds: no tracks
MAX_RANGE = 15.0                # m, farther points are left out (no threat within the horizon; saves CPU)
FEED_DEFAULTS = {"topic": CLOUD_TOPIC, "stale_after": STALE_AFTER, "max_range": MAX_RANGE,
                 "tracks_topic": ""}     # people/tracks feeds the people layer: off by default


class MovingObstacleFeed:
    def __init__(self, tf_buffer, map_frame: str = "map", topic: str = CLOUD_TOPIC,
                 stale_after: float = STALE_AFTER, max_range: float = MAX_RANGE,
                 config: TrackerConfig | None = None, tracks_topic: str = ""):
        self.tf, self.map_frame = tf_buffer, map_frame
        self.stale_after, self.max_range = stale_after, max_range
        self.tracker = Tracker(config or TrackerConfig())
        self.lock = threading.Lock()
        self.received = None            # sim time of the last cloud fed
        self.tracks_out = TrackPublisher(tracks_topic) if tracks_topic else None
        self.sub = rospy.Subscriber(topic, PointCloud2, self._on_cloud, queue_size=1, buff_size=2 ** 22)

    def set_map(self, grid) -> None:
        with self.lock:
            self.tracker.set_map(grid)

    def _on_cloud(self, msg: PointCloud2) -> None:
        try:
            t = self.tf.lookup_transform(self.map_frame, msg.header.frame_id, msg.header.stamp,
                                         rospy.Duration(0.1))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        pts = cloud_xy(msg)
        pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= self.max_range]
        tr = t.transform
        yaw = quaternion_to_yaw(tr.rotation)
        c, s = math.cos(yaw), math.sin(yaw)
        world = pts @ np.array([[c, s], [-s, c]]) + (tr.translation.x, tr.translation.y)
        stamp = msg.header.stamp.to_sec()
        with self.lock:
            if self.tracker.stamp is not None and stamp <= self.tracker.stamp:
                return                   # a cloud out of order, or the clock jumped back
            self.tracker.update(world, stamp)
            self.received = stamp
            moving = self.tracker.moving() if self.tracks_out is not None else []
        if self.tracks_out is not None:
            self.tracks_out.publish(moving, msg.header.stamp, self.map_frame)

    def moving(self) -> list:
        """Moving tracks (id, position, velocity, radius; position predicted to now)."""
        now = rospy.get_time()
        with self.lock:
            if self.received is None or now - self.received > self.stale_after:
                rospy.logwarn_throttle(10.0, "coordinator: no obstacle cloud for %.1f s: no moving-obstacle "
                                       "tracks" % (now - (self.received or 0.0)))
                return []
            dt = max(0.0, now - self.tracker.stamp)
            return [SimpleNamespace(id=t.id, position=t.position + t.velocity * dt, velocity=t.velocity,
                                    radius=t.radius, direction=t.direction.copy(), peak_speed=t.peak_speed)
                    for t in self.tracker.moving()]

    def close(self) -> None:
        self.sub.unregister()
        if self.tracks_out is not None:
            self.tracks_out.close()


def feed_needed(doc: dict | None, give_way: bool) -> bool:
    """Whether the tracker must run: for GiveWay, or to publish the tracks (``tracks_topic``)."""
    return give_way or bool(dict(doc or {}).get("tracks_topic", FEED_DEFAULTS["tracks_topic"]))


def feed_from_dict(tf_buffer, map_frame: str, doc: dict | None) -> MovingObstacleFeed:
    """A feed from a parameter dict: ``topic``, ``stale_after``, ``max_range``,
    ``tracks_topic`` and any ``TrackerConfig`` field; unknown keys are refused by name."""
    doc = dict(doc or {})
    own = {k: doc.pop(k, v) for k, v in FEED_DEFAULTS.items()}
    names = {f.name for f in fields(TrackerConfig)}
    unknown = sorted(set(doc) - names)
    if unknown:
        raise ValueError(f"moving_obstacles: unknown parameter(s) {unknown}")
    return MovingObstacleFeed(tf_buffer, map_frame, config=TrackerConfig(**doc), **own)


def cloud_xy(msg: PointCloud2) -> np.ndarray:
    """(N, 2) x, y of a PointCloud2's finite points."""
    if msg.width * msg.height == 0:
        return np.zeros((0, 2))
    arr = pointcloud2_to_array(msg).reshape(-1)
    xy = np.c_[arr["x"].astype(float), arr["y"].astype(float)]
    return xy[np.isfinite(xy).all(axis=1)]
