"""nav_msgs/OccupancyGrid <-> GridMap conversion (the only place that knows both)."""
from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import Pose, Quaternion
from nav_msgs.msg import MapMetaData, OccupancyGrid

from coverage_nav.gridmap import GridMap


def yaw_to_quaternion(yaw: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def quaternion_to_yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def map_metadata(grid: GridMap, stamp=None) -> MapMetaData:
    meta = MapMetaData()
    if stamp is not None:
        meta.map_load_time = stamp
    meta.resolution = float(grid.resolution)
    meta.width, meta.height = grid.width, grid.height
    meta.origin = Pose()
    meta.origin.position.x, meta.origin.position.y = grid.origin[0], grid.origin[1]
    meta.origin.orientation = yaw_to_quaternion(grid.origin[2])
    return meta


def gridmap_to_msg(grid: GridMap, stamp=None, frame_id: str | None = None) -> OccupancyGrid:
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id or grid.frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.info = map_metadata(grid, stamp)
    msg.data = np.ascontiguousarray(grid.data, dtype=np.int8).ravel().tolist()
    return msg


def msg_to_gridmap(msg: OccupancyGrid) -> GridMap:
    """Raises ValueError when the message's data does not match its declared size."""
    w, h = int(msg.info.width), int(msg.info.height)
    data = np.asarray(msg.data, dtype=np.int8)
    if w <= 0 or h <= 0 or data.size != w * h:
        raise ValueError(f"OccupancyGrid: {data.size} cells for a {w} x {h} grid")
    o = msg.info.origin
    return GridMap(data=data.reshape(h, w), resolution=float(msg.info.resolution),
                   origin=(o.position.x, o.position.y, quaternion_to_yaw(o.orientation)),
                   frame_id=msg.header.frame_id or "map")
