"""Typed reads of YAML fields whose errors name the file and the field.

Shared by the world, robot and simulator config loaders so that every refusal reads the
same way: ``maps/bad.world.yaml: field 'obstacles[1].size' must be 3 numbers, got [1, 2]``.
"""
from __future__ import annotations

import math
import os
from dataclasses import fields

import yaml


class FieldReader:
    """Reads fields of one YAML document; raises ``error`` (a ValueError subclass)."""

    def __init__(self, path: str, error: type):
        self.path = path
        self.error = error

    def fail(self, field: str, what: str):
        raise self.error(f"{self.path}: field '{field}' {what}")

    def load(self) -> dict:
        """The document as a mapping (missing file, bad YAML, non-mapping are refused)."""
        if not os.path.isfile(self.path):
            raise self.error(f"{self.path}: file not found")
        try:
            with open(self.path, encoding="utf-8") as f:
                doc = yaml.safe_load(f)
        except yaml.YAMLError as exc:
            raise self.error(f"{self.path}: not valid YAML ({exc})") from None
        if not isinstance(doc, dict):
            raise self.error(f"{self.path}: expected a mapping at the top level")
        return doc

    def get(self, doc: dict, key: str, field: str, default=None, required: bool = True):
        if not isinstance(doc, dict):
            self.fail(field.rsplit(".", 1)[0], "must be a mapping")
        if key not in doc or doc[key] is None:
            if required:
                self.fail(field, "is missing")
            return default
        return doc[key]

    def number(self, value, field: str, lo: float | None = None, hi: float | None = None,
               lo_open: bool = False) -> float:
        """A finite real number within [lo, hi] (or (lo, hi] with ``lo_open``)."""
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(field, f"must be a finite number, got {value!r}")
        value = float(value)
        if lo is not None and (value < lo or (lo_open and value == lo)):
            self.fail(field, f"must be {'>' if lo_open else '>='} {lo}, got {value}")
        if hi is not None and value > hi:
            self.fail(field, f"must be <= {hi}, got {value}")
        return value

    def numbers(self, value, field: str, n: int | None = None) -> list:
        """A list of ``n`` finite numbers (any length >= 1 when ``n`` is None)."""
        ok = isinstance(value, (list, tuple)) and (len(value) == n if n else len(value) > 0)
        if ok:
            ok = all(not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
                     for v in value)
        if not ok:
            self.fail(field, f"must be {n if n else 'a list of'} numbers, got {value!r}")
        return [float(v) for v in value]

    def points(self, value, field: str, min_points: int = 1) -> list:
        """A list of [x, y] number pairs."""
        if not isinstance(value, (list, tuple)) or len(value) < min_points:
            self.fail(field, f"must be a list of at least {min_points} [x, y] points, got {value!r}")
        return [self.numbers(p, f"{field}[{i}]", 2) for i, p in enumerate(value)]

    def boolean(self, value, field: str) -> bool:
        if not isinstance(value, bool):
            self.fail(field, f"must be true or false, got {value!r}")
        return value

    def string(self, value, field: str, choices=None) -> str:
        if not isinstance(value, str) or not value:
            self.fail(field, f"must be a non-empty string, got {value!r}")
        if choices is not None and value not in choices:
            self.fail(field, f"must be one of {', '.join(choices)}, got {value!r}")
        return value

    def resolve(self, relpath: str) -> str:
        """A path relative to the folder of this file (absolute paths stay)."""
        if os.path.isabs(relpath):
            return relpath
        return os.path.join(os.path.dirname(os.path.abspath(self.path)), relpath)


def dataclass_from_dict(cls, doc: dict | None, section: str):
    """``cls(**doc)`` for a parameter dataclass; unknown keys are refused by name (a typo
    must not fall back to a default), ``section`` naming where they came from."""
    doc = dict(doc or {})
    unknown = sorted(set(doc) - {f.name for f in fields(cls)})
    if unknown:
        raise ValueError(f"{section}: unknown parameter(s) {unknown}")
    return cls(**doc)
