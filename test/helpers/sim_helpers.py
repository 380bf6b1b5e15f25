"""Small synthetic worlds for the simulator tests, written as real files to a tmp folder."""
from __future__ import annotations

import os

import numpy as np
import yaml

from coverage_nav.gridmap import FREE, OCCUPIED, GridMap
from coverage_nav.mapio import save_map
from coverage_nav.robot_config import load_robot_config
from coverage_nav.sim.settings import load_sim_config
from coverage_nav.world import load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RES = 0.05


def write_world(folder, walls=(), size=(40.0, 40.0), origin=(-20.0, -20.0), **fields) -> str:
    """An open map with axis-aligned wall rectangles (x0, y0, x1, y1) in metres; ``fields``
    become world-file fields (start defaults to the origin, area to a 4 m square)."""
    w, h = int(round(size[0] / RES)), int(round(size[1] / RES))
    data = np.full((h, w), FREE, np.int8)
    for x0, y0, x1, y1 in walls:
        c0, c1 = (int(round((v - origin[0]) / RES)) for v in (x0, x1))
        r0, r1 = (int(round((v - origin[1]) / RES)) for v in (y0, y1))
        data[r0:r1, c0:c1] = OCCUPIED
    save_map(GridMap(data, RES, (*origin, 0.0)), os.path.join(str(folder), "m"))
    doc = {"map": "m.yaml", "robot": {"start": [0.0, 0.0, 0.0]},
           "area": [[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]]}
    doc.update(fields)
    path = os.path.join(str(folder), "t.world.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(doc, f)
    return path


def make_sim(folder, lidar=True, profile=None, seed=0, **world_fields):
    """A Simulator over ``write_world(folder, **world_fields)`` with the project configs;
    lidar noise keys (``range_noise_sigma`` ...) may be overridden through ``noise``."""
    from coverage_nav.sim.simulator import Simulator
    noise = world_fields.pop("noise", {})
    cfg = load_sim_config()
    for k, v in noise.items():
        setattr(cfg.lidar, k, v)
    robot = load_robot_config()
    world = load_world(write_world(folder, **world_fields), robot.footprint)
    return Simulator(world, robot, cfg, lidar_profile=profile, seed=seed, lidar=lidar)
