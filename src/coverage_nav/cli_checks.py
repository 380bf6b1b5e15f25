"""Input checks shared by the command-line tools (scripts/plan_coverage, benchmark,
map_saver, map_server, rescore_bag), so that a bad argument is refused at once in one
line that names it, never planned with or found out as a traceback after the work.

    ap.add_argument("--radius", type=cli_checks.positive_float)
    ap.add_argument("--start", type=cli_checks.numbers(3, "x,y,yaw"))
    cli_checks.check_output_dir(args.out)          # before the work: CheckError
    cli_checks.write_json(path, doc)               # strict JSON: no NaN / Infinity

The ``type=`` validators raise argparse.ArgumentTypeError (argparse prints
"tool: error: argument --x: ..." and exits 2); the other checks raise CheckError.
"""
from __future__ import annotations

import argparse
import json
import math
import os


class CheckError(ValueError):
    """An input or output path that a tool refuses; the message names it."""


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def finite_float(text: str) -> float:
    """argparse type: any finite float (NaN and Inf refused)."""
    return _finite(text)


def positive_float(text: str) -> float:
    """argparse type: a finite float > 0."""
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return value


def non_negative_float(text: str) -> float:
    """argparse type: a finite float >= 0."""
    value = _finite(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an int >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return value


def numbers(n: int, what: str):
    """argparse type factory: ``n`` comma-separated finite numbers, e.g. "1,2,0"."""
    def parse(text: str) -> list:
        parts = text.split(",")
        if len(parts) != n:
            raise argparse.ArgumentTypeError(f"expected {n} comma-separated numbers "
                                             f"({what}), got {text!r}")
        return [_finite(p) for p in parts]
    parse.__name__ = what
    return parse


def polygon(text: str) -> list:
    """argparse type: "x,y;x,y;..." -> [[x, y], ...] of finite numbers."""
    point = numbers(2, "x,y")
    return [point(p) for p in text.split(";") if p.strip()]


def check_output_dir(path: str, what: str = "--out") -> None:
    """Refuse an output folder that cannot be made: a path component that is a file,
    or a folder that exists but cannot be written. Makes nothing itself."""
    path = os.path.abspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise CheckError(f"{what} {path}: exists and is not a folder")
    probe = path
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise CheckError(f"{what} {path}: {probe} is a file, not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise CheckError(f"{what} {path}: {probe} is not writable")


def check_basename(basename: str, what: str = "-f") -> None:
    """Refuse an output basename (``name`` for name.yaml + name.pgm) that ends in a path
    separator or has an empty file stem: it would write hidden ".yaml" / ".pgm" files."""
    stem = os.path.basename(basename)
    if not stem or stem in (".", "..") or basename.endswith((os.sep, "/")):
        raise CheckError(f"{what} {basename!r}: needs a file name after the folder, "
                         f"e.g. {os.path.join(basename.rstrip('/') or '.', 'map')!r}")
    check_output_dir(os.path.dirname(os.path.abspath(basename)), what)


def write_json(path: str, doc, **kwargs) -> None:
    """Write ``doc`` as strict JSON (ValueError, before the file is opened, for NaN or
    Infinity, which are not JSON)."""
    text = json.dumps(doc, allow_nan=False, **kwargs)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
