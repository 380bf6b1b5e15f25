"""A ROS user's own move_base configuration on the simulator (``bench_navigation --nav-params``):
each file loaded by `rosparam load FILE NS`, exactly as the robot's move_base.launch loads it;
move_base's start-up verdict on it (its warnings: deprecated and ignored names; or its refusal)
from `move_base --print-params`; and the move_base command that runs it on the simulator,
its observation topics remapped onto the simulator's and the frames it names that the
simulator lacks published as base_link (coverage_nav.nav_params has the reasoning).
"""
from __future__ import annotations

import os
import re
import subprocess
from dataclasses import dataclass, field

from coverage_nav.nav_params import (NavParamsError, body_outside, footprint_points, missing_frames,
                                     observation_sources, sensor_remaps)
from coverage_nav.paths import package_root

# What the simulator and the cloud filter publish, in base_link (virtual walls included).
SIMULATED_TOPICS = {"LaserScan": "/scan_bounded", "PointCloud2": "/points_2d_bounded"}
SIMULATED_FRAMES = ("map", "odom", "base_link", "os_sensor")
_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_LEVELS = ("[ WARN]", "[ERROR]", "[FATAL]")


@dataclass
class StartUp:
    """move_base's verdict on the loaded parameters."""
    refused: bool
    messages: list                 # its warnings / errors, without stamps and colours
    values: dict = field(default_factory=dict)   # --print-params: name -> effective value


@dataclass
class UserMoveBase:
    """What the simulator supplies for the files: remaps, frames to publish, sources left out."""
    remaps: list
    frames: list
    unserved: list

    def command(self) -> list:
        return ["rosrun", "coverage_nav", "move_base", "__name:=move_base", *self.remaps]

    def describe(self) -> list:
        lines = [f"remapped for the simulator: {r}" for r in self.remaps]
        if self.frames:
            lines.append(f"frames the simulator lacks, published as base_link: {', '.join(self.frames)}")
        lines += [f"{s.params}: no simulated {s.data_type} topic; {s.topic} stays unserved" for s in self.unserved]
        return lines


def load_robot(env) -> None:
    """config/robot.yaml onto /robot (launch/robot.launch's): limits and the footprint where the files give none."""
    _rosparam_load(env, os.path.join(package_root(), "config", "robot.yaml"), "/robot")


def load_files(env, specs, root: str = "/") -> None:
    """`rosparam load FILE NS` for each (NS, FILE) in order, NS below ``root``."""
    for ns, path in specs:
        _rosparam_load(env, path, root.rstrip("/") + "/" + ns.strip("/"))


def _rosparam_load(env, path: str, ns: str) -> None:
    out = subprocess.run(["rosparam", "load", path, ns], env=env, capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        why = (out.stderr.strip().splitlines() or ["failed"])[-1]
        raise NavParamsError(f"rosparam load {path} {ns}: {why}")


def start_up(env, namespace: str = "/") -> StartUp:
    """move_base --print-params in ``namespace``: what it says of the parameters there."""
    out = subprocess.run(["rosrun", "coverage_nav", "move_base", "--print-params"],
                         env=dict(env, ROS_NAMESPACE=namespace), capture_output=True, text=True, timeout=60)
    text = _ANSI.sub("", out.stdout + "\n" + out.stderr)
    messages = [_message(line) for line in text.splitlines() if line.startswith(_LEVELS)]
    values = dict(line.split(": ", 1) for line in _ANSI.sub("", out.stdout).splitlines()
                  if ": " in line and not line.startswith(("[", " ")))
    return StartUp(out.returncode != 0, messages, values)


def footprint_notes(values: dict, body) -> list:
    """A line per costmap whose footprint (the files', or /robot's where they give none) the
    simulated robot's ``body`` reaches past: its contacts are then the files' doing."""
    notes = []
    for costmap in ("global_costmap", "local_costmap"):
        past = body_outside(footprint_points(values.get(f"{costmap}/footprint", "")), body)
        if past:
            sides = ", ".join(f"{side} {m:.2f} m" for side, m in past.items())
            notes.append(f"{costmap}/footprint is smaller than the simulated robot ({sides} past it): "
                         "expect contacts")
    return notes


def _message(line: str) -> str:
    """"[ WARN] [1797.1, 0.0]: text" -> "WARN: text"."""
    level, _, rest = line.partition("]")
    return f"{level.strip('[ ')}: {rest.split(']: ', 1)[-1].strip()}"


def for_simulator(move_base: dict, namespace: str = "/") -> UserMoveBase:
    """The remaps and frames that let ``move_base`` (its parameter tree) run on the simulator."""
    sources = observation_sources(move_base)
    remaps, unserved = sensor_remaps(sources, SIMULATED_TOPICS, namespace)
    return UserMoveBase(remaps, missing_frames(move_base, sources, SIMULATED_FRAMES), unserved)


def publish_frames(frames, parent: str = "base_link"):
    """Identity static transforms parent -> each frame (the simulator's scan and body are in
    base_link: a sensor or robot frame of the files' at base_link reads them unchanged).
    Returns the broadcaster: it must live as long as the stack."""
    import rospy
    import tf2_ros
    from coverage_nav.ros.conversions import make_transform
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    if frames:
        broadcaster.sendTransform([make_transform(rospy.Time(0), parent, f, 0.0, 0.0, 0.0) for f in frames])
    return broadcaster
