"""HouseExpo floor plans (Li et al., "HouseExpo: A Large-scale 2D Indoor Layout Dataset
for Learning-based Algorithms on Mobile Robots", IROS 2020) as GridMaps.

A layout is a JSON object:

    {"id": "0a1b...", "room_num": 3,
     "bbox": {"min": [x, y], "max": [x, y]},          # metres
     "verts": [[x, y], ...],                           # free-space outline, metres
     "room_category": {"kitchen": [[x0, y0, x1, y1], ...], ...}}

The outline is one polygon; interior walls are thin slits in it. It is rendered as the
dataset's own viewer does: 100 px per metre, a 25 px pad on every side, the outline
filled as free space on an obstacle background. Pixel (col, row) = (x - xmin, y - ymin)
* 100 + pad, so the grid's row 0 is the lowest y (ROS convention) and its origin puts
the JSON's metres in the map frame.

Layouts come from a folder of ``*.json`` files or from the dataset's ``json.tar.gz``.
"""
from __future__ import annotations

import json
import os
import tarfile

import cv2
import numpy as np

from coverage_nav.gridmap import FREE, OCCUPIED, GridMap

PIXELS_PER_METRE = 100      # HouseExpo's meter2pixel
BORDER_PAD = 25             # px of obstacle around the bounding box


class LayoutError(ValueError):
    """A layout JSON that is missing, unreadable or malformed (the message names it)."""


def _point(value, what):
    try:
        x, y = (float(v) for v in value)
    except (TypeError, ValueError):
        raise LayoutError(f"{what} must be [x, y] numbers, got {value!r}") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise LayoutError(f"{what} must be finite, got {value!r}")
    return x, y


def validate_layout(doc, name="layout") -> dict:
    """Check the fields the renderer needs; returns the layout or raises LayoutError."""
    if not isinstance(doc, dict):
        raise LayoutError(f"{name}: a layout must be a JSON object")
    for key in ("id", "bbox", "verts"):
        if key not in doc:
            raise LayoutError(f"{name}: missing field {key!r}")
    bbox = doc["bbox"]
    if not isinstance(bbox, dict) or "min" not in bbox or "max" not in bbox:
        raise LayoutError(f"{name}: bbox must be {{'min': [x, y], 'max': [x, y]}}")
    lo, hi = _point(bbox["min"], f"{name}: bbox.min"), _point(bbox["max"], f"{name}: bbox.max")
    if not (hi[0] > lo[0] and hi[1] > lo[1]):
        raise LayoutError(f"{name}: bbox.max must exceed bbox.min, got {lo} .. {hi}")
    verts = doc["verts"]
    if not isinstance(verts, list) or len(verts) < 3:
        raise LayoutError(f"{name}: verts must list at least 3 points")
    for i, v in enumerate(verts):
        _point(v, f"{name}: verts[{i}]")
    return doc


def render(layout: dict, pixels_per_metre: int = PIXELS_PER_METRE,
           pad: int = BORDER_PAD) -> GridMap:
    """The layout as a GridMap: outline free (0) on obstacle (100), ``pad`` px border."""
    doc = validate_layout(layout, str(layout.get("id", "layout")) if isinstance(layout, dict) else "layout")
    lo = np.array(doc["bbox"]["min"], float)
    hi = np.array(doc["bbox"]["max"], float)
    width, height = (np.rint((hi - lo) * pixels_per_metre).astype(int) + 2 * pad)
    img = np.full((height, width), OCCUPIED, np.int8)
    px = np.rint((np.asarray(doc["verts"], float) - lo) * pixels_per_metre).astype(np.int32) + pad
    cv2.fillPoly(img, [px.reshape(-1, 1, 2)], FREE)
    res = 1.0 / pixels_per_metre
    origin = (lo[0] - pad * res, lo[1] - pad * res, 0.0)
    meta = {"id": str(doc["id"]), "room_num": doc.get("room_num"),
            "room_category": doc.get("room_category", {})}
    return GridMap(img, res, origin, meta=meta)


def parse_layout(text, name: str) -> dict:
    try:
        doc = json.loads(text)
    except (ValueError, UnicodeDecodeError) as exc:
        raise LayoutError(f"{name}: not valid JSON ({exc})") from None
    return validate_layout(doc, name)


class HouseExpoDataset:
    """Layouts of a folder of ``<id>.json`` files or of a ``json.tar.gz`` archive.

    ``ids()`` lists the map ids (file stems, sorted); ``layout(map_id)`` reads one and
    raises LayoutError for a corrupt or missing file. The archive is read once per
    process (gzip has no random access) and its JSON texts kept in memory.
    """

    def __init__(self, path: str, limit: int | None = None):
        if not os.path.exists(path):
            raise LayoutError(f"houseexpo: {path} does not exist")
        self.path = path
        self.is_archive = os.path.isfile(path)
        self._texts = None
        names = self._archive_texts().keys() if self.is_archive else self._folder_ids()
        self._ids = sorted(names)[:limit] if limit else sorted(names)

    def __getstate__(self):
        # workers re-read the archive themselves rather than receive it pickled
        return dict(self.__dict__, _texts=None)

    @property
    def spec(self) -> str:
        return f"houseexpo:{self.path}"

    def _folder_ids(self):
        return [f[:-5] for f in os.listdir(self.path) if f.endswith(".json")]

    def _archive_texts(self) -> dict:
        if self._texts is None:
            texts = {}
            try:
                with tarfile.open(self.path, "r:*") as tar:
                    for member in tar:
                        if member.isfile() and member.name.endswith(".json"):
                            stem = os.path.basename(member.name)[:-5]
                            texts[stem] = tar.extractfile(member).read()
            except (tarfile.TarError, OSError, EOFError) as exc:
                raise LayoutError(f"houseexpo: cannot read archive {self.path} ({exc})") from None
            self._texts = texts
        return self._texts

    def ids(self) -> list:
        return list(self._ids)

    def layout(self, map_id: str) -> dict:
        name = f"{map_id}.json"
        if self.is_archive:
            text = self._archive_texts().get(map_id)
            if text is None:
                raise LayoutError(f"{name}: not in {self.path}")
        else:
            try:
                with open(os.path.join(self.path, name), "rb") as f:
                    text = f.read()
            except OSError as exc:
                raise LayoutError(f"{name}: cannot read ({exc.strerror})") from None
        return parse_layout(text, name)

    def grid(self, map_id: str) -> GridMap:
        return render(self.layout(map_id))
