"""Nail error with onboard vision against motion capture, in the lab world (issue 16, items 4, 6).

Flies the bundled mission in the ``lab`` world at 0, 15, 30 and 45 deg (gains set2, steep at
45 deg: README's recommendation) with ``--localisation`` mocap, vision and both, the camera
modes per lighting case (sun_high, sun_low, overcast; mocap does not see the light: one cell
per slope), and prints per cell the nails deployed, the in-band rate, the mean and spread of
e_h and e_v (mm), the camera's frames and fixes and the CPU time per flight. Seeds are the
outermost loop, so a partial run covers every cell with fewer seeds; each flight's row is
appended to ``--jsonl`` as it lands. The last line::

    vision_in_band_0_30= vision_in_band_45= both_in_band_0_30= mocap_in_band_0_30= flights=

    PYTHONPATH=src python bench/vision_flight.py --start S --seeds N [--jsonl FILE]
        [--modes mocap,vision,both] [--slopes 0,15,30,45]

Use seeds no tuning looked at (the project's tuning seeds start at 20000).
"""

from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from aeroroof.config.loader import load_mission
from aeroroof.config.sim_localisation import LocalisationConfig
from aeroroof.flight.simulated import simulate_mission

SLOPES_DEG = (0.0, 15.0, 30.0, 45.0)
LIGHTING = ("sun_high", "sun_low", "overcast")
STEEP_FROM_DEG = 45.0


def cells(
    modes: tuple[str, ...] = ("mocap", "vision", "both"), slopes: tuple[float, ...] = SLOPES_DEG
) -> list[tuple[str, float, str]]:
    """(mode, slope, lighting) of every cell, mocap once per slope."""
    out = []
    for slope in slopes:
        if "mocap" in modes:
            out.append(("mocap", slope, "-"))
        for mode in ("vision", "both"):
            if mode in modes:
                out += [(mode, slope, light) for light in LIGHTING]
    return out


def fly(mode: str, slope: float, light: str, seed: int) -> dict:
    """Fly one cell's flight; its row."""
    m = load_mission(slope_deg=slope, world="lab")
    vision = {"lighting": light} if light != "-" else {}
    loc = LocalisationConfig.model_validate({"mode": mode, "vision": vision})
    m = m.model_copy(update={"sim": m.sim.model_copy(update={"localisation": loc})})
    gains = "steep" if slope >= STEEP_FROM_DEG else "set2"
    stats: dict[str, float] = {}
    c0 = time.process_time()
    run = simulate_mission(m, seed=seed, gains=gains, truth_telemetry=False, vision_stats=stats)
    cpu = time.process_time() - c0
    nails = [
        {"nail": n.nail, "fired": bool(n.fired), "e_h": n.e_h, "e_v": n.e_v,
         "in_band": bool(n.fired and n.above_shingle_line and n.below_tar_line)}
        for n in run.nails
    ]  # fmt: skip
    reasons = [t.reason.value for t in run.result.transitions]
    return {
        "mode": mode, "slope": slope, "lighting": light, "seed": seed, "gains": gains,
        "final": run.result.final_state.value, "cpu_s": cpu, "nails": nails, **stats,
        "no_fix": reasons.count("no_fix"), "no_fresh_fix": reasons.count("no_fresh_fix"),
        "safety_violations": int(run.sim.air_shots) if run.sim is not None else 0,
    }  # fmt: skip


def _summary(rows: list[dict]) -> None:
    by = defaultdict(list)
    for r in rows:
        by[(r["mode"], r["slope"], r["lighting"])].append(r)
    print(f"{'mode':7s} {'slope':>5s} {'light':9s} {'n':>2s} {'fired':>6s} {'in_band':>7s} "
          f"{'e_h_mm':>12s} {'e_v_mm':>12s} {'fixes':>9s} {'tracked':>7s} "
          f"{'cpu_s':>6s}")  # fmt: skip
    for key in sorted(by, key=lambda k: (k[1], k[0], k[2])):
        rs = by[key]
        ns = [n for r in rs for n in r["nails"]]
        fired = [n for n in ns if n["fired"]]
        eh = np.array([n["e_h"] for n in fired]) * 1e3
        ev = np.array([n["e_v"] for n in fired]) * 1e3
        band = np.mean([n["in_band"] for n in ns]) if ns else float("nan")
        fx = sum(r.get("fixes", 0) for r in rs) / max(sum(r.get("frames", 0) for r in rs), 1)
        tr = sum(r.get("tracked", 0) for r in rs) / max(sum(r.get("fixes", 0) for r in rs), 1)
        eh_s = f"{eh.mean():+.1f}+-{eh.std():.1f}" if len(eh) else "-"
        ev_s = f"{ev.mean():+.1f}+-{ev.std():.1f}" if len(ev) else "-"
        print(f"{key[0]:7s} {key[1]:5.0f} {key[2]:9s} {len(rs):2d} {len(fired):3d}/{len(ns):<2d} "
              f"{band:7.2f} {eh_s:>12s} {ev_s:>12s} {fx:9.2f} {tr:7.2f} "
              f"{np.mean([r['cpu_s'] for r in rs]):6.1f}")  # fmt: skip

    def band(mode: str, slopes: tuple[float, ...]) -> float:
        ns = [n for r in rows if r["mode"] == mode and r["slope"] in slopes for n in r["nails"]]
        return float(np.mean([n["in_band"] for n in ns])) if ns else float("nan")

    print(
        f"vision_in_band_0_30={band('vision', (0.0, 15.0, 30.0)):.3f} "
        f"vision_in_band_45={band('vision', (45.0,)):.3f} "
        f"both_in_band_0_30={band('both', (0.0, 15.0, 30.0)):.3f} "
        f"mocap_in_band_0_30={band('mocap', (0.0, 15.0, 30.0)):.3f} flights={len(rows)}"
    )


def main() -> None:
    """Fly the cells (module doc) and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--start", type=int, required=True, help="first seed")
    ap.add_argument("--seeds", type=int, default=5, help="seeds per cell")
    ap.add_argument("--jsonl", type=Path, help="append each flight's row here")
    ap.add_argument("--summary", type=Path, help="only summarise this JSONL, fly nothing")
    ap.add_argument("--modes", default="mocap,vision,both", help="comma-separated modes")
    ap.add_argument("--slopes", default="0,15,30,45", help="comma-separated slopes (deg)")
    args = ap.parse_args()
    if args.summary is not None:
        _summary([json.loads(x) for x in args.summary.read_text().splitlines() if x.strip()])
        return
    rows = []
    for seed in range(args.start, args.start + args.seeds):
        modes = tuple(args.modes.split(","))
        for mode, slope, light in cells(modes, tuple(float(x) for x in args.slopes.split(","))):
            row = fly(mode, slope, light, seed)
            rows.append(row)
            print(f"seed {seed} {mode} {slope:g} {light}: {row['final']} "
                  f"in band {sum(n['in_band'] for n in row['nails'])}/{len(row['nails'])} "
                  f"cpu {row['cpu_s']:.1f} s", flush=True)  # fmt: skip
            if args.jsonl is not None:
                with args.jsonl.open("a") as f:
                    f.write(json.dumps(row) + "\n")
    _summary(rows)


if __name__ == "__main__":
    main()
