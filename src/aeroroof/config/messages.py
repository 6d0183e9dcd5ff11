"""Validation errors as the project's one-line-per-problem messages."""

from __future__ import annotations

from pydantic import ValidationError

from aeroroof.config.yamlsafe import shorten

__all__ = ["format_validation_error"]


def format_validation_error(err: ValidationError, source: str) -> str:
    """One line per problem: ``source: field 'a.b': got <value>: <what is allowed>``."""
    lines = []
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"])
        msg = e["msg"].removeprefix("Value error, ")
        if not loc:  # whole-mission checks name their fields in the message
            lines.append(f"{source}: {msg}")
            continue
        if e["type"] == "extra_forbidden":
            msg = "unknown field (check the spelling; see `aeroroof init` for all fields)"
        value = e.get("input")
        shown = shorten(repr(value)) if not isinstance(value, dict) else "{...}"
        lines.append(f"{source}: field '{loc}': got {shown}: {msg}")
    return "\n".join(lines)
