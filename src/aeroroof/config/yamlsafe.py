"""YAML read with limits: file size, alias expansion and nesting depth are bounded.

PyYAML shares the node of an anchor between its aliases, so a few hundred bytes can stand for
billions of values ("billion laughs"); validating or echoing them takes minutes and gigabytes.
:func:`parse_yaml` counts the nodes the document would have with every alias expanded (in time
linear in the file) and refuses more than :data:`MAX_YAML_NODES`, before anything is built.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, SequenceNode

from aeroroof.config.errors import ConfigError

__all__ = ["MAX_YAML_BYTES", "MAX_YAML_NODES", "parse_yaml", "read_yaml_file", "shorten"]

MAX_YAML_BYTES = 1024 * 1024
"""Largest mission or campaign file accepted (bytes, 1 MiB); the bundled mission is ~10 kB."""
MAX_YAML_NODES = 100_000
"""Most values (scalars, lists, mappings) a file may hold with its aliases expanded."""
SHOWN_CHARS = 200
"""Echoed input values are cut to this many characters in messages."""


def shorten(text: str, limit: int = SHOWN_CHARS) -> str:
    """``text`` cut to ``limit`` characters, with how much was left out.

    Parameters
    ----------
    text : str
        Any text for a message (an echoed value).
    limit : int
        Characters kept.

    Returns
    -------
    str
        ``text`` itself when short enough, else its start and ``... (N chars)``.
    """
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} chars)"


def _expanded_nodes(node: Node, memo: dict[int, int]) -> int:
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = MAX_YAML_NODES + 1  # a node reached again while counting it is recursive
    n = 1
    if isinstance(node, SequenceNode):
        for child in node.value:
            n += _expanded_nodes(child, memo)
            if n > MAX_YAML_NODES:
                return n
    elif isinstance(node, MappingNode):
        for k, v in node.value:
            n += _expanded_nodes(k, memo) + _expanded_nodes(v, memo)
            if n > MAX_YAML_NODES:
                return n
    memo[key] = n
    return n


def parse_yaml(text: str, source: str) -> Any:
    """Parse one YAML document safely, within :data:`MAX_YAML_NODES` expanded values.

    Parameters
    ----------
    text : str
        The document.
    source : str
        Its name in messages (a path or ``<bundled ...>``).

    Returns
    -------
    Any
        The document's data (None for an empty document).

    Raises
    ------
    ConfigError
        Malformed YAML (with line and column), too many values after alias expansion, a
        recursive alias or nesting too deep for the parser.
    """
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_nodes(node, {}) > MAX_YAML_NODES:
            raise ConfigError(
                f"{source}: more than {MAX_YAML_NODES} values once its aliases (*name) are "
                "expanded (or a recursive alias): refused as an alias bomb"
            )
        return loader.construct_document(node)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ConfigError(f"{source}: malformed YAML{where}: {shorten(str(problem))}") from None
    except RecursionError:
        raise ConfigError(f"{source}: YAML nested too deeply to read") from None
    finally:
        loader.dispose()


def read_yaml_file(path: Path, what: str) -> tuple[str, Any]:
    """Read and parse a YAML file of at most :data:`MAX_YAML_BYTES`.

    Parameters
    ----------
    path : Path
        The file.
    what : str
        What it is, for messages (``mission``, ``campaign``).

    Returns
    -------
    tuple of (str, Any)
        The file's text and its data (None when the file holds no document).

    Raises
    ------
    ConfigError
        Missing, unreadable, too large, not UTF-8, or refused by :func:`parse_yaml`.
    """
    source = str(path)
    if path.is_dir():
        raise ConfigError(f"{source}: is a directory, not a {what} file")
    if not path.is_file():
        raise ConfigError(f"{source}: {what} file not found")
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise ConfigError(
                f"{source}: {what} file of {size} bytes: at most {MAX_YAML_BYTES} bytes (1 MiB) "
                "are accepted"
            )
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f"{source}: cannot read {what} file: {err}") from None
    return text, parse_yaml(text, source)
