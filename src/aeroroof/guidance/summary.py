"""Terminal summary of a mission plan (a rich table)."""

from __future__ import annotations

import math

from rich.console import Console
from rich.table import Table

from aeroroof.guidance.plan import MissionPlan

__all__ = ["plan_table", "print_plan_summary"]


def plan_table(plan: MissionPlan) -> Table:
    """Segments with their times, lengths and peak speeds, plus totals."""
    m = plan.mission
    title = (
        f"Mission plan '{m.name}': slope {math.degrees(m.roof.alpha):.1f} deg, "
        f"mount angle {math.degrees(m.delta):.1f} deg, {plan.nail_count} nails"
    )
    tab = Table(title=title, show_lines=False)
    for col, just in (
        ("#", "right"), ("segment", "left"), ("nail", "right"), ("start s", "right"),
        ("duration s", "right"), ("length m", "right"), ("peak speed m/s", "right"),
    ):  # fmt: skip
        tab.add_column(col, justify=just)
    for k, seg in enumerate(plan.segments, start=1):
        s = plan.sample([seg.t_start + seg.duration * u / 200 for u in range(201)])
        length = float(sum(((s.p[1:] - s.p[:-1]) ** 2).sum(axis=1) ** 0.5))
        peak = float((s.v**2).sum(axis=1).max() ** 0.5)
        tab.add_row(
            str(k), seg.kind.value, "" if seg.nail is None else str(seg.nail),
            f"{seg.t_start:.2f}", f"{seg.duration:.2f}", f"{length:.3f}", f"{peak:.3f}",
        )  # fmt: skip
    tab.add_section()
    tab.add_row("", "total", "", "", f"{plan.duration:.2f}", "", "")
    tab.add_row("", "per nail", "", "", f"{plan.time_per_nail:.2f}", "", "")
    return tab


def print_plan_summary(plan: MissionPlan, console: Console | None = None) -> None:
    """Print :func:`plan_table` and the nail windows."""
    console = console or Console()
    console.print(plan_table(plan))
    for w in plan.windows:
        console.print(
            f"nail {w.nail}: (x_R, y_R) = ({w.p_nail_R[0]:.4f}, {w.p_nail_R[1]:.4f}) m, "
            f"window {w.t_open:.2f}-{w.t_close:.2f} s (planned contact {w.t_contact:.2f} s)"
        )
