"""The HTML report of a run directory: self-contained, with the images and the numbers."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from aeroroof.analysis.errors import NailHitR, nail_results, summarize_errors
from aeroroof.analysis.flight_plots import plot_nails_on_shingle, plot_path_3d, plot_tracking
from aeroroof.analysis.html import html_image, html_table
from aeroroof.analysis.rundir import (
    RunDirError,
    read_nails_csv,
    write_events_jsonl,
    write_nails_csv,
    write_telemetry_parquet,
)
from aeroroof.config.loader import ConfigError, load_mission
from aeroroof.guidance.export import write_plan_json
from aeroroof.guidance.plan import plan_mission
from aeroroof.report import write_report

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
RATE_HZ = 50.0


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A synthetic run: the planned trajectory flown with a 2 cm lag, nail 3 not fired."""
    d = tmp_path_factory.mktemp("run")
    mission = load_mission(None, 30.0)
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
    hits = [NailHitR(i + 1, 30.0 + 20 * i, p[0] + dx, p[1] + dy)
            for i, (p, dx, dy) in enumerate(zip(planned, (0.004, -0.012, 0, 0.041),
                                                (0.006, 0.0, 0, -0.0131), strict=True))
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
    plot_tracking(tel, d / "tracking.png")
    plot_nails_on_shingle(mission, nails, d / "nails.png")
    plot_path_3d(mission, tel, d / "path3d.png", nails)
    return d


def test_report_is_self_contained_with_images_and_numbers(run_dir: Path) -> None:
    out = write_report(run_dir)
    assert out == run_dir / "report.html"
    text = out.read_text()
    uris = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)
    assert len(uris) == 3
    for u in uris:
        assert base64.b64decode(u).startswith(PNG_MAGIC)
    embedded = {base64.b64decode(u) for u in uris}
    assert (run_dir / "nails.png").read_bytes() in embedded
    assert not re.search(r"https?://", text)
    assert "<script" not in text and "<link" not in text
    nails = read_nails_csv(run_dir / "nails.csv")
    for n in nails:
        assert f"{n.x_d:.4f}" in text
        if n.fired:
            assert f"{n.x_a:.4f}" in text and f"{n.y_a:.4f}" in text
            assert f"{n.e_h * 1000:.1f}" in text and f"{n.e_v * 1000:.1f}" in text
    # nail 4 went 41 mm up the slope: above the tar line, so out of band and marked bad
    assert nails[3].below_tar_line is False
    assert text.count('<tr class="bad">') == 1 and text.count('<tr class="good">') == 2
    assert "-41.0" in text  # e_v = x_d - x_a = -41 mm


def test_report_to_another_file_and_bad_dirs(run_dir: Path, tmp_path: Path) -> None:
    out = write_report(run_dir, tmp_path / "sub" / "r.html")
    assert out.is_file() and out.stat().st_size > 10_000
    with pytest.raises(RunDirError, match="not a run directory"):
        write_report(tmp_path / "nope")
    (tmp_path / "camp" / "results").mkdir(parents=True)
    # a folder that looks like a campaign but has no campaign.yaml is refused clearly
    with pytest.raises(ConfigError, match="not a campaign folder"):
        write_report(tmp_path / "camp")


def test_building_blocks_escape_and_embed() -> None:
    t = html_table([{"a": "<b>", "b": 1.23456, "c": None}], caption="x & y")
    assert "&lt;b&gt;" in t and "1.2346" in t and "x &amp; y" in t and "\u2013" in t
    img = html_image(PNG_MAGIC + b"rest", 'alt "q"')
    assert "data:image/png;base64," + base64.b64encode(PNG_MAGIC + b"rest").decode() in img
    assert "&quot;q&quot;" in img
