"""`aeroroof replay` on the command line: outputs, the poster, the rrd, and bad input (exit 2)."""

from __future__ import annotations

import sys
from pathlib import Path

import av
import pytest
from PIL import Image

from aeroroof.campaign.spec import builtin_campaign, builtin_mission_path
from aeroroof.cli import main
from aeroroof.replay.deps import ExtraMissingError, require
from aeroroof.replay.files import MCAP_FILE, POSTER_FILE, RRD_FILE, VIDEO_FILE
from aeroroof.replay.poster import POSTER_FRAME_S, POSTER_SIZE, poster_times, write_poster
from aeroroof.replay.track import read_track
from support.replay_runs import FIRE_T, write_hover_run

MAX_POSTER_BYTES = 2_000_000


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_hover_run(tmp_path_factory.mktemp("hover"))


def test_video_mcap_and_rrd_in_one_call(run_dir: Path, tmp_path: Path) -> None:
    video, mcap, rrd = tmp_path / VIDEO_FILE, tmp_path / MCAP_FILE, tmp_path / RRD_FILE
    argv = ["replay", str(run_dir), "--video", str(video), "--camera", "all", "--size", "128x96"]
    argv += ["--fps", "4", "--speed", "4", "--mcap", str(mcap), "--rrd", str(rrd)]
    rc = main(argv)
    assert rc == 0
    with av.open(str(video)) as c:
        s = c.streams.video[0]
        n = sum(1 for _ in c.decode(s))
        assert (s.width, s.height) == (128, 96)
    assert n == 5  # 4 s * 4 fps / 4x, plus the first frame
    assert mcap.read_bytes()[:8] == b"\x89MCAP0\r\n"  # the MCAP magic
    assert rrd.read_bytes()[:4] == b"RRF2" and rrd.stat().st_size > 1000  # rerun's file magic
    assert not list(tmp_path.glob(".*.partial"))


def _one_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    msgs = [line for line in err if "error:" in line]
    assert len(msgs) == 1 and "Traceback" not in "\n".join(err), err
    return msgs[0]


@pytest.mark.parametrize(
    ("argv", "names"),
    [
        (["{missing}", "--video", "{out}"], ["missing", "no such folder"]),
        (["{empty}", "--video", "{out}"], ["empty", "not a run directory"]),
        (["{run}", "--video", "{out}", "--size", "640x481"], ["--size", "640x481", "even"]),
        (["{run}", "--video", "{out}", "--size", "big"], ["--size", "'big'", "WxH"]),
        (["{run}", "--video", "{out}", "--fps", "0"], ["--fps", "'0'", "positive"]),
        (["{run}", "--video", "{out}", "--fps", "-3"], ["--fps", "'-3'", "positive"]),
        (["{run}", "--video", "{out}", "--speed", "0"], ["--speed", "'0'", "positive"]),
        (["{run}", "--video", "{out}", "--camera", "top"], ["--camera", "'top'", "chase"]),
        (["{run}", "--video", "{tmp}/x.avi"], ["--video", "x.avi", ".mp4"]),
        (["{run}", "--mcap", "{tmp}/nofolder/x.mcap"], ["--mcap", "does not exist"]),
        (["{run}"], ["nothing to write", "--video"]),
    ],
)
def test_bad_input_exits_2_with_one_message(
    run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str],
    names: list[str],
) -> None:  # fmt: skip
    (tmp_path / "empty").mkdir()
    subs = {"missing": tmp_path / "missing", "empty": tmp_path / "empty", "run": run_dir,
            "out": tmp_path / "o.mp4", "tmp": tmp_path}  # fmt: skip
    code = None
    try:
        code = main(["replay", *(a.format(**subs) for a in argv)])
    except SystemExit as e:  # argparse's errors
        code = e.code
    assert code == 2
    msg = _one_error(capsys)
    for n in names:
        assert n in msg, msg
    assert not (tmp_path / "o.mp4").exists()


def test_rrd_without_rerun_says_which_extra(
    run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:  # fmt: skip
    monkeypatch.setitem(sys.modules, "rerun", None)  # as if not installed
    assert main(["replay", str(run_dir), "--rrd", str(tmp_path / "x.rrd")]) == 2
    msg = _one_error(capsys)
    assert "--rrd" in msg and "aeroroof[rrd]" in msg
    with pytest.raises(ExtraMissingError, match=r"aeroroof\[replay\]"):
        require("rerun", "replay", "--video")


def test_poster_is_small_and_shows_the_nail(run_dir: Path, tmp_path: Path) -> None:
    tr = read_track(run_dir)
    ts = poster_times(tr)
    n = write_poster(tr, tmp_path / POSTER_FILE)
    assert n == ts.size and abs(ts.size * POSTER_FRAME_S - 10.0) < 1e-9  # ~10 s
    assert (tmp_path / POSTER_FILE).stat().st_size < MAX_POSTER_BYTES
    with Image.open(tmp_path / POSTER_FILE) as im:
        assert im.size == POSTER_SIZE and im.is_animated
        shown_ms = 0  # PIL merges repeated frames (the hover) and adds up their durations
        for k in range(im.n_frames):
            im.seek(k)
            shown_ms += im.info["duration"]
    assert shown_ms == pytest.approx(n * POSTER_FRAME_S * 1000)
    assert (ts[:-1] <= ts[1:]).all()
    near = ((ts > FIRE_T - 1.6) & (ts < FIRE_T + 0.6)).sum()
    assert near >= 0.7 * ts.size  # most of it around the fire, the rest over the flight


def test_run_media_are_written_under_the_contract_names(tmp_path: Path) -> None:
    """What `simulate --video` adds to its run directory (here on the 4 s run)."""
    from rich.console import Console

    from aeroroof.replay.cli import render_run_media

    d = write_hover_run(tmp_path / "run")
    paths = render_run_media(d, Console(quiet=True))
    assert paths == {
        "video": d / "replay.mp4", "poster": d / "replay_poster.gif", "mcap": d / "replay.mcap",
    }  # fmt: skip
    assert paths["mcap"].read_bytes()[:8] == b"\x89MCAP0\r\n"
    with av.open(str(paths["video"])) as c:
        s = c.streams.video[0]
        assert (s.width, s.height, float(s.average_rate)) == (640, 480, 30.0)
        assert sum(1 for _ in c.decode(s)) == 4 * 30 + 1


@pytest.mark.slow
def test_simulate_video_writes_the_replay_into_the_run_directory(tmp_path: Path) -> None:
    """A whole flight rendered: the reliability campaign's one-nail mission (~22 s simulated,
    ~660 frames; the paper's four-nail flight is ~100 s, 3,100 frames, and took 5x longer)."""
    out = tmp_path / "run"
    mission = builtin_mission_path(builtin_campaign("reliability"))
    argv = ["simulate", str(mission), "--world", "ideal", "--no-plots", "--video", "-o", str(out)]
    assert main(argv) == 0
    tr = read_track(out)
    with av.open(str(out / VIDEO_FILE)) as c:
        n = sum(1 for _ in c.decode(video=0))
    assert abs(n - tr.duration * 30) <= 1
    assert (out / POSTER_FILE).stat().st_size < MAX_POSTER_BYTES
    assert (out / MCAP_FILE).is_file()


def test_lean_core_writes_the_mcap_and_explains_the_video(run_dir: Path, tmp_path: Path) -> None:
    """Without the simulator (MuJoCo, numba): --mcap works, --video says what to install."""
    from test_lean_core import core_cli  # the lean-core test's runner: simulator unimportable

    r = core_cli("replay", str(run_dir), "--mcap", str(tmp_path / "x.mcap"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "x.mcap").stat().st_size > 1000
    r = core_cli("replay", str(run_dir), "--video", str(tmp_path / "x.mp4"), cwd=tmp_path)
    assert r.returncode == 2 and "aeroroof[sim]" in r.stderr and "Traceback" not in r.stderr
