"""Map sets for the planner benchmark: HouseExpo layouts and a synthetic look-alike.

    from coverage_nav.datasets import open_dataset
    ds = open_dataset("synthetic:1000")          # or "houseexpo:/data/HouseExpo/json.tar.gz"
    for map_id in ds.ids():
        grid = render(ds.layout(map_id))

Both kinds share HouseExpo's JSON schema and its renderer (``houseexpo.render``).
"""
from __future__ import annotations

import json
import os

from coverage_nav.datasets.houseexpo import (HouseExpoDataset, LayoutError,  # noqa: F401
                                             render, validate_layout)
from coverage_nav.datasets.synthetic import SyntheticDataset, generate  # noqa: F401

SPEC_HELP = ("synthetic:N[:SEED] (N generated maps, set SEED, default 0) or "
             "houseexpo:PATH (a folder of HouseExpo *.json or its json.tar.gz)")


def open_dataset(spec: str, limit: int | None = None):
    """The dataset a ``--dataset`` spec names; ValueError with the accepted forms."""
    kind, _, rest = str(spec).partition(":")
    if kind == "synthetic":
        parts = rest.split(":")
        try:
            n = int(parts[0])
            seed = int(parts[1]) if len(parts) > 1 else 0
        except ValueError:
            raise ValueError(f"dataset {spec!r}: expected {SPEC_HELP}") from None
        if len(parts) > 2 or n < 1:
            raise ValueError(f"dataset {spec!r}: expected {SPEC_HELP}")
        return SyntheticDataset(min(n, limit) if limit else n, seed)
    if kind == "houseexpo" and rest:
        return HouseExpoDataset(os.path.expanduser(rest), limit)
    raise ValueError(f"dataset {spec!r}: expected {SPEC_HELP}")


def export_json(dataset, folder: str) -> int:
    """Write every layout of ``dataset`` as ``folder/<id>.json`` (HouseExpo's layout);
    returns the count. The synthetic set is regenerated exactly, so this is for users
    who want the files, not for the repository."""
    os.makedirs(folder, exist_ok=True)
    for map_id in dataset.ids():
        with open(os.path.join(folder, f"{map_id}.json"), "w", encoding="utf-8") as f:
            json.dump(dataset.layout(map_id), f)
    return len(dataset.ids())
