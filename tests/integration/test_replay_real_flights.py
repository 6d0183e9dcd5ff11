"""Real flights replay too: `analyze` and `fly` run directories, posed from mocap or estimate.

The directories are written by the project's own code: ``analyze_flight`` on a PX4 log (and a
Motive CSV) made by :mod:`support.writers`, and :func:`aeroroof.flight.record.write_run` with
``backend='mavlink'`` (what ``fly`` calls) by :mod:`support.replay_runs`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aeroroof.analysis.analyze import analyze_flight
from aeroroof.analysis.rundir import read_run_dir
from aeroroof.config.loader import load_mission
from aeroroof.guidance.plan import plan_mission
from aeroroof.replay.cameras import CameraName
from aeroroof.replay.frames import FrameRenderer
from aeroroof.replay.mcap_writer import write_mcap
from aeroroof.replay.track import PoseSource, read_track
from support.lagged_flight import write_lagged_flight
from support.replay_runs import write_hover_run

OFFSET_S = 40.0  # the autopilot booted 40 s before the Motive take started
RATE_HZ = 10.0
T_FIRE_LOG = 12.5  # the first nail's time on the log's clock (s), from the measured file


@pytest.fixture(scope="module")
def analyzed(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The planned 30 deg mission 'flown' with a 0.2 s lag, logged by PX4 and Motive, analysed."""
    d = tmp_path_factory.mktemp("real")
    mission = load_mission(None, 30.0)
    plan = plan_mission(mission)
    log, mocap = write_lagged_flight(d, plan, 50.0, RATE_HZ, OFFSET_S)
    p = mission.shingle.nail_points_R()
    nails = d / "measured.csv"
    nails.write_text(f"nail,x_a,y_a,t_fire\n1,{p[0][0] - 0.01:.4f},{p[0][1]:.4f},"
                     f"{OFFSET_S + T_FIRE_LOG}\n")  # fmt: skip
    est_dir, mocap_dir = d / "est", d / "mocap"
    analyze_flight(log, est_dir, None, nails, mission)
    analyze_flight(log, mocap_dir, mocap, nails, mission, mocap_body="octo")
    return {"est": est_dir, "mocap": mocap_dir}


def test_analyze_without_mocap_is_posed_from_the_estimate(analyzed: dict[str, Path]) -> None:
    run = read_run_dir(analyzed["est"])
    tr = read_track(analyzed["est"])
    assert tr.pose_source == PoseSource.ESTIMATE and tr.backend == "log"
    tel = run.telemetry
    ok = np.isfinite(tel["est_x"])
    assert np.allclose(tr.p_G, np.column_stack([tel["est_x"], tel["est_y"], tel["est_z"]])[ok])
    assert tr.mission.roof == run.mission.roof  # the roof from the mission file
    n1 = tr.nails[0]
    assert n1.t_fire == pytest.approx(OFFSET_S + T_FIRE_LOG)
    assert tr.nails_driven(n1.t_fire - 1e-6) == 0 and tr.nails_driven(n1.t_fire) == 1
    assert all(not np.isfinite(n.t_fire) for n in tr.nails[1:])  # not measured: not driven


def test_analyze_with_mocap_is_posed_from_the_mocap_and_renders(
    analyzed: dict[str, Path], tmp_path: Path
) -> None:
    run = read_run_dir(analyzed["mocap"])
    tr = read_track(analyzed["mocap"])
    assert tr.pose_source == PoseSource.MOCAP
    tel = run.telemetry
    ok = np.isfinite(np.column_stack([tel[c] for c in ("x", "y", "z", "roll", "pitch", "yaw")]))
    assert np.allclose(tr.p_G, np.column_stack([tel["x"], tel["y"], tel["z"]])[ok.all(axis=1)])
    with FrameRenderer(tr, CameraName.SIDE, 96, 64, overlay=False) as fr:
        seg = fr.segmentation(tr.t0 + 20.0)
        assert np.isin(seg, fr.rm.vehicle_geoms).sum() > 5  # the vehicle is in the picture
    counts = write_mcap(tr, tmp_path / "r.mcap")
    assert counts["/truth"] == len(tr.t) and counts["/estimate"] > 0


def test_fly_directory_is_posed_from_the_estimate(tmp_path: Path) -> None:
    d = write_hover_run(tmp_path / "fly", backend="mavlink")
    run = read_run_dir(d)
    assert "x" not in run.telemetry and run.summary["backend"] == "mavlink"
    tr = read_track(d)
    assert tr.pose_source == PoseSource.ESTIMATE
    tel = run.telemetry
    assert np.array_equal(tr.p_G, np.column_stack([tel["est_x"], tel["est_y"], tel["est_z"]]))
    assert not np.isfinite(tr.truth_G).any()
    counts = write_mcap(tr, tmp_path / "f.mcap")
    assert "/truth" not in counts and counts["/estimate"] == len(tr.t)


def test_repeated_time_stamps_keep_the_first_row_and_backwards_is_refused(tmp_path: Path) -> None:
    from aeroroof.analysis.rundir import (
        RunDirError,
        read_telemetry_parquet,
        write_telemetry_parquet,
    )

    d = write_hover_run(tmp_path / "fly", backend="mavlink")
    tel = read_telemetry_parquet(d / "telemetry.parquet")
    n0 = len(tel["t"])
    dup = {k: np.insert(v, 10, v[10]) for k, v in tel.items()}  # row 10 twice
    dup["est_x"][11] += 5.0  # the repeat says something else: it is not drawn
    write_telemetry_parquet(dup, d / "telemetry.parquet")
    tr = read_track(d)
    assert len(tr.t) == n0 and np.array_equal(tr.p_G[:, 0], tel["est_x"])
    back = {k: v.copy() for k, v in tel.items()}
    back["t"][20] = back["t"][18]
    write_telemetry_parquet(back, d / "telemetry.parquet")
    with pytest.raises(RunDirError, match="goes back in time at row 20"):
        read_track(d)
