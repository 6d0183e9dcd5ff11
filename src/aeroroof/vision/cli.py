"""Subcommands ``aeroroof dataset`` (labelled renders) and ``aeroroof detect`` (one image).

:func:`add_vision_parsers` adds both to the main CLI; each sets ``func(args, console) ->
int``. Bad input (an unreadable or wrong-sized image, an existing output) is a ConfigError:
exit code 2 and one message.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from rich.console import Console

from aeroroof.config.errors import ConfigError

__all__ = ["add_vision_parsers", "draw_detection", "photo_camera"]

#: Smallest image side ``detect`` takes (px).
MIN_PHOTO_PX = 64
#: The default camera's horizontal field of view as a pinhole (deg): 2 atan(640 / 600).
DEFAULT_HFOV_DEG = 93.7


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"got {text[:50]!r}: expected a whole number >= 1")
    return n


VISION_INSTALL = "pip install 'aeroroof[vision]'"
"""The command that installs the camera's renderer and the detector."""


def _require_vision(simulator: bool) -> None:
    """Import OpenCV (and the simulator), or say which extra installs them (exit 2)."""
    import importlib

    if simulator:
        from aeroroof.extras import require_simulator

        require_simulator()
    try:
        importlib.import_module("cv2")
    except ModuleNotFoundError as err:
        if err.name != "cv2":
            raise
        raise ConfigError(
            f"OpenCV is not installed (no module named 'cv2'); install it with: {VISION_INSTALL}"
        ) from None


def _hfov(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not 10.0 <= v <= 170.0:
        raise argparse.ArgumentTypeError(f"got {text[:50]!r}: expected degrees, 10 to 170")
    return v


def _camera(binning: int) -> Any:
    from aeroroof.vision.camera import CameraConfig

    cam = CameraConfig()
    return cam if binning == 1 else cam.binned(binning)


def _cmd_dataset(args: argparse.Namespace, console: Console) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    from aeroroof.config.vision_scene import VisionSceneConfig
    from aeroroof.vision.dataset import write_dataset

    _require_vision(simulator=True)
    out: Path = args.output
    if out.exists() and any(out.iterdir()) and not args.force:
        raise ConfigError(f"{out}: exists and is not empty (use --force to write into it)")
    cam = _camera(args.binning)
    with Progress(
        TextColumn("[bold]dataset[/bold]"), BarColumn(), MofNCompleteColumn(), console=console
    ) as bar:
        task = bar.add_task("", total=args.count)
        names = write_dataset(
            out,
            args.count,
            args.seed,
            cam,
            tags=args.tags,
            mission_path=args.mission,
            progress=lambda n: bar.advance(task, n),
            scene=VisionSceneConfig(kind=args.scene),
        )
    console.print(f"aeroroof dataset: wrote {len(names)} samples to {out}")
    return 0


def draw_detection(img: Any, det: Any, sm: Any, cam: Any) -> Any:
    """Draw the detection (outline, cutouts, sealant, axes) on a BGR copy of ``img``."""
    import cv2
    import numpy as np

    out = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img.copy()
    if not det.ok:
        cv2.putText(out, f"no fix: {det.reason.value}", (10, 30), cv2.FONT_HERSHEY_SIMPLEX,
                    0.6, (0, 0, 255), 2)  # fmt: skip
        return out
    p = det.pose
    rvec, _ = cv2.Rodrigues(p.R_M2C)
    K, dist = cam.K(), cam.dist()

    def proj(pts: Any) -> Any:
        uv, _ = cv2.projectPoints(np.asarray(pts, float), rvec, p.t_M2C, K, dist)
        return np.rint(uv.reshape(-1, 1, 2)).astype(np.int32)

    cv2.polylines(out, [proj(sm.outline_S)], True, (0, 255, 0), 1)
    for c in sm.cutouts_S:
        cv2.polylines(out, [proj(c)], True, (255, 128, 0), 1)
    if det.sealant_x_m is not None:
        L = sm.corners_S[1, 1]
        for x in det.sealant_x_m:
            cv2.polylines(out, [proj([[x, 0.0, 0.0], [x, L, 0.0]])], False, (0, 200, 255), 1)
    cv2.drawFrameAxes(out, K, dist, rvec, p.t_M2C, 0.1)
    for u, v in np.asarray(det.points_px):
        cv2.circle(out, (round(u), round(v)), 3, (0, 0, 255), 1)
    s = p.sigma_t_m() * 1e3
    text = (f"{det.mode}: t = {p.t_M2C[0]:.3f} {p.t_M2C[1]:.3f} {p.t_M2C[2]:.3f} m, "
            f"sigma {s[0]:.1f} {s[1]:.1f} {s[2]:.1f} mm, rms {p.rms_px:.2f} px")  # fmt: skip
    cv2.putText(out, text, (10, 25), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 255, 0), 1)
    return out


def photo_camera(width: int, height: int, hfov_deg: float) -> Any:
    """Return an ideal pinhole camera of ``width x height`` px and ``hfov_deg`` across."""
    import math

    from aeroroof.vision.camera import CameraConfig

    base = CameraConfig()
    f_px = width / 2 / math.tan(math.radians(hfov_deg) / 2)
    return base.model_copy(
        update={
            "width_px": width,
            "height_px": height,
            "pixel_size_m": base.focal_length_m / f_px,
            "principal_offset_px": (0.0, 0.0),
            "distortion": (0.0, 0.0, 0.0, 0.0, 0.0),
        }
    )


def _cmd_detect(args: argparse.Namespace, console: Console) -> int:
    _require_vision(simulator=False)
    import cv2
    import numpy as np

    from aeroroof.config.loader import load_mission
    from aeroroof.vision.detect import detect_shingle, detect_tags
    from aeroroof.vision.shingle import shingle_model

    path: Path = args.image
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED) if path.is_file() else None
    if img is None or img.dtype != np.uint8 or img.ndim not in (2, 3):
        raise ConfigError(f"{path}: not a readable 8-bit image (PNG, JPEG, ...)")
    if img.ndim == 3 and img.shape[2] == 4:
        img = cv2.cvtColor(img, cv2.COLOR_BGRA2BGR)
    cam = _camera(args.binning)
    label = path.with_suffix(".json")
    if label.is_file():  # a dataset render: its own intrinsics
        from aeroroof.vision.camera import CameraConfig

        index = label.parent / "index.json"
        if index.is_file():
            cam = CameraConfig.model_validate(json.loads(index.read_text())["camera"])
    if img.shape[:2] != (cam.height_px, cam.width_px):
        if min(img.shape[:2]) < MIN_PHOTO_PX:
            raise ConfigError(f"{path}: {img.shape[1]}x{img.shape[0]} px is too small")
        cam = photo_camera(img.shape[1], img.shape[0], args.hfov_deg)
        console.print(
            f"aeroroof detect: {img.shape[1]}x{img.shape[0]} px is not the camera's size: an "
            f"ideal pinhole of {args.hfov_deg:g} deg across, no distortion, is assumed"
        )
    sm = shingle_model(load_mission(args.mission).shingle)
    det = (detect_tags if args.tags else detect_shingle)(img, cam, sm)
    if det.pose is not None:
        t = det.pose.t_M2C
        s = det.pose.sigma_t_m() * 1e3
        console.print(
            f"aeroroof detect: fix ({det.mode}): shingle at {t[0]:.4f} {t[1]:.4f} {t[2]:.4f} m "
            f"in C, sigma {s[0]:.2f} {s[1]:.2f} {s[2]:.2f} mm, rms {det.pose.rms_px:.2f} px"
        )
    else:
        why = det.reason.value if det.reason is not None else "unknown"
        console.print(f"aeroroof detect: no fix: {why}")
    if args.output is not None:
        cv2.imwrite(str(args.output), draw_detection(img, det, sm, cam))
        console.print(f"aeroroof detect: drew {args.output}")
    return 0


def add_vision_parsers(subparsers: Any) -> None:
    """Add ``dataset`` and ``detect``."""
    p = subparsers.add_parser(
        "dataset",
        help="write labelled camera renders of the shingle (for training learned detectors)",
        description=(
            "Render N camera images of the target shingle (OV9281-class camera, lens "
            "distortion, motion blur, shot and read noise) at slopes 0-45 deg, 0.5-1.5 m, in "
            "each lighting case (sun_high, sun_low, overcast), offscreen on the CPU. Writes "
            "NNNNNN.png and NNNNNN.json (camera pose, intrinsics, shingle corners and cutouts "
            "in pixels) per sample and index.json."
        ),
    )
    p.add_argument("-o", "--output", type=Path, required=True, metavar="DIR", help="output folder")
    p.add_argument("--count", type=_positive_int, default=20, metavar="N",
                   help="samples (default 20)")  # fmt: skip
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default 0)")
    p.add_argument("--tags", action="store_true", help="mark the deck with AprilTags (36h11)")
    p.add_argument("--binning", type=_positive_int, default=1, metavar="B",
                   help="render at 1/B resolution (default 1: 1280x800)")  # fmt: skip
    p.add_argument("--mission", default=None, metavar="MISSION.yaml",
                   help="mission file (default: the bundled one); slopes are set")  # fmt: skip
    p.add_argument("--scene", choices=("roof", "lone"), default="roof",
                   help="roof: the shingle among its courses below and neighbours (labelled "
                   "too; default); lone: alone on the deck")  # fmt: skip
    p.add_argument("--force", action="store_true", help="write into a non-empty folder")
    p.set_defaults(func=_cmd_dataset)

    p = subparsers.add_parser(
        "detect",
        help="find the shingle in an image and its pose; draw what was found",
        description=(
            "Run the classical shingle detector (or --tags: the AprilTag mode) on IMAGE, a "
            "camera image of the default camera's size, a dataset render (its index.json "
            "gives the camera) or a photograph (an undistorted pinhole of --hfov-deg). Prints "
            "the shingle's pose in the camera frame with its standard deviations, or 'no fix' "
            "with the reason (both exit 0). Bad input: exit 2."
        ),
    )
    p.add_argument("image", type=Path, metavar="IMAGE", help="image file")
    p.add_argument("-o", "--output", type=Path, default=None, metavar="OUT.png",
                   help="draw the detection into this image")  # fmt: skip
    p.add_argument("--tags", action="store_true", help="AprilTag (fiducial) mode")
    p.add_argument("--binning", type=_positive_int, default=1, metavar="B",
                   help="the image is the camera at 1/B resolution (default 1)")  # fmt: skip
    p.add_argument("--hfov-deg", type=_hfov, default=DEFAULT_HFOV_DEG, metavar="DEG",
                   help="an image of another size (a photograph): its horizontal field of view "
                   f"as an undistorted pinhole (deg, default {DEFAULT_HFOV_DEG})")  # fmt: skip
    p.add_argument("--mission", default=None, metavar="MISSION.yaml",
                   help="mission file with the shingle (default: the bundled one)")  # fmt: skip
    p.set_defaults(func=_cmd_detect)
