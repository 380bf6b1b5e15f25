"""The robot and its lidar (docs/architecture.md §4), loaded and checked from ``config/robot.yaml``."""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from coverage_nav.config_fields import FieldReader
from coverage_nav.geometry import PolygonError, validate_polygon
from coverage_nav.paths import config_path

DEFAULT_PATH = config_path("robot.yaml")


class RobotConfigError(ValueError):
    """A robot config that cannot be used; the message names the file and the field."""


@dataclass
class LidarConfig:
    """Ouster OS0-like lidar. ``channels`` x ``columns`` come from the chosen profile."""

    channels: int = 32
    columns: int = 512
    profiles: tuple = ("32x512", "64x1024", "128x2048")
    frame_id: str = "os_sensor"
    mount: tuple = (0.0, 0.0, 0.5)        # m, os_sensor origin in base_link
    rate: float = 10.0                    # Hz
    min_range: float = 0.3                # m
    max_range: float = 35.0               # m
    vertical_fov: tuple = (-45.0, 45.0)   # deg, lowest and highest elevation

    @property
    def profile(self) -> str:
        return f"{self.channels}x{self.columns}"

    def with_profile(self, profile: str) -> "LidarConfig":
        """A copy with another ``CHANNELSxCOLUMNS`` profile (must be one of ``profiles``)."""
        if profile not in self.profiles:
            raise RobotConfigError(f"lidar profile {profile!r} is not one of {', '.join(self.profiles)}")
        ch, col = parse_profile(profile)
        return LidarConfig(**{**self.__dict__, "channels": ch, "columns": col})


@dataclass
class RobotConfig:
    footprint: np.ndarray = field(default_factory=lambda: np.array(
        [[0.40, 0.42], [-0.40, 0.42], [-0.40, -0.42], [0.40, -0.42]]))
    body_height: float = 0.37
    max_vel_x: float = 1.0
    max_vel_theta: float = 1.0
    acc_lim_x: float = 1.0
    acc_lim_theta: float = 2.0
    coverage_radius: float = 0.58
    max_climb_deg: float = 20.0          # steepest grade the tracks climb
    full_speed_grade_deg: float = 6.0    # steeper grades limit the speed (motor power)
    tip_over_pitch_deg: float = 30.0     # the base tips over past these
    tip_over_roll_deg: float = 25.0
    lidar: LidarConfig = field(default_factory=LidarConfig)

    @property
    def body_box(self) -> tuple:
        """(xmin, xmax, ymin, ymax, zmin, zmax) of the body in base_link (footprint bounds)."""
        fp = self.footprint
        return (fp[:, 0].min(), fp[:, 0].max(), fp[:, 1].min(), fp[:, 1].max(), 0.0, self.body_height)

    @property
    def circumradius(self) -> float:
        """m, base_link to the farthest footprint vertex (a turn in place sweeps this circle)."""
        return float(np.hypot(self.footprint[:, 0], self.footprint[:, 1]).max())

    @property
    def half_length(self) -> float:
        """m, the footprint's largest reach from base_link along x."""
        return float(np.abs(self.footprint[:, 0]).max())

    @property
    def half_width(self) -> float:
        """m, the footprint's largest reach from base_link along y: driving along a wall, the
        body keeps off it while base_link is this far from it."""
        return float(np.abs(self.footprint[:, 1]).max())


def parse_profile(profile: str) -> tuple:
    try:
        ch, col = (int(v) for v in str(profile).lower().split("x"))
    except ValueError:
        raise RobotConfigError(f"lidar profile must read CHANNELSxCOLUMNS, got {profile!r}") from None
    if ch < 2 or col < 4:
        raise RobotConfigError(f"lidar profile {profile!r} is too small")
    return ch, col


def _lidar(r: FieldReader, doc) -> LidarConfig:
    d = LidarConfig()
    get = lambda key, default: r.get(doc, key, f"lidar.{key}", default, required=False)  # noqa: E731
    profiles = get("profiles", list(d.profiles))
    if not isinstance(profiles, list) or not profiles:
        r.fail("lidar.profiles", f"must be a list of CHANNELSxCOLUMNS, got {profiles!r}")
    for i, p in enumerate(profiles):
        try:
            parse_profile(p)
        except RobotConfigError as exc:
            r.fail(f"lidar.profiles[{i}]", str(exc))
    profile = r.string(get("profile", d.profile), "lidar.profile", [str(p) for p in profiles])
    ch, col = parse_profile(profile)
    fov = r.numbers(get("vertical_fov", list(d.vertical_fov)), "lidar.vertical_fov", 2)
    if not -90.0 < fov[0] < fov[1] < 90.0:
        r.fail("lidar.vertical_fov", f"must be [low, high] with -90 < low < high < 90, got {fov}")
    out = LidarConfig(
        channels=ch, columns=col, profiles=tuple(str(p) for p in profiles),
        frame_id=r.string(get("frame_id", d.frame_id), "lidar.frame_id"),
        mount=tuple(r.numbers(get("mount", list(d.mount)), "lidar.mount", 3)),
        rate=r.number(get("rate", d.rate), "lidar.rate", 0.0, lo_open=True),
        min_range=r.number(get("min_range", d.min_range), "lidar.min_range", 0.0),
        max_range=r.number(get("max_range", d.max_range), "lidar.max_range", 0.0, lo_open=True),
        vertical_fov=tuple(fov))
    if out.min_range >= out.max_range:
        r.fail("lidar.min_range", f"must be < max_range ({out.max_range}), got {out.min_range}")
    return out


def load_robot_config(path: str | None = None) -> RobotConfig:
    """Read ``config/robot.yaml`` (or ``path``); raises RobotConfigError naming the field."""
    path = os.path.normpath(path or DEFAULT_PATH)
    r = FieldReader(path, RobotConfigError)
    return _robot_from_doc(r, r.load())


def robot_config_from_dict(doc, source: str = "/robot") -> RobotConfig:
    """The robot description as a mapping (the parameter server's /robot, which launch/robot.launch
    loads from config/robot.yaml); errors name ``source`` and the field."""
    r = FieldReader(source, RobotConfigError)
    if not isinstance(doc, dict):
        raise RobotConfigError(f"{source}: expected a mapping (load config/robot.yaml: launch/robot.launch)")
    return _robot_from_doc(r, doc)


def _robot_from_doc(r: FieldReader, doc: dict) -> RobotConfig:
    d = RobotConfig()
    get = lambda key, default: r.get(doc, key, key, default, required=False)  # noqa: E731
    fp = r.points(get("footprint", d.footprint.tolist()), "footprint", 3)
    try:
        fp = validate_polygon(fp, "footprint")
    except PolygonError as exc:
        r.fail("footprint", str(exc))
    positive = {k: r.number(get(k, getattr(d, k)), k, 0.0, lo_open=True)
                for k in ("body_height", "max_vel_x", "max_vel_theta", "acc_lim_x",
                          "acc_lim_theta", "coverage_radius")}
    angles = {k: r.number(get(k, getattr(d, k)), k, 0.0, 90.0, lo_open=True)
              for k in ("max_climb_deg", "full_speed_grade_deg", "tip_over_pitch_deg", "tip_over_roll_deg")}
    lidar_doc = get("lidar", {})
    if not isinstance(lidar_doc, dict):
        r.fail("lidar", "must be a mapping")
    cfg = RobotConfig(footprint=np.asarray(fp, dtype=float), lidar=_lidar(r, lidar_doc), **positive, **angles)
    if cfg.full_speed_grade_deg > cfg.max_climb_deg:
        r.fail("full_speed_grade_deg", f"must be <= max_climb_deg ({cfg.max_climb_deg}), "
                                       f"got {cfg.full_speed_grade_deg}")
    if cfg.lidar.mount[2] <= cfg.body_height:
        r.fail("lidar.mount", f"z must be above body_height ({cfg.body_height}), got {cfg.lidar.mount[2]}")
    return cfg
