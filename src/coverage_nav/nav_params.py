"""A ROS user's own move_base configuration (``bench_navigation --nav-params NS=FILE``), ROS-free:
the NS=FILE arguments checked before any roscore starts (one line naming what is wrong), and,
from the parameter tree those files gave move_base, what the simulator must supply for them:
the observation topics to remap onto the simulator's scan or cloud, and the frames the files
name (robot_base_frame, sensor_frame) that the simulator's TF tree lacks.

The files themselves are loaded by `rosparam load FILE NS` (ros/user_nav_params.py), exactly
as a robot's move_base.launch loads them; this module only reads what came of it.
"""
from __future__ import annotations

import argparse
import os
import re
from dataclasses import dataclass

import yaml

# A ROS graph name: '/'-separated parts of letters, digits and '_', each starting with a letter.
_GRAPH_NAME = re.compile(r"^/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*/?$")
OBSTACLE_LAYERS = ("costmap_2d::ObstacleLayer", "costmap_2d::VoxelLayer")
COSTMAPS = ("global_costmap", "local_costmap")


class NavParamsError(ValueError):
    """A --nav-params argument that cannot be loaded; the message names it."""


class _RosparamLoader(yaml.SafeLoader):
    """YAML as rosparam reads it: its !degrees / !radians tags are numbers, not errors."""


for _tag in ("!degrees", "!radians"):
    _RosparamLoader.add_constructor(_tag, lambda loader, node: loader.construct_scalar(node))


def parse_nav_params(text: str) -> tuple:
    """``NS=FILE`` -> (NS, absolute FILE), the file read as rosparam would (every YAML
    document a mapping); NavParamsError naming the argument otherwise."""
    ns, sep, path = text.partition("=")
    if not sep:
        raise NavParamsError(f"{text!r}: expected NS=FILE (e.g. move_base=planner.yaml)")
    if not _GRAPH_NAME.match(ns):
        raise NavParamsError(f"{text!r}: namespace {ns!r} is not a ROS name (e.g. move_base/local_costmap)")
    if not os.path.isfile(path):
        raise NavParamsError(f"{text!r}: {path}: no such file")
    try:
        with open(path, encoding="utf-8") as f:
            docs = list(yaml.load_all(f, Loader=_RosparamLoader))
    except (OSError, UnicodeDecodeError) as exc:
        raise NavParamsError(f"{text!r}: {path}: cannot be read ({exc})") from None
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        line = f" at line {where.line + 1}" if where else ""
        raise NavParamsError(f"{text!r}: {path}: not YAML{line} ({getattr(exc, 'problem', exc)})") from None
    for doc in docs:
        if not isinstance(doc, dict):
            raise NavParamsError(f"{text!r}: {path}: the top level must be a mapping of parameter names, "
                                 f"not {type(doc).__name__}")
        bad = _non_string_key(doc)
        if bad:
            raise NavParamsError(f"{text!r}: {path}: {bad}: parameter names must be strings (rosparam refuses it)")
    return ns, os.path.abspath(path)


def _non_string_key(tree: dict, where: str = ""):
    """The first "ns/key" whose key is not a string (YAML's 1: or true:), else None."""
    for key, value in tree.items():
        name = f"{where}/{key}" if where else str(key)
        if not isinstance(key, str):
            return name
        if isinstance(value, dict):
            found = _non_string_key(value, name)
            if found:
                return found
    return None


def nav_params_arg(text: str) -> tuple:
    """argparse type of --nav-params: parse_nav_params, its error as argparse's one line."""
    try:
        return parse_nav_params(text)
    except NavParamsError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


@dataclass(frozen=True)
class Source:
    """One observation source of an obstacle layer, where its parameters live."""
    params: str          # e.g. local_costmap/obstacles_laser/laser (below move_base)
    topic: str
    data_type: str
    sensor_frame: str


def _layers(costmap: dict) -> list:
    """(layer namespace, layer params) of the obstacle layers; the costmap itself for a
    pre-Hydro (plugin-less) costmap, whose observation sources sit at its own level."""
    plugins = costmap.get("plugins")
    if plugins is None:
        return [("", costmap)] if "observation_sources" in costmap else []
    return [(p["name"], costmap.get(p["name"], {})) for p in plugins
            if isinstance(p, dict) and p.get("type") in OBSTACLE_LAYERS]


def observation_sources(move_base: dict) -> list:
    """Every observation source of both costmaps (costmap_2d's defaults: the topic is the
    source's name, the data type PointCloud, no sensor_frame)."""
    out = []
    for cm_name in COSTMAPS:
        costmap = move_base.get(cm_name, {})
        for layer, params in _layers(costmap):
            for name in str(params.get("observation_sources", "")).split():
                src = params.get(name, {})
                where = "/".join(p for p in (cm_name, layer, name) if p)
                out.append(Source(where, str(src.get("topic", name)), str(src.get("data_type", "PointCloud")),
                                  str(src.get("sensor_frame", ""))))
    return out


def resolve(topic: str, namespace: str = "/") -> str:
    """A topic as move_base's global node handle resolves it in ``namespace``."""
    return topic if topic.startswith("/") else namespace.rstrip("/") + "/" + topic


def sensor_remaps(sources, simulated: dict, namespace: str = "/") -> tuple:
    """(remap arguments "from:=to" for move_base, sources no simulated topic serves):
    each source's topic onto the simulator's topic of its data type."""
    remaps, unserved = {}, []
    for src in sources:
        target = simulated.get(src.data_type)
        if target is None:
            unserved.append(src)
        elif resolve(src.topic, namespace) != target:
            remaps[resolve(src.topic, namespace)] = target
    return [f"{a}:={b}" for a, b in sorted(remaps.items())], unserved


def missing_frames(move_base: dict, sources, known_frames) -> list:
    """The robot and sensor frames the files name that the simulator does not publish,
    each once (costmap_2d's default robot frame: base_link)."""
    named = [move_base.get(cm, {}).get("robot_base_frame", "base_link") for cm in COSTMAPS]
    named += [s.sensor_frame for s in sources if s.sensor_frame]
    return sorted({f.lstrip("/") for f in named} - set(known_frames))


_POINT = re.compile(r"\[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\]")


def footprint_points(text: str) -> list:
    """move_base --print-params' footprint ("[x, y] [x, y] ...") as [(x, y), ...]."""
    return [(float(x), float(y)) for x, y in _POINT.findall(text)]


def body_outside(footprint, body, tolerance: float = 0.01) -> dict:
    """How far (m) the simulated robot's ``body`` reaches past the files' ``footprint`` on
    each side ("front", "back", "left", "right"), sides within ``tolerance`` left out: a
    footprint smaller than the body the simulator drives means planned paths that touch."""
    def extent(points):
        xs, ys = [p[0] for p in points], [p[1] for p in points]
        return {"front": max(xs), "back": -min(xs), "left": max(ys), "right": -min(ys)}
    have, need = extent(footprint), extent(body)
    return {side: round(need[side] - have[side], 3) for side in have if need[side] - have[side] > tolerance}
