"""Split a roof's nails into sorties and order each sortie's nails for the least flight time.

Sorties take shingles in the order the crew lays them (plane by plane, course by course from
the eave, along +y_R): the vehicle nails only what is laid, so a sortie's shingles on a plane
lie within ``crew_lead_courses`` courses of its lowest one there. A sortie ends when the next
shingle would overfill the magazine (``magazine_nails``) or the estimated flight, in the
course order, would spend more than the usable battery energy (:mod:`aeroroof.roof.energy`).
Its take-off site is the one with the shortest transfer to its first nail; the hold waypoint
is ``waypoint_clearance_m`` above the roof's highest point, over the site. The straight
transfer from the waypoint to the first nail and the return from the last are checked against
the roof (``legs_clear``): a site whose legs would cross a plane is not used while another
serves, and a sortie that no site serves without crossing is flagged (``crosses_roof``).

Within a sortie the shingles are re-ordered (and each one's nails run from either end, one end
to the other as the trade nails a strip) by 2-opt on the planner's segment costs
(:mod:`aeroroof.roof.costs`), then the site is chosen again for the new first and last nail.
The course order from the best clear site is the baseline: the result is kept only where its
flight time is no longer, so the energy bound of the split holds for the flown order too.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aeroroof.roof.costs import SegmentCosts
from aeroroof.roof.params import SortieRules

__all__ = ["NailTable", "Sortie", "plan_sorties", "sortie_time_s"]


@dataclass(frozen=True)
class NailTable:
    """The nails the vehicle may fly to, in lay order, with their vehicle points.

    Attributes
    ----------
    shingle_of : ndarray of int, shape (N,)
        Index of each nail's shingle in the roof's shingle list.
    safety_G, beyond_G : ndarray, shape (N, 3)
        Vehicle positions at each nail's safety and beyond points in G (m).
    shingles : list of tuple of (int, int, int, int)
        Per nailable shingle in lay order: (shingle index, plane index, course, first nail
        row in this table); its nails are the rows up to the next shingle's first row.
    """

    shingle_of: np.ndarray
    safety_G: np.ndarray
    beyond_G: np.ndarray
    shingles: list[tuple[int, int, int, int]]


@dataclass(frozen=True)
class Sortie:
    """One flight.

    Attributes
    ----------
    number : int
        From 1.
    site : int
        Index of its take-off site.
    waypoint_G : ndarray, shape (3,)
        Hold waypoint in G (m).
    nail_rows : ndarray of int, shape (n,)
        Rows of the :class:`NailTable` in flight order.
    shingle_order : list of int
        Shingle indices in flight order.
    flight_time_s, baseline_time_s : float
        Planned flight time in the flown order and in the course order (s).
    energy_J : float
        Estimated energy (J) at the hover power.
    crosses_roof : bool
        No take-off site serves it without a transfer or return leg through the roof.
    """

    number: int
    site: int
    waypoint_G: np.ndarray
    nail_rows: np.ndarray
    shingle_order: list[int]
    flight_time_s: float
    baseline_time_s: float
    energy_J: float
    crosses_roof: bool = False


LegsClear = Callable[[np.ndarray, np.ndarray], bool]
"""``legs_clear(a_G, b_G)``: the straight leg from a to b (shape (3,), m) misses the roof."""


def sortie_time_s(
    costs: SegmentCosts, table: NailTable, rows: np.ndarray, site_G: np.ndarray, wp_G: np.ndarray
) -> float:
    """Planned flight time of a sortie flying ``rows`` in order (module :mod:`costs`).

    Parameters
    ----------
    costs : SegmentCosts
        The planner's segment costs.
    table : NailTable
        The nails.
    rows : ndarray of int, shape (n,)
        Nail rows in flight order.
    site_G, wp_G : ndarray, shape (3,)
        Take-off site and hold waypoint in G (m).

    Returns
    -------
    float
        Take-off to touchdown (s).
    """
    S, B = table.safety_G[rows], table.beyond_G[rows]
    t = costs.takeoff_land_s(site_G, wp_G)
    t += float(costs.transfer_s(wp_G, S[0])) + float(costs.transfer_s(S[-1], wp_G))
    t += len(rows) * costs.per_nail_s + costs.last_retract_s()
    t += float(np.sum(costs.transfer_s(B[:-1], S[1:])))
    return t


def _rows_of(table: NailTable, k: int) -> np.ndarray:
    start = table.shingles[k][3]
    end = table.shingles[k + 1][3] if k + 1 < len(table.shingles) else len(table.shingle_of)
    return np.arange(start, end)


def _two_opt(
    costs: SegmentCosts, table: NailTable, ks: list[int], wp_G: np.ndarray
) -> tuple[list[int], list[bool]]:
    """2-opt over shingles (each a chain of nails, reversible); symmetric endpoint costs."""
    n = len(ks)
    rows = [_rows_of(table, k) for k in ks]
    first = np.array([r[0] for r in rows])
    last = np.array([r[-1] for r in rows])
    ends = np.concatenate([first, last])  # endpoint e: 0..n-1 first nails, n..2n-1 last
    S, B = table.safety_G[ends], table.beyond_G[ends]
    # c[e, f]: from endpoint e (exit) to endpoint f (entry); index 2n is the waypoint.
    c = np.empty((2 * n + 1, 2 * n + 1))
    c[: 2 * n, : 2 * n] = costs.transfer_s(B[:, None, :], S[None, :, :])
    c[2 * n, : 2 * n] = costs.transfer_s(wp_G[None, :], S)
    c[: 2 * n, 2 * n] = costs.transfer_s(S, wp_G[None, :])
    c[2 * n, 2 * n] = 0.0
    cl = c.tolist()
    seq = list(range(n))
    fwd = [True] * n
    depot = 2 * n

    def entry(p: int) -> int:
        s = seq[p]
        return s if fwd[p] else s + n

    def exit_(p: int) -> int:
        s = seq[p]
        return s + n if fwd[p] else s

    improved = True
    passes = 0
    while improved and passes < 8:
        improved = False
        passes += 1
        for i in range(n):
            a = exit_(i - 1) if i > 0 else depot
            ei = entry(i)
            for j in range(i, n):
                b = entry(j + 1) if j + 1 < n else depot
                xj = exit_(j)
                delta = cl[a][xj] + cl[ei][b] - cl[a][ei] - cl[xj][b]
                if delta < -1e-9:
                    seq[i : j + 1] = seq[i : j + 1][::-1]
                    fwd[i : j + 1] = [not f for f in fwd[i : j + 1][::-1]]
                    improved = True
                    ei = entry(i)
    return [ks[s] for s in seq], fwd


def plan_sorties(
    table: NailTable,
    costs: SegmentCosts,
    rules: SortieRules,
    sites_G: np.ndarray,
    waypoint_z_G: float,
    hover_power_W: float,
    usable_energy_J: float,
    legs_clear: LegsClear | None = None,
) -> list[Sortie]:
    """Split and order (module docstring).

    Parameters
    ----------
    table : NailTable
        The nailable nails in lay order.
    costs : SegmentCosts
        The planner's segment costs.
    rules : SortieRules
        Magazine, crew lead, ordering.
    sites_G : ndarray, shape (m, 3)
        Take-off sites in G (m).
    waypoint_z_G : float
        Down coordinate of every hold waypoint (m, NED: negative is up).
    hover_power_W : float
        Power drawn in flight (W).
    usable_energy_J : float
        Energy a sortie may spend (J).
    legs_clear : callable, optional
        Checks a waypoint leg against the roof; None: every leg is clear.

    Returns
    -------
    list of Sortie
        In flight order.
    """
    sites = np.asarray(sites_G, float)
    wps = sites.copy()
    wps[:, 2] = waypoint_z_G
    t_max = usable_energy_J / hover_power_W
    fixed = np.array([costs.takeoff_land_s(s, w) for s, w in zip(sites, wps, strict=True)])
    per_nail = costs.per_nail_s
    last = costs.last_retract_s()
    out: list[Sortie] = []
    k, n_sh = 0, len(table.shingles)
    starts = [e[3] for e in table.shingles] + [len(table.shingle_of)]
    # cum_next[r]: the retracts from row i to row i + 1 for i < r, summed: in the course
    # order the path from row a to row b costs cum_next[b] - cum_next[a].
    steps = costs.transfer_s(table.beyond_G[:-1], table.safety_G[1:])
    cum_next = np.concatenate([[0.0], np.cumsum(steps)]).tolist()
    while k < n_sh:
        rows0 = _rows_of(table, k)
        to_first = costs.transfer_s(wps, table.safety_G[rows0[0]]) + fixed
        if legs_clear is not None:
            ok = np.array([legs_clear(w, table.safety_G[rows0[0]]) for w in wps])
            if ok.any():
                to_first = np.where(ok, to_first, np.inf)
        site = int(np.argmin(to_first))
        base = float(to_first[site])
        lowest: dict[int, int] = {}
        ks: list[int] = []
        nails = 0
        path = 0.0
        wp = wps[site]
        while k < n_sh:
            _, plane, course, r0 = table.shingles[k]
            r1 = starts[k + 1]
            low = lowest.get(plane, course)
            if ks and (course - low >= rules.crew_lead_courses):
                break
            if ks and nails + (r1 - r0) > rules.magazine_nails:
                break
            # In course order the rows are consecutive: the retracts are cum_next's steps.
            step = per_nail * (r1 - r0) + cum_next[r1 - 1] - cum_next[r0 - 1 if ks else r0]
            close = last + costs.transfer_one_s(table.safety_G[r1 - 1], wp)
            if ks and base + path + step + close > t_max:
                break
            if not ks and base + step + close > t_max:
                raise ValueError(
                    f"one shingle ({r1 - r0} nails) needs {base + step + close:.0f} s of "
                    f"flight, more than the battery's {t_max:.0f} s"
                )
            lowest.setdefault(plane, course)
            ks.append(k)
            nails += r1 - r0
            path += step
            k += 1
        base_rows = np.concatenate([_rows_of(table, q) for q in ks])
        variants = [base_rows]
        if rules.improve_order and len(ks) > 1:
            order, fwd = _two_opt(costs, table, ks, wps[site])
            variants.append(
                np.concatenate(
                    [
                        _rows_of(table, q) if f else _rows_of(table, q)[::-1]
                        for q, f in zip(order, fwd, strict=True)
                    ]
                )
            )

        def clear(rows: np.ndarray, s: int) -> bool:
            if legs_clear is None:
                return True
            w = wps[s]
            return legs_clear(w, table.safety_G[rows[0]]) and legs_clear(
                table.safety_G[rows[-1]], w
            )

        # (time, variant, site, clear) of every choice, as sortie_time_s sums it: the path
        # is the same from every site.
        choices = []
        for v, rows in enumerate(variants):
            inner = per_nail * len(rows) + last
            if len(rows) > 1:
                inner += float(
                    np.sum(costs.transfer_s(table.beyond_G[rows[:-1]], table.safety_G[rows[1:]]))
                )
            s0, s1 = table.safety_G[rows[0]], table.safety_G[rows[-1]]
            for q in range(len(sites)):
                legs = costs.transfer_one_s(wps[q], s0) + costs.transfer_one_s(s1, wps[q])
                choices.append((float(fixed[q]) + legs + inner, v, q, clear(rows, q)))
        good = [c for c in choices if c[3] and c[0] <= t_max + 1e-9]
        crosses = not good
        if crosses:  # flagged; fly the split's own choice, within the battery by construction
            good = [c for c in choices if c[1] == 0 and c[2] == site]
        best_t, v, best_site, _ = min(good, key=lambda c: c[0])
        best_rows = variants[v]
        # The baseline: the course order from its best clear site (the split's own if none).
        base_clear = [c[0] for c in choices if c[1] == 0 and c[3]]
        t_base = min(base_clear) if base_clear else choices[site][0]
        sh_order = list(dict.fromkeys(int(table.shingle_of[r]) for r in best_rows))
        out.append(
            Sortie(
                number=len(out) + 1,
                site=best_site,
                waypoint_G=wps[best_site],
                nail_rows=best_rows,
                shingle_order=sh_order,
                flight_time_s=best_t,
                baseline_time_s=t_base,
                energy_J=best_t * hover_power_W,
                crosses_roof=crosses,
            )
        )
    return out
