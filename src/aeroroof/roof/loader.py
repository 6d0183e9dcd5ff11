"""Load a roof: a roof file (YAML), a mesh (.obj/.stl/.glb) or a bundled example; check it.

Every problem becomes a :class:`ConfigError` (exit code 2) naming the input, the value and
what is allowed: unknown fields and bad values (pydantic), self-intersecting outlines,
overlapping planes (their footprints in G's horizontal plane overlap), obstacles off their
plane, pitches below what shingles allow (2/12, roofing.md). Steep planes are not errors:
:mod:`aeroroof.roof.plan` flags them.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from aeroroof.config.errors import ConfigError
from aeroroof.config.loader import format_validation_error
from aeroroof.config.yamlsafe import read_yaml_file
from aeroroof.roof.checks import check_roof, plane_T_R2G
from aeroroof.roof.schema import RoofFile

__all__ = [
    "BUILTIN_ROOFS",
    "MESH_SUFFIXES",
    "check_roof",
    "load_roof",
    "plane_T_R2G",
    "roof_from_dict",
]

BUILTIN_ROOFS = ("gable-house", "hip-house")
"""Bundled roof files (src/aeroroof/roof/data/NAME.yaml)."""
MESH_SUFFIXES = (".obj", ".stl", ".glb")
"""Mesh files read through trimesh (:mod:`aeroroof.roof.mesh`)."""


def roof_from_dict(data: Any, source: str) -> RoofFile:
    """Validate a roof mapping and check it (:func:`check_roof`).

    Parameters
    ----------
    data : Any
        The parsed YAML document.
    source : str
        Its name, for messages.

    Returns
    -------
    RoofFile
        The roof.
    """
    if data is None:
        raise ConfigError(f"{source}: empty roof file: expected planes and takeoff_sites_G_m")
    if not isinstance(data, dict):
        raise ConfigError(
            f"{source}: got a {type(data).__name__}: expected a mapping (name, planes, ...)"
        )
    try:
        roof = RoofFile.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, source)) from None
    return check_roof(roof, source)


def load_roof(path: str | Path | None = None, builtin: str | None = None) -> RoofFile:
    """Load a roof file, a mesh or a bundled roof.

    Parameters
    ----------
    path : str or Path, optional
        A roof YAML, or a mesh (``.obj``, ``.stl``, ``.glb``: :func:`aeroroof.roof.mesh.
        roof_from_mesh` with its defaults).
    builtin : str, optional
        One of :data:`BUILTIN_ROOFS` (instead of ``path``).

    Returns
    -------
    RoofFile
        The checked roof.
    """
    if builtin is not None:
        if builtin not in BUILTIN_ROOFS:
            raise ConfigError(
                f"--builtin: got {builtin!r}: expected one of {', '.join(BUILTIN_ROOFS)}"
            )
        res = resources.files("aeroroof.roof.data").joinpath(f"{builtin}.yaml")
        from aeroroof.config.yamlsafe import parse_yaml

        return roof_from_dict(parse_yaml(res.read_text(), builtin), f"builtin {builtin}")
    if path is None:
        raise ConfigError("roof plan: give ROOF.yaml (or a mesh) or --builtin NAME")
    p = Path(path)
    if p.suffix.lower() in MESH_SUFFIXES:
        from aeroroof.roof.mesh import roof_from_mesh

        return roof_from_mesh(p)
    _, data = read_yaml_file(p, "roof")
    return roof_from_dict(data, str(p))
