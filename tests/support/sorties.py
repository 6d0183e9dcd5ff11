"""Sortie files for the flight tests: planned by `aeroroof roof plan`, trimmed to a few shingles."""

from __future__ import annotations

import itertools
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


def spanning_sortie(out: Path) -> Path:
    """A sortie file of planned roof ``out`` whose shingles lie on two planes.

    The first such sortie of the plan where the packing made one; else (the packing is
    incidental: the gable house's sorties each keep to one plane since the deck-edge hand
    nails left the vehicle) the last two shingles of the last sortie on one plane followed by
    the first two of the next sortie, on the next plane, written as ``out/spanning.yaml``
    (its ``estimate`` is the two sorties' sum, not a plan of this file).
    """
    found = multi_plane_sorties(out)
    if found:
        return found[0]
    files = sorted(out.glob("sortie_*.yaml"))
    docs = [yaml.load(p.read_text(), Loader=LOADER) for p in files]
    for a, b in itertools.pairwise(docs):
        if a["shingles"][-1]["plane"] != b["shingles"][0]["plane"]:
            break
    else:
        raise AssertionError(f"{out}: no two consecutive sorties on different planes")
    data: dict[str, Any] = dict(a)
    data["shingles"] = a["shingles"][-2:] + b["shingles"][:2]
    order = 1
    for s in data["shingles"]:
        for n in sorted(s["nails"], key=lambda n: n["order"]):
            n["order"] = order
            order += 1
    used = [s["plane"] for s in data["shingles"]]
    data["planes"] = [p for p in a["planes"] + b["planes"] if p["id"] in used]
    data["estimate"] = {
        k: a["estimate"][k] + b["estimate"][k]
        for k in ("flight_time_s", "course_order_time_s", "energy_J")
    } | {"nails": order - 1}
    dst = out / "spanning.yaml"
    dst.write_text(yaml.safe_dump(data, sort_keys=False))
    return dst
