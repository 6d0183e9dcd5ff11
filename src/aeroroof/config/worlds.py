"""World presets: the conditions a mission is flown in, as YAML fragments under ``sim:``.

A world is a folder ``aeroroof/config/data/worlds/<world>/`` of fragments, one per error
source (``<source>.yaml``, a mapping ``{sim: {...}}`` holding only that source's fields, every
value with a comment giving its reasoning or its public source). A mission is flown in a world
by deep-merging the world's fragments under the mission file's own mapping before validation:

    fragments (in :data:`SOURCES` order)  <  the mission file  <  command-line overrides

so a value the mission file states wins over the world's, and a field neither sets keeps the
model default. The model defaults are the ``ideal`` world (no fragments): today's simulator,
kept for physics unit tests. ``lab`` (an indoor motion-capture lab) is the default everywhere;
``outdoor`` is a netted outdoor flight facility with light, gusty wind.

Merge rule (:func:`deep_merge`): mappings merge key by key, recursively; anything else (a
number, a string, null, a list) in the upper layer replaces the lower one whole, so a list is
never merged element-wise.

The merged mission records its world: ``sim.world`` and ``sim.world_sources`` (the fragments
merged), written to a run's ``mission.yaml`` and ``summary.json``. A mapping that already names
``sim.world`` (a run directory's ``mission.yaml``, or a mission file that picks its world)
is flown in that world; asking for another one is an error, because a resolved mission states
every field and merging another world under it would change nothing but the label.

``aeroroof budget`` flies a world with one source left out at a time (``without``); the safety
model ``crash`` is never left out (:data:`SAFETY_SOURCES`).
"""

from __future__ import annotations

import copy
import functools
from collections.abc import Iterable, Mapping
from enum import StrEnum
from importlib import resources
from typing import Any

from aeroroof.config.errors import ConfigError
from aeroroof.config.yamlsafe import parse_yaml, shorten

__all__ = [
    "DEFAULT_WORLD",
    "ERROR_SOURCES",
    "SAFETY_SOURCES",
    "SOURCES",
    "World",
    "apply_world",
    "deep_merge",
    "fields_of_sources",
    "parse_world",
    "not_a_world",
    "world_fragments",
]


class World(StrEnum):
    """World presets; the values are what ``--world``, campaign files and summary.json spell."""

    IDEAL = "ideal"
    """The model defaults: exact rotors, ideal sensing and command path, rigid, calm air."""
    LAB = "lab"
    """An indoor motion-capture flight lab (the default)."""
    OUTDOOR = "outdoor"
    """An outdoor netted flight facility: light, gusty wind."""


DEFAULT_WORLD = World.LAB
"""The world every command flies in unless told otherwise."""

ERROR_SOURCES: tuple[str, ...] = (
    "truth",
    "rotors",
    "sensing",
    "command",
    "nailer",
    "compliance",
    "wind",
)
"""Error sources, one fragment each, in merge order; ``aeroroof budget`` switches them off."""
SAFETY_SOURCES: tuple[str, ...] = ("crash", "autopilot")
"""Fragments that model safety (what ends a flight; the vehicle's own RTL), not error; never
left out."""
SOURCES: tuple[str, ...] = ERROR_SOURCES + SAFETY_SOURCES
"""Every fragment name a world may hold, in merge order."""

WORLDS_PACKAGE = "aeroroof.config.data"
"""Package whose ``worlds/<world>/`` folders hold the fragments."""
FRAGMENT_SUFFIX = ".yaml"


def parse_world(value: World | str, name: str = "--world") -> World:
    """Return the :class:`World` named by ``value``.

    Parameters
    ----------
    value : World or str
        A world or its name.
    name : str
        What gave it (the option or the file field), for the message.

    Returns
    -------
    World
        The world.

    Raises
    ------
    ConfigError
        Not a world's name; the message lists the allowed names.
    """
    try:
        return World(value)
    except ValueError:
        raise ConfigError(f"{name}: {not_a_world(value)}") from None


def not_a_world(value: object) -> str:
    """Say that ``value`` names no world, and which names are allowed (for messages).

    Parameters
    ----------
    value : object
        What was given (echoed, shortened).

    Returns
    -------
    str
        ``got 'VALUE': expected one of ideal, lab, outdoor``.
    """
    allowed = ", ".join(w.value for w in World)
    return f"got {shorten(str(value))!r}: expected one of {allowed}"


def deep_merge(lower: Mapping[str, Any], upper: Mapping[str, Any]) -> dict[str, Any]:
    """``upper`` merged over ``lower`` (module docstring: mappings merge, all else replaces).

    Parameters
    ----------
    lower : mapping
        The layer below (a world's fragment).
    upper : mapping
        The layer above (the mission file); its values win.

    Returns
    -------
    dict
        A new mapping; neither input is changed (values are deep-copied).
    """
    out: dict[str, Any] = copy.deepcopy(dict(lower))
    for key, value in upper.items():
        below = out.get(key)
        if isinstance(below, Mapping) and isinstance(value, Mapping):
            out[key] = deep_merge(below, value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _leaves(data: Mapping[str, Any], prefix: str = "") -> set[str]:
    """Dotted paths of the non-mapping values of ``data``."""
    out: set[str] = set()
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            out |= _leaves(value, path + ".")
        else:
            out.add(path)
    return out


def fields_of_sources(
    data: Mapping[str, Any], fragments: Mapping[str, Mapping[str, Any]]
) -> dict[str, list[str]]:
    """Find the fields a raw mission mapping sets itself that belong to a world's sources.

    A field belongs to a source when its fragment sets it (or a field above or below it).

    Parameters
    ----------
    data : mapping
        A mission file's raw mapping (before the world is merged under it).
    fragments : mapping of str to mapping
        The world's fragments by source (:func:`world_fragments`).

    Returns
    -------
    dict of str to list of str
        Source name to the dotted fields (``sim.wind.mean_G_m_s``) the mapping sets; only
        sources with at least one such field.
    """
    sim = data.get("sim")
    mine = _leaves({"sim": sim}) if isinstance(sim, Mapping) and sim else set()
    out: dict[str, list[str]] = {}
    for source, frag in fragments.items():
        theirs = _leaves(frag)
        hit = sorted(
            m
            for m in mine
            if any(m == f or f.startswith(m + ".") or m.startswith(f + ".") for f in theirs)
        )
        if hit:
            out[source] = hit
    return out


def _check_fragment(data: Any, source: str) -> dict[str, Any]:
    if not isinstance(data, dict) or set(data) != {"sim"} or not isinstance(data["sim"], dict):
        raise ConfigError(f"{source}: a world fragment must be a mapping {{sim: {{...}}}}")
    return data


def world_fragments(world: World | str) -> dict[str, dict[str, Any]]:
    """Read the bundled fragments of ``world``, by source, in :data:`SOURCES` order.

    Parameters
    ----------
    world : World or str
        The world.

    Returns
    -------
    dict of str to dict
        Source name to its fragment ``{"sim": {...}}``; empty for ``ideal``.

    Raises
    ------
    ConfigError
        An unknown world name, a fragment with an unknown source name or not of the form
        ``{sim: {...}}``, or two fragments setting the same field (a budget could not tell
        their shares apart).
    """
    return copy.deepcopy(_bundled_fragments(parse_world(world)))


@functools.cache
def _bundled_fragments(w: World) -> dict[str, dict[str, Any]]:
    """Read and check the bundled fragments of ``w`` once per process (see world_fragments)."""
    folder = resources.files(WORLDS_PACKAGE).joinpath("worlds").joinpath(w.value)
    found: dict[str, dict[str, Any]] = {}
    if folder.is_dir():
        for entry in folder.iterdir():
            if not entry.name.endswith(FRAGMENT_SUFFIX):
                continue
            name = entry.name.removesuffix(FRAGMENT_SUFFIX)
            source = f"<bundled world {w.value}/{entry.name}>"
            if name not in SOURCES:
                raise ConfigError(f"{source}: unknown source; expected one of {', '.join(SOURCES)}")
            found[name] = _check_fragment(parse_yaml(entry.read_text(), source), source)
    fragments = {s: found[s] for s in SOURCES if s in found}
    _check_disjoint(fragments, f"world {w.value}")
    return fragments


def _check_disjoint(fragments: Mapping[str, Mapping[str, Any]], what: str) -> None:
    seen: dict[str, str] = {}
    for name, frag in fragments.items():
        for leaf in _leaves(frag):
            if leaf in seen:
                raise ConfigError(
                    f"{what}: fragments {seen[leaf]!r} and {name!r} both set {leaf}; each field "
                    "belongs to one error source"
                )
            seen[leaf] = name


def apply_world(
    data: Mapping[str, Any],
    world: World | str | None = None,
    without: Iterable[str] = (),
    fragments: Mapping[str, Mapping[str, Any]] | None = None,
    source: str = "<mission>",
) -> dict[str, Any]:
    """Merge the world's fragments under a raw mission mapping.

    Parameters
    ----------
    data : mapping
        The mission file's mapping (before validation; CLI overrides come after this).
    world : World or str, optional
        The world; None: the one ``data`` names in ``sim.world``, else :data:`DEFAULT_WORLD`.
    without : iterable of str
        Sources left out (``aeroroof budget``); each must be an error source.
    fragments : mapping, optional
        Source to fragment, instead of the bundled fragments of ``world`` (tests, synthetic
        worlds); they must not overlap either.
    source : str
        Where ``data`` came from, for messages.

    Returns
    -------
    dict
        The merged mapping, with ``sim.world`` and ``sim.world_sources`` set (unless ``data``
        sets them itself).

    Raises
    ------
    ConfigError
        An unknown world or source, ``data`` naming another world than ``world``, or
        ``without`` given for a resolved mission (one that states ``sim.world_sources``).
    """
    raw_sim = data.get("sim")
    sim: Mapping[str, Any] = raw_sim if isinstance(raw_sim, Mapping) else {}
    named = sim.get("world")
    if named is not None:
        named = parse_world(named, f"{source}: field 'sim.world'")
        if world is not None and parse_world(world) is not named:
            raise ConfigError(
                f"{source}: field 'sim.world' says {named.value!r}, but world "
                f"{parse_world(world).value!r} was asked for: a mission that names its world "
                f"(a run directory's mission.yaml states every field) is flown in that world; "
                f"use --world {named.value}, or remove sim.world from the file"
            )
    w = parse_world(world) if world is not None else (named or DEFAULT_WORLD)
    left_out = tuple(without)
    for s in left_out:
        if s not in ERROR_SOURCES:
            raise ConfigError(
                f"without: got {s!r}: expected error sources among {', '.join(ERROR_SOURCES)}"
            )
    if left_out and "world_sources" in sim:
        raise ConfigError(
            f"{source}: states sim.world_sources (a resolved mission, such as a run directory's "
            "mission.yaml, fixes every field), so no source can be left out of it; use the "
            "mission file the run was made from"
        )
    frags = world_fragments(w) if fragments is None else dict(fragments)
    if fragments is not None:
        _check_disjoint(frags, f"world {w.value}")
    merged: dict[str, Any] = {}
    used = []
    for name, frag in frags.items():
        if name in left_out:
            continue
        merged = deep_merge(merged, _check_fragment(dict(frag), f"fragment {name!r}"))
        used.append(name)
    merged = deep_merge(merged, {"sim": {"world": w.value, "world_sources": used}})
    return deep_merge(merged, data)
