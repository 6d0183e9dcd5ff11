"""``aeroroof replay RUN_DIR --video OUT.mp4 | --mcap OUT.mcap | --rrd OUT.rrd``.

Also :func:`render_run_media`, what ``simulate --video`` calls at the end of a flight: the
run directory's ``replay.mp4``, ``replay_poster.gif`` and ``replay.mcap``
(:mod:`aeroroof.replay.files`).
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from aeroroof.cliargs import positive_float
from aeroroof.config.errors import ConfigError
from aeroroof.outdir import check_output_file
from aeroroof.replay.files import MCAP_FILE, POSTER_FILE, VIDEO_FILE
from aeroroof.replay.options import CameraName

__all__ = ["add_replay_parser", "render_run_media", "video_size"]

#: Frame sizes allowed (pixels): even (H.264 in yuv420p halves the colour planes), at least
#: 32 and at most 3840 x 2160 (4K UHD).
SIZE_MIN_PX = 32
SIZE_MAX = (3840, 2160)
#: Frame rates allowed (frames per second of video).
FPS_MAX = 240.0
_SIZE_RE = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")


def video_size(text: str) -> tuple[int, int]:
    """Parse ``--size WxH`` (even W, H in [32, 3840] x [32, 2160]); argparse's type."""
    m = _SIZE_RE.match(text)
    allowed = (
        f"expected WxH in pixels, both even, W in [{SIZE_MIN_PX}, {SIZE_MAX[0]}], "
        f"H in [{SIZE_MIN_PX}, {SIZE_MAX[1]}] (e.g. 640x480)"
    )
    if not m:
        raise argparse.ArgumentTypeError(f"got {text!r}: {allowed}")
    w, h = int(m.group(1)), int(m.group(2))
    ok = SIZE_MIN_PX <= w <= SIZE_MAX[0] and SIZE_MIN_PX <= h <= SIZE_MAX[1]
    if not ok or w % 2 or h % 2:
        raise argparse.ArgumentTypeError(f"got {text!r}: {allowed}")
    return w, h


def _fps(text: str) -> float:
    x = positive_float(text)
    if x > FPS_MAX:
        raise argparse.ArgumentTypeError(f"got {text!r}: must be in (0, {FPS_MAX:g}]")
    return x


def _progress(console: Console, what: str) -> Progress:
    return Progress(
        TextColumn(f"[bold]{what}[/bold]"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("frames"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )


def _bar(bar: Progress, total: int) -> Callable[[int, int], None]:
    task = bar.add_task("", total=total)

    def update(done: int, n: int) -> None:
        bar.update(task, completed=done, total=n)

    return update


def _check_out(path: Path, option: str, suffix: str) -> None:
    check_output_file(path, option)
    if path.suffix.lower() != suffix:
        raise ConfigError(f"{option} {path}: expected a file name ending in {suffix}")


def _check_run_dir(path: Path) -> None:
    from aeroroof.analysis.rundir import TELEMETRY_FILE

    if path.is_dir() and not (path / TELEMETRY_FILE).is_file():
        raise ConfigError(
            f"RUN_DIR {path}: not a run directory (no {TELEMETRY_FILE}); expected a folder "
            "written by aeroroof simulate, demo, fly or analyze"
        )


def render_run_media(run_dir: Path, console: Console) -> dict[str, Path]:
    """Write ``run_dir``'s replay files: the video (chase, 30 fps, 640x480), poster and MCAP.

    Returns
    -------
    dict of str to Path
        ``{"video": .../replay.mp4, "poster": .../replay_poster.gif, "mcap": .../replay.mcap}``.
    """
    from aeroroof.extras import require_simulator

    require_simulator()
    from aeroroof.replay.mcap_writer import write_mcap
    from aeroroof.replay.poster import poster_times, write_poster
    from aeroroof.replay.track import read_track
    from aeroroof.replay.video import VideoOptions, frame_times, write_video

    track = read_track(run_dir)
    opts = VideoOptions()
    n = len(frame_times(track.t0, track.duration, opts.fps, opts.speed))
    with _progress(console, f"rendering {VIDEO_FILE}") as bar:
        write_video(track, run_dir / VIDEO_FILE, opts, _bar(bar, n))
    with _progress(console, f"rendering {POSTER_FILE}") as bar:
        write_poster(track, run_dir / POSTER_FILE, _bar(bar, len(poster_times(track))))
    write_mcap(track, run_dir / MCAP_FILE)
    return {
        "video": run_dir / VIDEO_FILE,
        "poster": run_dir / POSTER_FILE,
        "mcap": run_dir / MCAP_FILE,
    }


def _cmd_replay(args: argparse.Namespace, console: Console) -> int:
    if args.video is None and args.mcap is None and args.rrd is None:
        raise ConfigError(
            "nothing to write: give --video OUT.mp4, --mcap OUT.mcap or --rrd OUT.rrd"
        )
    for path, option, suffix in (
        (args.video, "--video", ".mp4"),
        (args.mcap, "--mcap", ".mcap"),
        (args.rrd, "--rrd", ".rrd"),
    ):
        if path is not None:
            _check_out(path, option, suffix)
    if args.rrd is not None:
        from aeroroof.replay.deps import require

        require("rerun", "rrd", "--rrd")
    if args.video is not None:
        from aeroroof.extras import require_simulator
        from aeroroof.replay.deps import require

        require_simulator()
        require("av", "replay", "--video")
    from aeroroof.replay.track import read_track

    _check_run_dir(args.run_dir)
    track = read_track(args.run_dir)
    console.print(
        f"{args.run_dir}: {track.duration:.2f} s of flight, {len(track.t)} samples, "
        f"pose from the {track.pose_source}, {sum(math.isfinite(n.t_fire) for n in track.nails)}"
        f"/{len(track.nails)} nails driven"
    )
    if args.mcap is not None:
        from aeroroof.replay.mcap_writer import write_mcap

        counts = write_mcap(track, args.mcap)
        console.print(
            f"wrote {args.mcap} ({sum(counts.values())} messages on {len(counts)} topics)"
        )
    if args.rrd is not None:
        from aeroroof.replay.rrd_writer import write_rrd

        write_rrd(track, args.rrd)
        console.print(f"wrote {args.rrd}")
    if args.video is not None:
        from aeroroof.replay.video import VideoOptions, frame_times, write_video

        w, h = args.size
        opts = VideoOptions(CameraName(args.camera), args.fps, w, h, args.speed)
        n = len(frame_times(track.t0, track.duration, opts.fps, opts.speed))
        with _progress(console, f"rendering {args.video.name}") as bar:
            write_video(track, args.video, opts, _bar(bar, n))
        console.print(
            f"wrote {args.video} ({n} frames, {w}x{h} at {opts.fps:g} fps, {opts.camera} camera, "
            f"speed {opts.speed:g}x)"
        )
    return 0


def add_replay_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``aeroroof replay RUN_DIR [--video OUT.mp4 ...] [--mcap OUT.mcap] [--rrd OUT.rrd]``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The command line's sub-command parsers.

    Returns
    -------
    argparse.ArgumentParser
        The ``replay`` parser.
    """
    p = subparsers.add_parser(
        "replay",
        help="replay a run directory as a video (MP4), for Foxglove (MCAP) or rerun (RRD)",
        description=(
            "Replay a recorded flight (a run directory of `aeroroof simulate`, `fly` or "
            "`analyze`). --video draws it with MuJoCo's offscreen renderer (EGL, or OSMesa; "
            "MUJOCO_GL chooses when set): the simulator's model of the vehicle and tool posed "
            "from the recorded state (truth in simulation; motion capture, else the autopilot's "
            "estimate, for a real flight), the tool's slide, the deck and the shingle with its "
            "shingle line (red) and tar line (black) from the mission, the nails as they are "
            "driven and the contact force as an arrow (yellow), with time, state and nail "
            "number; H.264 MP4. --mcap writes the flight for Foxglove (frame transforms, a 3D "
            "scene, setpoint/estimate/truth poses, tool force, state transitions and events "
            "as logs); --rrd for rerun (the 'rrd' extra). Bad input ends with exit code 2 and "
            "one message."
        ),
    )
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run directory to replay")
    p.add_argument("--video", type=Path, metavar="OUT.mp4", help="write an H.264 MP4 video")
    p.add_argument(
        "--camera",
        choices=[c.value for c in CameraName],
        default=CameraName.CHASE.value,
        help="chase: behind the vehicle (default); side: fixed, along the eave; tool: close "
        "to the tooltip; all: the three tiled",
    )
    p.add_argument(
        "--fps",
        type=_fps,
        default=30.0,
        metavar="N",
        help=f"video frame rate (frames per second, in (0, {FPS_MAX:g}], default 30)",
    )
    p.add_argument(
        "--size",
        type=video_size,
        default=(640, 480),
        metavar="WxH",
        help="frame size in pixels, both even (default 640x480)",
    )
    p.add_argument(
        "--speed",
        type=positive_float,
        default=1.0,
        metavar="X",
        help="seconds of flight per second of video (> 0, default 1: real time; 4: 4x faster)",
    )
    p.add_argument("--mcap", type=Path, metavar="OUT.mcap", help="write an MCAP for Foxglove")
    p.add_argument(
        "--rrd", type=Path, metavar="OUT.rrd", help="write a rerun recording (extra 'rrd')"
    )
    p.set_defaults(func=_cmd_replay)
    return p
