"""Sortie files for the flight tests: planned by `aeroroof roof plan`, trimmed to a few shingles."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from aeroroof.cli import main

LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def plan_builtin(name: str, out: Path) -> Path:
    """Plan a bundled roof (`roof plan --builtin NAME`) into ``out``; returns ``out``."""
    assert main(["roof", "plan", "--builtin", name, "-o", str(out)]) == 0
    return out


def multi_plane_sorties(out: Path) -> list[Path]:
    """The sortie files of a planned roof whose shingles lie on more than one plane."""
    found = []
    for p in sorted(out.glob("sortie_*.yaml")):
        # the planes come before the shingles: read only that far (libyaml, hundreds of files)
        head = p.read_text().split("\nshingles:", 1)[0]
        if len(yaml.load(head, Loader=LOADER)["planes"]) > 1:
            found.append(p)
    return found


def trimmed(src: Path, dst: Path, shingles: int) -> Path:
    """Write the first ``shingles`` shingles of sortie file ``src`` as a sortie file ``dst``."""
    data: dict[str, Any] = yaml.safe_load(src.read_text())
    data["shingles"] = data["shingles"][:shingles]
    data["estimate"]["nails"] = sum(len(s["nails"]) for s in data["shingles"])
    used = {s["plane"] for s in data["shingles"]}
    data["planes"] = [p for p in data["planes"] if p["id"] in used]
    dst.write_text(yaml.safe_dump(data, sort_keys=False))
    return dst


def across_planes(src: Path, dst: Path) -> Path:
    """Write the two shingles of multi-plane sortie ``src`` on either side of its change of
    plane (the last of the first plane, the first of the next) as a sortie file ``dst``."""
    data: dict[str, Any] = yaml.safe_load(src.read_text())
    sh = data["shingles"]
    k = next(i for i in range(1, len(sh)) if sh[i]["plane"] != sh[i - 1]["plane"])
    data["shingles"] = [sh[k - 1], sh[k]]
    order = 1
    for s in data["shingles"]:
        for n in sorted(s["nails"], key=lambda n: n["order"]):
            n["order"] = order
            order += 1
    data["estimate"]["nails"] = order - 1
    dst.write_text(yaml.safe_dump(data, sort_keys=False))
    return dst
