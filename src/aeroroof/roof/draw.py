"""The layout drawing, seen from above: every shingle and nail, coloured by sortie.

Planes are drawn in G's horizontal plane (east to the right, north up). Shingles take their
sortie's colour; pieces of a steep plane (left to hand nailing) are grey with red hatching and
their plane is outlined in red with a label; pieces flagged for hand nailing are outlined in
black; obstacles are dark. Nails are dots (black; red on a steep plane); hand nails, within
``deck_edge_margin_m`` of the deck outline and so left to the crew, are orange rings.
``layout.svg`` is written directly (one polygon per piece, one circle per nail),
``layout.png`` with matplotlib (Agg).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.roof.plan import RoofPlan

__all__ = ["draw_png", "draw_svg", "plan_view"]

_STEEP = "#bbbbbb"
_UNASSIGNED = "#eeeeee"
_HAND_NAIL = "#ff7f0e"
"""Ring colour of a deck-edge hand nail."""


def _palette(n: int) -> list[str]:
    """``n`` distinct colours, cycling a qualitative palette."""
    base = [
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
        "#17becf", "#bcbd22", "#7f7f7f", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
    ]  # fmt: skip
    return [base[k % len(base)] for k in range(n)]


def plan_view(plan: RoofPlan) -> dict[str, Any]:
    """Everything to draw, as (east, north) polygons and points in G (m).

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.

    Returns
    -------
    dict
        ``pieces`` (list of ndarray (k, 2)), ``piece_colour``, ``hand`` (bool per piece),
        ``nails`` (ndarray (N, 2)), ``nail_colour``, ``planes`` and ``obstacles`` (lists of
        ndarray (k, 2)), ``steep_planes`` (list of (outline, label)), ``hand_nails``
        (ndarray (M, 2): the deck-edge hand nails of the planes the vehicle nails).
    """
    import shapely

    colours = _palette(len(plan.sorties))
    sortie_of = np.full(len(plan.shingles), -1)
    for s in plan.sorties:
        sortie_of[s.shingle_order] = s.number - 1
    pieces, piece_colour, hand, nails, nail_colour = [], [], [], [], []
    planes, obstacles, steep, edge_hand = [], [], [], []

    def to_en(T: Any, xy: np.ndarray) -> np.ndarray:
        p = T @ np.column_stack([xy, np.zeros(len(xy))])
        return p[:, [1, 0]]

    g = 0
    for lay, st in zip(plan.layouts, plan.status, strict=True):
        T = st.T_R2G
        outline = to_en(T, np.asarray(lay.spec.outline_R_m, float))
        planes.append(outline)
        if st.steep:
            steep.append(
                (outline, f"{lay.spec.id}: too steep ({lay.spec.slope_deg:.0f} deg), hand nail")
            )
        for ob in lay.spec.obstacles:
            obstacles.append(to_en(T, np.asarray(ob.outline_R_m, float)))
        for s in lay.shingles:
            ring = shapely.get_coordinates(s.polygon.exterior)
            pieces.append(to_en(T, ring))
            k = int(sortie_of[g])
            colour = _STEEP if st.steep else (colours[k] if k >= 0 else _UNASSIGNED)
            piece_colour.append(colour)
            hand.append(s.hand_nail or st.steep)
            if len(s.nails_R):
                nails.append(to_en(T, s.nails_R))
                nail_colour += ["#d62728" if st.steep else "#000000"] * len(s.nails_R)
                if not st.steep and not s.vehicle_nail.all():
                    edge_hand.append(to_en(T, s.nails_R[~s.vehicle_nail]))
            g += 1
    return {
        "pieces": pieces,
        "piece_colour": piece_colour,
        "hand": hand,
        "nails": np.concatenate(nails) if nails else np.empty((0, 2)),
        "nail_colour": nail_colour,
        "planes": planes,
        "obstacles": obstacles,
        "steep_planes": steep,
        "hand_nails": np.concatenate(edge_hand) if edge_hand else np.empty((0, 2)),
    }


def draw_svg(plan: RoofPlan, path: Path, px_per_m: float = 40.0) -> None:
    """Write ``layout.svg`` (module docstring).

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.
    path : Path
        Output file.
    px_per_m : float
        Scale (px per m).
    """
    v = plan_view(plan)
    allpts = np.concatenate(v["planes"])
    lo, hi = allpts.min(axis=0) - 1.0, allpts.max(axis=0) + 1.0
    w, h = (hi - lo) * px_per_m

    def xy(p: np.ndarray) -> str:
        q = (p - lo) * px_per_m
        return " ".join(f"{x:.1f},{h - y:.1f}" for x, y in q)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h + 40:.0f}" '
        f'viewBox="0 0 {w:.0f} {h + 40:.0f}">',
        '<defs><pattern id="steep" width="6" height="6" patternUnits="userSpaceOnUse" '
        'patternTransform="rotate(45)"><line x1="0" y1="0" x2="0" y2="6" stroke="#d62728" '
        'stroke-width="2"/></pattern></defs>',
        f"<title>{plan.roof.name}: {len(plan.shingles)} shingles, {plan.nail_count} nails, "
        f"{len(plan.sorties)} sorties</title>",
    ]
    for ring, colour, hand in zip(v["pieces"], v["piece_colour"], v["hand"], strict=True):
        stroke = "#000000" if hand else "#ffffff"
        out.append(
            f'<polygon points="{xy(ring)}" fill="{colour}" stroke="{stroke}" stroke-width="0.6"/>'
        )
    for ring in v["obstacles"]:
        out.append(f'<polygon points="{xy(ring)}" fill="#333333"/>')
    for ring, label in v["steep_planes"]:
        out.append(
            f'<polygon points="{xy(ring)}" fill="url(#steep)" stroke="#d62728" stroke-width="2"/>'
        )
        c = (ring.mean(axis=0) - lo) * px_per_m
        out.append(
            f'<text x="{c[0]:.0f}" y="{h - c[1]:.0f}" fill="#d62728" font-size="14">{label}</text>'
        )
    for ring in v["planes"]:
        out.append(f'<polygon points="{xy(ring)}" fill="none" stroke="#000000" stroke-width="1"/>')
    q = (v["nails"] - lo) * px_per_m
    for (x, y), colour in zip(q, v["nail_colour"], strict=True):
        out.append(f'<circle cx="{x:.1f}" cy="{h - y:.1f}" r="0.7" fill="{colour}"/>')
    for x, y in (v["hand_nails"] - lo) * px_per_m:
        out.append(
            f'<circle class="hand-nail" cx="{x:.1f}" cy="{h - y:.1f}" r="2.2" fill="none" '
            f'stroke="{_HAND_NAIL}" stroke-width="0.8"/>'
        )
    out.append(
        f'<text x="8" y="{h + 25:.0f}" font-size="14">{plan.roof.name}: seen from above, north up; '
        f"{len(plan.shingles)} shingles, {plan.nail_count} nails, {len(plan.sorties)} sorties "
        "(colour = sortie; red hatching = too steep; black outline = hand-nailed piece; "
        f"orange ring = hand nail, {len(v['hand_nails'])} within "
        f"{100 * plan.roof.rules.layout.deck_edge_margin_m:g} cm of a deck edge)</text>"
    )
    out.append("</svg>")
    path.write_text("\n".join(out) + "\n")


def draw_png(plan: RoofPlan, path: Path) -> None:
    """Write ``layout.png`` with matplotlib (module docstring).

    Parameters
    ----------
    plan : RoofPlan
        The planned roof.
    path : Path
        Output file.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    v = plan_view(plan)
    fig, ax = plt.subplots(figsize=(12, 10), dpi=110)
    edge = ["#000000" if hd else "#ffffff" for hd in v["hand"]]
    ax.add_collection(
        PolyCollection(v["pieces"], facecolors=v["piece_colour"], edgecolors=edge, linewidths=0.3)
    )
    if v["obstacles"]:
        ax.add_collection(PolyCollection(v["obstacles"], facecolors="#333333"))
    for ring, label in v["steep_planes"]:
        ax.add_collection(
            PolyCollection(
                [ring], facecolors="none", edgecolors="#d62728", hatch="//", linewidths=2
            )
        )
        c = ring.mean(axis=0)
        ax.text(c[0], c[1], label, color="#d62728", ha="center")
    ax.add_collection(
        PolyCollection(v["planes"], facecolors="none", edgecolors="k", linewidths=0.8)
    )
    if len(v["nails"]):
        ax.scatter(v["nails"][:, 0], v["nails"][:, 1], s=0.4, c=v["nail_colour"], linewidths=0)
    if len(v["hand_nails"]):
        ax.scatter(
            v["hand_nails"][:, 0],
            v["hand_nails"][:, 1],
            s=4,
            facecolors="none",
            edgecolors=_HAND_NAIL,
            linewidths=0.4,
            label=f"hand nail ({len(v['hand_nails'])}: within "
            f"{100 * plan.roof.rules.layout.deck_edge_margin_m:g} cm of a deck edge)",
        )
        ax.legend(loc="upper right", fontsize=8)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(
        f"{plan.roof.name}: {len(plan.shingles)} shingles, {plan.nail_count} nails, "
        f"{len(plan.sorties)} sorties (colour = sortie)"
    )
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
