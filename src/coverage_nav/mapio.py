"""map_server's YAML + image format: load (as ROS map_server does) and save (as map_saver).

YAML fields: ``image``, ``resolution``, ``origin`` [x, y, yaw], ``negate``,
``occupied_thresh``, ``free_thresh``, ``mode`` (trinary | scale | raw).
Pixel to occupancy, per map_server's image_loader:
  p = (255 - v) / 255 (v with ``negate`` applied first);
  p > occupied_thresh -> 100; p < free_thresh -> 0;
  otherwise -1 in trinary mode (or a transparent pixel), 99 * ratio in scale mode;
  raw mode stores v itself (so 255 reads back as -1).
"""
from __future__ import annotations

import math
import os

import cv2
import numpy as np
import yaml

from coverage_nav.gridmap import GridMap

MODES = ("trinary", "scale", "raw")


class MapFormatError(ValueError):
    """A map YAML or image that cannot be read; the message names the file and field."""


def _field(doc: dict, path: str, name: str, kind, default=None, required=True):
    if name not in doc:
        if required:
            raise MapFormatError(f"{path}: missing field '{name}'")
        return default
    value = doc[name]
    try:
        if kind is bool:
            if isinstance(value, str):
                raise TypeError
            return bool(int(value))
        if kind is float:
            out = float(value)
            if not math.isfinite(out):
                raise ValueError
            return out
        return kind(value)
    except (TypeError, ValueError):
        raise MapFormatError(f"{path}: field '{name}' must be {kind.__name__}, got {value!r}") from None


def read_yaml(path: str):
    """The YAML document in ``path``; MapFormatError, in one line, for a file that is not
    YAML text (the map's image given for its YAML, say). OSError passes through."""
    try:
        with open(path, encoding="utf-8") as f:
            return yaml.safe_load(f)
    except UnicodeDecodeError:
        raise MapFormatError(f"{path}: not a text file; expected a map YAML "
                             f"(give the .yaml, not its image)") from None
    except yaml.YAMLError as exc:
        raise MapFormatError(f"{path}: not valid YAML ({' '.join(str(exc).split())})") from None


def read_map_yaml(path: str) -> dict:
    """Parse and validate a map YAML; returns the fields with the image path made absolute."""
    if not os.path.isfile(path):
        raise MapFormatError(f"{path}: file not found")
    doc = read_yaml(path)
    if not isinstance(doc, dict):
        raise MapFormatError(f"{path}: expected a mapping of map_server fields")
    spec = {
        "image": _field(doc, path, "image", str),
        "resolution": _field(doc, path, "resolution", float),
        "negate": _field(doc, path, "negate", bool, False, required=False),
        "occupied_thresh": _field(doc, path, "occupied_thresh", float, 0.65, required=False),
        "free_thresh": _field(doc, path, "free_thresh", float, 0.196, required=False),
        "mode": str(doc.get("mode", "trinary")),
    }
    origin = doc.get("origin")
    if (not isinstance(origin, (list, tuple)) or len(origin) != 3
            or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in origin)):
        raise MapFormatError(f"{path}: field 'origin' must be [x, y, yaw] numbers, got {origin!r}")
    spec["origin"] = tuple(float(v) for v in origin)
    if spec["resolution"] <= 0:
        raise MapFormatError(f"{path}: field 'resolution' must be > 0, got {spec['resolution']}")
    if spec["mode"] not in MODES:
        raise MapFormatError(f"{path}: field 'mode' must be one of {MODES}, got {spec['mode']!r}")
    if not 0.0 <= spec["free_thresh"] <= spec["occupied_thresh"] <= 1.0:
        raise MapFormatError(f"{path}: fields 'free_thresh' <= 'occupied_thresh' must lie in [0, 1]")
    image = spec["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(path)), image)
    spec["image"] = image
    return spec


def image_to_occupancy(img: np.ndarray, negate: bool, occupied_thresh: float,
                       free_thresh: float, mode: str) -> np.ndarray:
    """Image (rows top-down, grey or colour, optional alpha) to int8 occupancy rows bottom-up."""
    img = np.asarray(img)
    alpha = None
    if img.ndim == 3:
        if img.shape[2] in (2, 4):
            alpha = img[..., -1]
            img = img[..., :-1]
        grey = img.astype(np.float64).mean(axis=2)
    else:
        grey = img.astype(np.float64)
    if negate:
        grey = 255.0 - grey
    if mode == "raw":
        out = np.round(grey).astype(np.uint8).view(np.int8)
        return np.flipud(out).copy()
    occ = (255.0 - grey) / 255.0
    out = np.full(grey.shape, -1, dtype=np.int8)
    if mode == "scale":
        ratio = (occ - free_thresh) / max(occupied_thresh - free_thresh, 1e-12)
        out = (99.0 * ratio).astype(np.int8)
        if alpha is not None:
            out[alpha < 255] = -1
    out[occ > occupied_thresh] = 100
    out[occ < free_thresh] = 0
    return np.flipud(out).copy()


def load_map(path: str) -> GridMap:
    """Load a map_server YAML and its image into a GridMap (raises MapFormatError)."""
    spec = read_map_yaml(path)
    if not os.path.isfile(spec["image"]):
        raise MapFormatError(f"{path}: field 'image' names a missing file {spec['image']}")
    img = cv2.imread(spec["image"], cv2.IMREAD_UNCHANGED)
    if img is None or img.size == 0:
        raise MapFormatError(f"{path}: field 'image': cannot decode {spec['image']}")
    if img.ndim == 3:  # OpenCV reads BGR(A); the average does not care, alpha stays last
        pass
    if img.dtype != np.uint8:
        img = (img.astype(np.float64) / np.iinfo(img.dtype).max * 255.0).round().astype(np.uint8)
    data = image_to_occupancy(img, spec["negate"], spec["occupied_thresh"],
                              spec["free_thresh"], spec["mode"])
    meta = {k: spec[k] for k in ("negate", "occupied_thresh", "free_thresh", "mode")}
    meta["image"] = spec["image"]
    meta["yaml"] = os.path.abspath(path)
    return GridMap(data=data, resolution=spec["resolution"], origin=spec["origin"], meta=meta)


def save_map(grid: GridMap, basename: str, mode: str = "trinary",
             occupied_thresh: int = 65, free_thresh: int = 25) -> tuple:
    """Write ``basename.yaml`` + ``basename.pgm`` as map_saver does; returns both paths.

    trinary: free (0..free_thresh) -> 254, occupied (>= occupied_thresh) -> 0, else 205;
    the YAML thresholds make map_server read back -1 / 0 / 100 exactly.
    raw: the int8 values are written as bytes, so any grid reads back identically.
    """
    if mode not in ("trinary", "raw"):
        raise ValueError(f"save_map: mode must be 'trinary' or 'raw', got {mode!r}")
    data = np.asarray(grid.data, dtype=np.int8)
    if mode == "raw":
        img = data.view(np.uint8)
    else:
        img = np.full(data.shape, 205, dtype=np.uint8)
        img[(data >= 0) & (data <= free_thresh)] = 254
        img[data >= occupied_thresh] = 0
    img = np.flipud(img)
    os.makedirs(os.path.dirname(os.path.abspath(basename)), exist_ok=True)
    pgm = basename + ".pgm"
    yml = basename + ".yaml"
    if not cv2.imwrite(pgm, np.ascontiguousarray(img)):
        raise OSError(f"cannot write {pgm}")
    doc = {
        "image": os.path.basename(pgm),
        "resolution": float(grid.resolution),
        "origin": [float(v) for v in grid.origin],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "mode": mode,
    }
    with open(yml, "w", encoding="utf-8") as f:
        yaml.safe_dump(doc, f, default_flow_style=None, sort_keys=False)
    return yml, pgm
