"""Message conversions with numpy: PointCloud2 <-> structured arrays, odometry, transforms.

``array_to_pointcloud2`` takes any structured array (1-D unorganised or 2-D organised
(height, width)) whose fields are plain numbers; its dtype's offsets and itemsize become
the message's field offsets and point_step, so layouts such as ouster-ros' survive as is.
"""
from __future__ import annotations

import numpy as np
import math

from geometry_msgs.msg import Quaternion, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, PointCloud2, PointField

from coverage_nav.ros.grid_msgs import quaternion_to_yaw, yaw_to_quaternion

__all__ = ["array_to_pointcloud2", "pointcloud2_to_array", "make_odometry", "make_transform",
           "yaw_to_quaternion", "quaternion_to_yaw"]

_TO_ROS = {np.dtype("int8"): PointField.INT8, np.dtype("uint8"): PointField.UINT8,
           np.dtype("int16"): PointField.INT16, np.dtype("uint16"): PointField.UINT16,
           np.dtype("int32"): PointField.INT32, np.dtype("uint32"): PointField.UINT32,
           np.dtype("float32"): PointField.FLOAT32, np.dtype("float64"): PointField.FLOAT64}
_FROM_ROS = {v: k for k, v in _TO_ROS.items()}


def array_to_pointcloud2(arr: np.ndarray, stamp, frame_id: str) -> PointCloud2:
    """A PointCloud2 of structured ``arr`` (little-endian fields of the types above)."""
    if arr.dtype.names is None:
        raise ValueError("array_to_pointcloud2 needs a structured array")
    arr = np.ascontiguousarray(arr)
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = (arr.shape if arr.ndim == 2 else (1, arr.size))
    fields = []
    for name in arr.dtype.names:
        dt, offset = arr.dtype.fields[name][:2]
        fields.append(PointField(name=name, offset=offset, datatype=_TO_ROS[dt.newbyteorder("=")], count=1))
    msg.fields = fields
    msg.is_bigendian = False
    msg.point_step = arr.dtype.itemsize
    msg.row_step = msg.point_step * msg.width
    msg.is_dense = True      # no NaN: a beam without a return is the origin, as ouster-ros
    msg.data = arr.tobytes()
    return msg


def pointcloud2_to_array(msg: PointCloud2) -> np.ndarray:
    """The cloud as a structured array, (height, width) (so (1, N) when unorganised)."""
    dtype = np.dtype({"names": [f.name for f in msg.fields],
                      "formats": [_FROM_ROS[f.datatype].newbyteorder(">" if msg.is_bigendian else "<")
                                  for f in msg.fields],
                      "offsets": [f.offset for f in msg.fields], "itemsize": msg.point_step})
    buf = np.frombuffer(msg.data, dtype=np.uint8).reshape(msg.height, msg.row_step)
    return buf[:, :msg.width * msg.point_step].copy().view(dtype).reshape(msg.height, msg.width)


def make_odometry(stamp, frame_id: str, child: str, pose, twist=(0.0, 0.0)) -> Odometry:
    """nav_msgs/Odometry of a planar pose (x, y, yaw) and body twist (v, w)."""
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.child_frame_id = child
    msg.pose.pose.position.x, msg.pose.pose.position.y = float(pose[0]), float(pose[1])
    msg.pose.pose.orientation = yaw_to_quaternion(float(pose[2]))
    msg.twist.twist.linear.x = float(twist[0])
    msg.twist.twist.angular.z = float(twist[1])
    return msg


def make_transform(stamp, parent: str, child: str, x: float, y: float, yaw: float,
                   z: float = 0.0) -> TransformStamped:
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = \
        float(x), float(y), float(z)
    t.transform.rotation = yaw_to_quaternion(float(yaw))
    return t


GRAVITY = 9.80665   # m/s^2, what an accelerometer at rest reads along the vertical


def rpy_to_quaternion(roll: float, pitch: float, yaw: float) -> Quaternion:
    """geometry_msgs/Quaternion of R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return Quaternion(x=sr * cp * cy - cr * sp * sy, y=cr * sp * cy + sr * cp * sy,
                      z=cr * cp * sy - sr * sp * cy, w=cr * cp * cy + sr * sp * sy)


def make_imu(stamp, frame_id: str, roll: float, pitch: float, yaw: float, yaw_rate: float) -> Imu:
    """sensor_msgs/Imu of a base at rest on a tilted surface: its orientation, yaw rate and
    gravity in the body frame (what levels a cloud taken on a slope)."""
    msg = Imu()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.orientation = rpy_to_quaternion(roll, pitch, yaw)
    msg.angular_velocity.z = float(yaw_rate)
    # R^T (0, 0, g): the specific force of gravity seen from the tilted body.
    msg.linear_acceleration.x = -GRAVITY * math.sin(pitch)
    msg.linear_acceleration.y = GRAVITY * math.cos(pitch) * math.sin(roll)
    msg.linear_acceleration.z = GRAVITY * math.cos(pitch) * math.cos(roll)
    return msg
