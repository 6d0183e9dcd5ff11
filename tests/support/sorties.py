"""Sortie files for the flight tests: planned by `aeroroof roof plan`, trimmed to a few shingles."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from aeroroof.cli import main


def plan_builtin(name: str, out: Path) -> Path:
    """Plan a bundled roof (`roof plan --builtin NAME`) into ``out``; returns ``out``."""
    assert main(["roof", "plan", "--builtin", name, "-o", str(out)]) == 0
    return out


def multi_plane_sorties(out: Path) -> list[Path]:
    """The sortie files of a planned roof whose shingles lie on more than one plane."""
    found = []
    for p in sorted(out.glob("sortie_*.yaml")):
        if len(yaml.safe_load(p.read_text())["planes"]) > 1:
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
