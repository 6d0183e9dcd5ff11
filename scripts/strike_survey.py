"""Strike survey (issue 12): a fixed list of flights in the ``lab`` world with random slopes,
gain sets, winds and one of the simulator's existing faults, counting propeller strikes,
crashes and flights in which the relay was closed while the tip was not touching the deck.

The list is drawn from a fixed generator per ``--set``: ``report`` (the figures quoted on the
issue) and ``holdout``... both are fixed; ``tune`` is the only set a monitor may be tuned on.
Each flight: slope uniform in [0, 45] deg, gains set1/set2/steep, wind calm/windy, fault one
of estimate_loss (0.3-3 s), gust (6-12 m/s horizontal, 1-3 s), low_battery (0.05-0.19) or
none, starting uniformly in [15, 85] s (the nominal mission lasts about 100 s).

    PYTHONPATH=src python scripts/strike_survey.py --set report --flights 60 --jobs 1

The last line is ``flights= strikes= crashed= relay_off_deck= min_clearance_m=``.
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys

import numpy as np

SETS = {"report": 1201, "holdout": 1202, "tune": 1203}
GAINS = ("set1", "set2", "steep")
WINDS = ("calm", "windy")
FAULTS = ("estimate_loss", "gust", "low_battery", "none")


def flights(which: str, n: int) -> list[dict]:
    rng = np.random.default_rng(SETS[which])
    out = []
    for i in range(n):
        kind = FAULTS[int(rng.integers(4))]
        t_s = float(rng.uniform(15.0, 85.0))
        f: dict = {"kind": kind, "t_s": t_s}
        if kind == "estimate_loss":
            f["duration_s"] = float(rng.uniform(0.3, 3.0))
        elif kind == "gust":
            ang = float(rng.uniform(0.0, 2 * np.pi))
            sp = float(rng.uniform(6.0, 12.0))
            f["duration_s"] = float(rng.uniform(1.0, 3.0))
            f["v_G"] = (sp * np.cos(ang), sp * np.sin(ang), 0.0)
        elif kind == "low_battery":
            f["value"] = float(rng.uniform(0.05, 0.19))
        out.append(
            {
                "i": i,
                "seed": int(rng.integers(100, 10_000)),
                "slope": float(rng.uniform(0.0, 45.0)),
                "gains": GAINS[int(rng.integers(3))],
                "wind": WINDS[int(rng.integers(2))],
                "fault": f,
            }
        )
    return out


def fly(spec: dict) -> dict:
    from aeroroof.config.loader import load_mission
    from aeroroof.config.wind import parse_wind
    from aeroroof.flight.faults import Fault
    from aeroroof.flight.simulated import simulate_mission

    f = spec["fault"]
    faults = [] if f["kind"] == "none" else [Fault(**f)]
    m = load_mission(slope_deg=spec["slope"], world="lab")
    r = simulate_mission(
        m, seed=spec["seed"], gains=spec["gains"], wind=parse_wind(spec["wind"]), faults=faults
    )
    tel = r.telemetry
    relay = np.asarray(tel["relay"], bool)
    touching = np.asarray(tel["tip_contact"], bool)
    assert r.sim is not None
    clear = float(r.sim.min_prop_clearance_m)
    abort = r.result.abort_reason
    return {
        **spec,
        "exit": r.result.exit_reason.value,
        "abort": abort.value if abort is not None else "",
        "strike": bool(r.sim.prop_strike or clear < 0.0),
        "clearance": clear,
        "crashed": r.sim.crash is not None,
        "relay_off_deck": int(np.count_nonzero(relay & ~touching)),
        "fired": len(r.result.fires),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", choices=sorted(SETS), default="report", help="which fixed list")
    ap.add_argument("--flights", type=int, default=60, help="how many of the list (default 60)")
    ap.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    ap.add_argument("--only", type=int, nargs="*", help="fly only these indices of the list")
    a = ap.parse_args(argv)
    specs = flights(a.set, a.flights)
    if a.only:
        specs = [s for s in specs if s["i"] in a.only]
    if a.jobs > 1:
        with multiprocessing.Pool(a.jobs) as pool:
            rows = list(pool.imap(fly, specs))
    else:
        rows = []
        for s in specs:
            rows.append(fly(s))
            r = rows[-1]
            f = r["fault"]
            print(
                f"{r['i']:3d} seed={r['seed']} slope={r['slope']:5.1f} {r['gains']:5s} "
                f"{r['wind']:5s} {f['kind']:13s} t={f['t_s']:5.1f} exit={r['exit']} "
                f"abort={r['abort']} clear={r['clearance']:+.3f} strike={int(r['strike'])} "
                f"crash={int(r['crashed'])} relay_off_deck={r['relay_off_deck']} "
                f"fired={r['fired']}",
                flush=True,
            )
    strikes = sum(r["strike"] for r in rows)
    crashed = sum(r["crashed"] for r in rows)
    off = sum(r["relay_off_deck"] > 0 for r in rows)
    mc = min(r["clearance"] for r in rows)
    print(
        f"flights={len(rows)} strikes={strikes} crashed={crashed} relay_off_deck={off} "
        f"min_clearance_m={mc:.3f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
