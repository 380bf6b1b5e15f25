"""Map sets for the planner benchmark: HouseExpo layouts, a synthetic look-alike, and
generated rasters of whole buildings and hectare outdoor sites.

    from coverage_nav.datasets import open_dataset
    ds = open_dataset("synthetic:1000")          # or "houseexpo:/data/HouseExpo/json.tar.gz",
    for map_id in ds.ids():                      # "buildings:10", "sites:4:7"
        grid = ds.grid(map_id)

Every dataset has ``spec``, ``ids()`` and ``grid(map_id)`` (a GridMap); the layout kinds
also have ``layout(map_id)`` (HouseExpo's JSON schema, rendered by ``houseexpo.render``).
"""
from __future__ import annotations

import json
import os

from coverage_nav.datasets.houseexpo import (HouseExpoDataset, LayoutError,  # noqa: F401
                                             render, validate_layout)
from coverage_nav.datasets.synthetic import SyntheticDataset, generate  # noqa: F401

SPEC_HELP = ("synthetic:N[:SEED] (N generated floor plans, set SEED, default 0), "
             "buildings:N[:SEED] (whole-building SLAM-like maps, 300-600 m^2 free), "
             "sites:N[:SEED] (100 m x 100 m outdoor sites) or "
             "houseexpo:PATH (a folder of HouseExpo *.json or its json.tar.gz)")


def _generated(kind: str):
    """The dataset class of a generated kind: (n, seed) -> dataset."""
    if kind == "synthetic":
        return SyntheticDataset
    from coverage_nav.datasets import buildings, sites     # cv2-heavy, only when asked
    return {"buildings": buildings.dataset, "sites": sites.dataset}[kind]


def _count_and_seed(spec: str, rest: str) -> tuple:
    """(N, SEED) of ``KIND:N[:SEED]``; ValueError naming the spec and what is wrong."""
    parts = rest.split(":")
    if len(parts) > 2:
        raise ValueError(f"dataset {spec!r}: too many ':' fields; expected {SPEC_HELP}")
    try:
        n = int(parts[0])
    except ValueError:
        raise ValueError(f"dataset {spec!r}: N must be a whole number of maps, got "
                         f"{parts[0]!r}; expected {SPEC_HELP}") from None
    try:
        seed = int(parts[1]) if len(parts) > 1 else 0
    except ValueError:
        raise ValueError(f"dataset {spec!r}: SEED must be a whole number, got {parts[1]!r}; "
                         f"expected {SPEC_HELP}") from None
    if n < 1:
        raise ValueError(f"dataset {spec!r}: N must be >= 1, got {n}; expected {SPEC_HELP}")
    if seed < 0:
        raise ValueError(f"dataset {spec!r}: SEED must be >= 0, got {seed}; expected {SPEC_HELP}")
    return n, seed


def open_dataset(spec: str, limit: int | None = None):
    """The dataset a ``--dataset`` spec names; ValueError with the accepted forms."""
    kind, _, rest = str(spec).partition(":")
    if kind in ("synthetic", "buildings", "sites"):
        n, seed = _count_and_seed(spec, rest)
        return _generated(kind)(min(n, limit) if limit else n, seed)
    if kind == "houseexpo" and rest:
        return HouseExpoDataset(os.path.expanduser(rest), limit)
    raise ValueError(f"dataset {spec!r}: unknown kind {kind!r}; expected {SPEC_HELP}")


def export_json(dataset, folder: str) -> int:
    """Write every layout of ``dataset`` as ``folder/<id>.json`` (HouseExpo's layout);
    returns the count. The synthetic set is regenerated exactly, so this is for users
    who want the files, not for the repository."""
    os.makedirs(folder, exist_ok=True)
    for map_id in dataset.ids():
        with open(os.path.join(folder, f"{map_id}.json"), "w", encoding="utf-8") as f:
            json.dump(dataset.layout(map_id), f)
    return len(dataset.ids())
