"""The one base of every parameter model, and the vector field types they share."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, FiniteFloat

__all__ = ["Frozen", "Vec2", "Vec3"]

Vec3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
"""A 3-vector field (a YAML list of three finite numbers)."""
Vec2 = Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)]
"""A 2-vector field (a YAML list of two finite numbers)."""


class Frozen(BaseModel):
    """Base of all parameter models: immutable, no unknown fields, validated on assignment.

    NaN and infinities are refused in every float field (``allow_inf_nan=False``): no
    parameter of a mission has a meaning for them, and they would pass ``ge``/``le`` bounds.
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", validate_default=True, allow_inf_nan=False
    )
