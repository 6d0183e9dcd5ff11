"""Run directories and campaign folders for report tests, built with the project's writers.

No flight is flown: a run is the planned trajectory "flown" with a lag (the run-directory
writers, the flight plots), a campaign is synthetic flight records finished by
:func:`aeroroof.campaign.cli.finish_campaign` (tables, reliability, plots, report). The
replay files are made here from synthetic frames (imageio-ffmpeg, Pillow), independently of
the replay code.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from aeroroof.analysis.errors import NailHitR, nail_results, summarize_errors
from aeroroof.analysis.flight_plots import plot_nails_on_shingle, plot_path_3d, plot_tracking
from aeroroof.analysis.rundir import write_events_jsonl, write_nails_csv, write_telemetry_parquet
from aeroroof.campaign.records import FlightRecord, RecordNailRow
from aeroroof.config.loader import load_mission
from aeroroof.guidance.export import write_plan_json
from aeroroof.guidance.plan import plan_mission

__all__ = ["make_campaign_dir", "make_poster_gif", "make_run_dir", "make_video_mp4"]

RATE_HZ = 50.0
"""Telemetry rate of a synthetic run (Hz): enough for the plots."""


def make_run_dir(d: Path, slope_deg: float = 30.0) -> tuple[Path, list[float]]:
    """A synthetic run in ``d``: the plan flown 0.1 s late, nail 3 not fired, nail 4 too high.

    Returns the folder and the smallest text (CSS px at laptop width) of each flight plot.
    """
    d.mkdir(parents=True, exist_ok=True)
    mission = load_mission(None, slope_deg)
    plan = plan_mission(mission)
    t = np.arange(0.0, plan.duration, 1 / RATE_HZ)
    ref = plan.sample(t)
    flown = plan.sample(np.maximum(t - 0.1, 0.0))
    rng = np.random.default_rng(1)
    tel = {"t": t, "state": np.where(ref.segment_index % 2 == 0, "TRANSFER", "APPROACH")}
    for k, ax in enumerate("xyz"):
        tel[f"sp_{ax}"], tel[f"sp_v{ax}"], tel[f"sp_a{ax}"] = ref.p[:, k], ref.v[:, k], ref.a[:, k]
        tel[ax], tel[f"v{ax}"] = flown.p[:, k], flown.v[:, k]
        tel[f"est_{ax}"] = flown.p[:, k] + rng.normal(0, 0.005, t.size)
    tel["sp_yaw"] = ref.yaw
    tel["roll"], tel["pitch"], tel["yaw"] = 0.01 * np.sin(t), np.full_like(t, -0.035), ref.yaw
    write_telemetry_parquet(tel, d / "telemetry.parquet")
    planned = mission.shingle.nail_points_R()
    offsets = ((0.004, 0.006), (-0.012, 0.0), (0.0, 0.0), (0.041, -0.0131))
    hits = [NailHitR(i + 1, 30.0 + 20 * i, p[0] + dx, p[1] + dy)
            for i, (p, (dx, dy)) in enumerate(zip(planned, offsets, strict=True))
            if i != 2]  # fmt: skip
    nails = nail_results(planned, hits, mission.shingle)
    write_nails_csv(nails, d / "nails.csv")
    write_events_jsonl(
        [{"t": 0.0, "kind": "transition", "to_state": "TAKEOFF"}], d / "events.jsonl"
    )
    summary = {"nails_attempted": 4, "nails_deployed": 3, "final_state": "DONE",
               "flight_time_s": float(plan.duration), "time_per_nail_s": plan.duration / 3,
               **summarize_errors(nails)}  # fmt: skip
    (d / "summary.json").write_text(json.dumps(summary))
    (d / "mission.yaml").write_text(yaml.safe_dump(mission.model_dump(mode="json")))
    write_plan_json(plan, d / "plan.json")
    fonts = [
        plot_tracking(tel, d / "tracking.png"),
        plot_nails_on_shingle(mission, nails, d / "nails.png"),
        plot_path_3d(mission, tel, d / "path3d.png", nails),
    ]
    return d, fonts


def _frames(n: int, width: int, height: int) -> np.ndarray:
    """``n`` RGB frames (uint8, shape (n, height, width, 3)): a square crossing a gradient."""
    y, x = np.mgrid[0:height, 0:width]
    out = np.empty((n, height, width, 3), np.uint8)
    side = height // 4
    for i in range(n):
        f = out[i]
        f[..., 0] = (255 * x / width).astype(np.uint8)
        f[..., 1] = (255 * y / height).astype(np.uint8)
        f[..., 2] = 96
        x0 = (i * (width - side)) // max(1, n - 1)
        f[height // 2 - side // 2 : height // 2 + side // 2, x0 : x0 + side] = 255
    return out


def make_video_mp4(
    path: Path, frames: int = 24, fps: int = 12, size: tuple[int, int] = (160, 120)
) -> None:
    """Write an H.264 MP4 (yuv420p, moov atom first) of synthetic frames with imageio-ffmpeg."""
    import imageio_ffmpeg

    w, h = size
    writer = imageio_ffmpeg.write_frames(
        str(path), (w, h), fps=fps, codec="libx264", pix_fmt_out="yuv420p", macro_block_size=8,
        output_params=["-movflags", "+faststart"], ffmpeg_log_level="error",
    )  # fmt: skip
    writer.send(None)  # start the generator
    for f in _frames(frames, w, h):
        writer.send(np.ascontiguousarray(f))
    writer.close()


def make_poster_gif(path: Path, frames: int = 8, size: tuple[int, int] = (160, 120)) -> None:
    """Write an animated GIF of synthetic frames with Pillow (matplotlib's image dependency)."""
    from PIL import Image

    imgs = [Image.fromarray(f) for f in _frames(frames, *size)]
    imgs[0].save(path, save_all=True, append_images=imgs[1:], duration=120, loop=0)


def _record(
    fid: str, cond: dict, stage: int, seed: int, nails: list, crashed: bool
) -> FlightRecord:
    label = (f"{cond['world']} slope {cond['slope_deg']:g} {cond['gains']} {cond['wind']}"
             " mount 20 approach_speed_m_s=0.15")  # fmt: skip
    flight = {
        "flight_id": fid, "campaign": "browser", "campaign_hash": "c0ffee123456",
        "config_hash": "abcdef012345", "aeroroof_version": "0.0.test",
        "condition_key": f"k{cond['slope_deg']:g}{cond['gains']}", "condition": label,
        "world": cond["world"], "slope_deg": cond["slope_deg"], "gains": cond["gains"],
        "wind": cond["wind"], "mount_angle_deg": 20.0, "guidance": "{}", "stage": stage,
        "seed": seed, "shift_x": 0.0 if stage == 1 else -0.004, "shift_y": 0.0,
        "fault_kind": "none" if not crashed else "motor_out",
        "fault": "none" if not crashed else "motor_out motor 3 at t 12.0 s",
    }  # fmt: skip
    deployed = sum(n["fired"] for n in nails)
    summary = {
        "nails_planned": len(nails), "nails_deployed": deployed, "air_shots": 0,
        "exit_reason": "crashed" if crashed else "completed", "crashed": crashed,
        "landed_safe": not crashed, "strikes": int(crashed), "unsafe_fires": 0,
        "safety_violations": int(crashed), "final_state": "ABORTED" if crashed else "DONE",
        "crash_cause": ("propeller 3 hit the deck at t 14.21 s in CONTACT, 0.84 m/s, after the "
                        "motor-out fault left seven rotors") if crashed else None,
    }  # fmt: skip
    return {"flight": flight, "summary": summary, "nails": nails}  # type: ignore[typeddict-item]


def make_campaign_dir(d: Path, slopes: tuple[float, ...] = (0.0, 30.0, 45.0)) -> Path:
    """A finished synthetic campaign in ``d``: slopes x two gain sets x two tests x two seeds.

    Twelve tests (so the "nails per test" grid has several rows), one crashed flight (a red
    row, an incident line), labels as long as real conditions with guidance overrides.
    """
    from aeroroof.campaign.cli import finish_campaign
    from aeroroof.campaign.runner import MISSION_FILE

    d.mkdir(parents=True, exist_ok=True)
    mission = load_mission()
    (d / MISSION_FILE).write_text(yaml.safe_dump(mission.model_dump(mode="json")))
    (d / "campaign.yaml").write_text(yaml.safe_dump({
        "name": "browser", "description": "synthetic campaign for the browser test of the report",
    }))  # fmt: skip
    planned = mission.shingle.nail_points_R()
    rng = np.random.default_rng(7)
    records: dict[str, FlightRecord] = {}
    for slope in slopes:
        for gains in ("set2", "steep"):
            cond = {"world": "lab", "slope_deg": slope, "gains": gains, "wind": "world"}
            for stage in (1, 2):
                for seed in (0, 1):
                    fid = f"s{slope:g}-{gains}-t{stage}-{seed}"
                    bias = 0.02 * slope / 45.0 / stage
                    hits = [NailHitR(i + 1, 20.0 + 10 * i, p[0] + bias + rng.normal(0, 0.006),
                                     p[1] + rng.normal(0, 0.006))
                            for i, p in enumerate(planned) if (i + seed) % 5]  # fmt: skip
                    res = nail_results(planned, hits, mission.shingle)
                    rows = [RecordNailRow(**n.as_row(), x_cmd=float(c[0]), y_cmd=float(c[1]))
                            for n, c in zip(res, planned, strict=True)]  # fmt: skip
                    crashed = slope == 45.0 and gains == "set2" and stage == 2 and seed == 1
                    records[fid] = _record(fid, cond, stage, seed, rows, crashed)
    finish_campaign(records, d)
    return d
