"""Split a roof's nails into sorties and order each sortie's nails for the least flight time.

Sorties take shingles in the order the crew lays them (plane by plane, course by course from
the eave, along +y_R): the vehicle nails only what is laid, so a sortie's shingles on a plane
lie within ``crew_lead_courses`` courses of its lowest one there. A sortie ends when the next
shingle would overfill the magazine (``magazine_nails``) or the flight, in the course order,
would last longer than the usable battery energy allows (:mod:`aeroroof.roof.energy`). The
flight time is the plan's: the segments :func:`aeroroof.guidance.plan_mission` plans for the
sortie file (:mod:`aeroroof.roof.costs`), so the file's estimate is its plan's duration.
Its take-off site is the one with the shortest path to its first nail; the hold waypoint
is ``waypoint_clearance_m`` above the roof's highest point, over the site. The flown paths
from the waypoint to the first nail and back from the last (over the roof: up, level, down)
are checked piece by piece against the roof (``legs_clear``): a site whose path would cross a
plane is not used while another serves, and a sortie that no site serves without crossing is
flagged (``crosses_roof``).

Within a sortie the shingles are re-ordered (and each one's nails run from either end, one end
to the other as the trade nails a strip) by 2-opt on the same costs (:mod:`aeroroof.roof.order`),
then the site is chosen again for the new first and last nail. The course order from the best
clear site is the baseline: the result is kept only where its flight time is no longer, so the
energy bound of the split holds for the flown order too.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aeroroof.guidance.targets_plan import over_roof
from aeroroof.roof.costs import SegmentCosts
from aeroroof.roof.order import two_opt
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
    plane_of : ndarray of int, shape (N,)
        Index of each nail's plane.
    plane_psi, plane_slope : ndarray, shape (P,)
        Yaw psi_R and slope alpha of every plane of the roof (rad).
    plane_top_z_G : ndarray, shape (P,)
        :func:`~aeroroof.guidance.targets_plan.plane_top_z_G` of each plane's rectangle as
        its sortie file lists it (m).
    """

    shingle_of: np.ndarray
    safety_G: np.ndarray
    beyond_G: np.ndarray
    shingles: list[tuple[int, int, int, int]]
    plane_of: np.ndarray
    plane_psi: np.ndarray
    plane_slope: np.ndarray
    plane_top_z_G: np.ndarray

    def transit_z_G(self, costs: SegmentCosts, rows: np.ndarray) -> float:
        """Return the transit height of a sortie flying ``rows`` (its planes, 1st nail's slope)."""
        planes = np.unique(self.plane_of[rows])
        return costs.transit_z_G(
            self.plane_top_z_G[planes], self.plane_slope[self.plane_of[rows[0]]]
        )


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
    costs: SegmentCosts,
    table: NailTable,
    rows: np.ndarray,
    site_G: np.ndarray,
    wp_G: np.ndarray,
    z_t: float | None = None,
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
    z_t : float, optional
        Transit height z_G (m); None: the sortie's own (:meth:`NailTable.transit_z_G`).

    Returns
    -------
    float
        Take-off to touchdown (s).
    """
    if z_t is None:
        z_t = table.transit_z_G(costs, rows)
    S, B = table.safety_G[rows], table.beyond_G[rows]
    plane = table.plane_of[rows]
    t = costs.takeoff_land_s(site_G, wp_G)
    t += float(costs.over_roof_s(wp_G, S[0], z_t)) + float(costs.over_roof_s(S[-1], wp_G, z_t))
    t += costs.inner_s(S, B, table.shingle_of[rows], plane, table.plane_psi[plane], z_t)
    return t


def _rows_of(table: NailTable, k: int) -> np.ndarray:
    start = table.shingles[k][3]
    end = table.shingles[k + 1][3] if k + 1 < len(table.shingles) else len(table.shingle_of)
    return np.arange(start, end)


def path_clear(legs_clear: LegsClear | None, a: np.ndarray, b: np.ndarray, z_t: float) -> bool:
    """Whether every straight piece of the flown path from ``a`` to ``b`` over the roof is clear.

    Parameters
    ----------
    legs_clear : callable or None
        The straight-leg check; None: every leg is clear.
    a, b : ndarray, shape (3,)
        Ends in G (m).
    z_t : float
        Transit height z_G (m).

    Returns
    -------
    bool
        True when no piece of :func:`~aeroroof.guidance.targets_plan.over_roof` crosses a plane.
    """
    if legs_clear is None:
        return True
    prev = np.asarray(a, float)
    for p in over_roof(prev, np.asarray(b, float), z_t):
        if not legs_clear(prev, p):
            return False
        prev = p
    return True


class _Legs:
    """Per-roof caches of :func:`plan_sorties`: the costs that do not depend on the split.

    ``within_cum[r]`` sums the retracts from row i to row i + 1 for i < r (rows of one
    shingle are consecutive in the course order), ``same_link[r]`` is the link from row r to
    row r + 1 on one plane; :meth:`legs` gives, per transit height, the over-the-roof path
    from a site's waypoint to every row's safety point and back; :meth:`clear` the roof check
    of one such path.
    """

    def __init__(
        self,
        table: NailTable,
        costs: SegmentCosts,
        wps: np.ndarray,
        legs_clear: LegsClear | None,
    ) -> None:
        S, B = table.safety_G, table.beyond_G
        steps = costs.r2r_s(np.linalg.norm(S[1:] - B[:-1], axis=1))
        self.within_cum = np.concatenate([[0.0], np.cumsum(steps)]).tolist()
        same = costs.link_s(S[:-1], S[1:], 0.0, 0.0, True, 0.0)
        self.same_link = np.asarray(same, float).tolist()
        self.starts = [e[3] for e in table.shingles] + [len(table.shingle_of)]
        self._table, self._costs, self._wps, self._legs_clear = table, costs, wps, legs_clear
        self._legs: dict[tuple[int, float], tuple[list[float], list[float]]] = {}
        self._clear: dict[tuple[int, int, float, bool], bool] = {}

    def legs(self, q: int, z_t: float) -> tuple[list[float], list[float]]:
        """Return (waypoint -> every row, every row -> waypoint) of site ``q`` at ``z_t`` (s)."""
        key = (q, z_t)
        if key not in self._legs:
            S, wp = self._table.safety_G, self._wps[q][None, :]
            self._legs[key] = (
                self._costs.over_roof_s(wp, S, z_t).tolist(),
                self._costs.over_roof_s(S, wp, z_t).tolist(),
            )
        return self._legs[key]

    def clear(self, q: int, row: int, z_t: float, outbound: bool) -> bool:
        """Whether the path from site ``q``'s waypoint to ``row`` (or back) misses the roof."""
        key = (q, row, z_t, outbound)
        if key not in self._clear:
            w, p = self._wps[q], self._table.safety_G[row]
            a, b = (w, p) if outbound else (p, w)
            self._clear[key] = path_clear(self._legs_clear, a, b, z_t)
        return self._clear[key]


def _pack(
    table: NailTable,
    costs: SegmentCosts,
    rules: SortieRules,
    k: int,
    site: tuple[int, float],
    t_max: float,
    cache: _Legs,
) -> list[int]:
    """Return the shingles from ``k`` on that one sortie takes in the course order.

    ``site`` is the site's index and its take-off and landing time. The flight time of the
    course order is summed as :func:`sortie_time_s` sums it; the links to another plane are
    summed again whenever a new plane raises the transit height.
    """
    q, fixed = site
    n_sh = len(table.shingles)
    starts = cache.starts
    S = table.safety_G
    per_nail, own = costs.per_nail_s, costs.own_retract_s
    cum, same_link = cache.within_cum, cache.same_link
    lowest: dict[int, int] = {}
    ks: list[int] = []
    nails = 0
    path = 0.0  # holds, approaches, retracts and same-plane links (zT-free)
    cross: list[tuple[int, int]] = []  # links to another plane (rows), summed at zT
    links, links_z = 0.0, math.nan
    r_first = starts[k]
    slope = float(table.plane_slope[table.plane_of[r_first]])
    planes: list[int] = []
    z_t = math.nan
    while k < n_sh:
        _, plane, course, r0 = table.shingles[k]
        r1 = starts[k + 1]
        low = lowest.get(plane, course)
        if ks and (course - low >= rules.crew_lead_courses):
            break
        if ks and nails + (r1 - r0) > rules.magazine_nails:
            break
        new_planes = planes
        if plane not in planes:
            new_planes = [*planes, plane]
            z_t = costs.transit_z_G(table.plane_top_z_G[new_planes], slope)
        step = per_nail * (r1 - r0) + cum[r1 - 1] - cum[r0]
        new_cross = cross
        if ks:
            j = r0 - 1  # the previous shingle's last row in the course order
            if table.plane_of[j] == plane:
                step += same_link[j]
            else:
                new_cross = [*cross, (j, r0)]
        if new_cross is not cross or z_t != links_z:
            links, links_z = 0.0, z_t
            if new_cross:
                i = np.array([c[0] for c in new_cross])
                f = np.array([c[1] for c in new_cross])
                pi, pf = table.plane_of[i], table.plane_of[f]
                links = float(
                    np.sum(
                        costs.link_s(
                            S[i], S[f], table.plane_psi[pi], table.plane_psi[pf], pi == pf, z_t
                        )
                    )
                )
        to, back = cache.legs(q, z_t)
        t = fixed + path + step + links + own + to[r_first] + back[r1 - 1]
        if t > t_max - 1e-6:
            if ks:
                break
            raise ValueError(
                f"one shingle ({r1 - r0} nails) needs {t:.0f} s of flight, more than the "
                f"battery's {t_max:.0f} s"
            )
        lowest.setdefault(plane, course)
        planes, cross = new_planes, new_cross
        ks.append(k)
        nails += r1 - r0
        path += step
        k += 1
    return ks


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
        Checks a straight leg against the roof (each piece of the flown path from and to the
        waypoint); None: every leg is clear.

    Returns
    -------
    list of Sortie
        In flight order.
    """
    sites = np.asarray(sites_G, float)
    wps = sites.copy()
    wps[:, 2] = waypoint_z_G
    t_max = usable_energy_J / hover_power_W
    fixed = [costs.takeoff_land_s(s, w) for s, w in zip(sites, wps, strict=True)]
    cache = _Legs(table, costs, wps, legs_clear)
    m = len(sites)
    out: list[Sortie] = []
    k, n_sh = 0, len(table.shingles)
    while k < n_sh:
        r_first = table.shingles[k][3]
        z0 = table.transit_z_G(costs, _rows_of(table, k))
        to_first = [fixed[q] + cache.legs(q, z0)[0][r_first] for q in range(m)]
        ok = [cache.clear(q, r_first, z0, True) for q in range(m)]
        if any(ok):
            to_first = [t if o else math.inf for t, o in zip(to_first, ok, strict=True)]
        site = int(np.argmin(to_first))
        ks = _pack(table, costs, rules, k, (site, fixed[site]), t_max, cache)
        k += len(ks)
        base_rows = np.concatenate([_rows_of(table, q) for q in ks])
        z_t = table.transit_z_G(costs, base_rows)
        variants = [base_rows]
        if rules.improve_order and len(ks) > 1:
            rows_k = [_rows_of(table, q) for q in ks]
            ends = np.array([[r[0] for r in rows_k], [r[-1] for r in rows_k]])
            seq, fwd = two_opt(
                costs, table.safety_G[ends], table.plane_of[ends], table.plane_psi, wps[site], z_t
            )
            order = [ks[i] for i in seq]
            variants.append(
                np.concatenate(
                    [
                        _rows_of(table, q) if f else _rows_of(table, q)[::-1]
                        for q, f in zip(order, fwd, strict=True)
                    ]
                )
            )
        # (time, variant, site) of every choice, as sortie_time_s sums it: the path between
        # the first and the last safety point is the same from every site.
        choices = []
        for v, rows in enumerate(variants):
            pl = table.plane_of[rows]
            inner = costs.inner_s(
                table.safety_G[rows],
                table.beyond_G[rows],
                table.shingle_of[rows],
                pl,
                table.plane_psi[pl],
                z_t,
            )
            for q in range(m):
                to, back = cache.legs(q, z_t)
                choices.append((fixed[q] + to[int(rows[0])] + back[int(rows[-1])] + inner, v, q))
        choices.sort()

        ends = [(int(rows[0]), int(rows[-1])) for rows in variants]

        def clear(c: tuple[float, int, int], ends=ends, z_t=z_t) -> bool:
            first, last = ends[c[1]]
            return cache.clear(c[2], first, z_t, True) and cache.clear(c[2], last, z_t, False)

        # the fastest clear choice within the battery (checked lazily, in time order)
        best = next((c for c in choices if c[0] <= t_max and clear(c)), None)
        crosses = best is None
        if best is None:  # flagged; fly the split's own choice, within the battery by construction
            best = next(c for c in choices if c[1] == 0 and c[2] == site)
        best_t, v, best_site = best
        best_rows = variants[v]
        # The baseline: the course order from its best clear site (the split's own if none).
        base = next((c for c in choices if c[1] == 0 and clear(c)), None)
        if base is None:
            base = next(c for c in choices if c[1] == 0 and c[2] == site)
        sh_order = list(dict.fromkeys(int(table.shingle_of[r]) for r in best_rows))
        out.append(
            Sortie(
                number=len(out) + 1,
                site=best_site,
                waypoint_G=wps[best_site],
                nail_rows=best_rows,
                shingle_order=sh_order,
                flight_time_s=best_t,
                baseline_time_s=base[0],
                energy_J=best_t * hover_power_W,
                crosses_roof=crosses,
            )
        )
    return out
