"""Subcommands ``aeroroof params push|verify`` and ``aeroroof preflight``.

:func:`add_params_parser` and :func:`add_preflight_parser` add them to the main CLI; each sets
``func(args, console) -> int``: 0 when everything matches or passes, 1 on a mismatch or a
failed check (a table says which), 2 for bad input (ConfigError, one message).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from aeroroof.cliargs import positive_float

__all__ = [
    "EXIT_FAILED",
    "add_fly_preflight_args",
    "add_params_parser",
    "add_preflight_parser",
    "fly_preflight_options",
    "print_checks",
]

EXIT_FAILED = 1
"""Exit code of a parameter mismatch or a failed pre-flight check."""
_UNIT_FRACTION = (0.0, 1.0)


def _connect(url_text: str, timeout_s: float) -> Any:
    from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
    from aeroroof.mavlink.ground.config import GcsConfig
    from aeroroof.mavlink.link.url import parse_url

    url = parse_url(url_text)
    return MavlinkAutopilot(url, GcsConfig(connect_timeout_s=timeout_s)).connect()


def _gains(name: str) -> Any:
    from aeroroof.config.gain_files import read_gain_set

    return read_gain_set(name)


def _thrust_press(name: str | None) -> bool:
    """Whether the gain set ``name`` presses through SET_ATTITUDE_TARGET (``press.mode``)."""
    from aeroroof.config.gain_files import read_press
    from aeroroof.executive.press_config import PressMode

    press = read_press(name) if name else None
    return press is not None and press.mode is PressMode.THRUST


def _connect_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--connect",
        required=True,
        metavar="URL",
        help="vehicle link: udpout:HOST:PORT, udpin:HOST:PORT, tcp:HOST:PORT, serial:DEVICE[:BAUD]",
    )
    p.add_argument(
        "--connect-timeout", type=positive_float, default=30.0, metavar="S",
        help="wait this long for the vehicle (s, wall)",
    )  # fmt: skip


# ---------------------------------------------------------------------------------- params
def _cmd_params(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.mavlink.ground.params import (
        ParamClient,
        detect_family,
        guid_options_row,
        push_gains,
        verify_gains,
    )

    gains = _gains(args.gains)
    thrust = _thrust_press(args.gains)
    ap = _connect(args.connect, args.connect_timeout)
    try:
        client = ParamClient(ap)
        family = detect_family(client)
        if args.action == "push":
            push_gains(client, gains, family)
        rows = verify_gains(client, gains, family)
        if thrust:  # the thrust press: GUID_OPTIONS bit 3 ORed in (push) or checked (verify)
            rows.append(guid_options_row(client, args.action == "push"))
    finally:
        ap.close()
    table = Table(title=f"aeroroof params {args.action}: {args.gains} ({family.value} names)")
    for col in ("name", "file value", "vehicle value", "ok"):
        table.add_column(col)
    for r in rows:
        vehicle = "absent" if r.vehicle_value is None else f"{r.vehicle_value:.7g}"
        table.add_row(r.name, f"{r.file_value:.7g}", vehicle, "ok" if r.ok else "MISMATCH")
    console.print(table)
    bad = sum(not r.ok for r in rows)
    console.print(f"aeroroof params {args.action}: {len(rows) - bad}/{len(rows)} match")
    return EXIT_FAILED if bad else 0


def add_params_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``params push|verify``: a gain set onto the vehicle's ArduPilot parameters."""
    p = subparsers.add_parser(
        "params",
        help="push a gain set to the vehicle's ArduPilot parameters, or verify them",
        description=(
            "push: PARAM_SET every gain of the set and read it back; verify: read them only. "
            "The vehicle's spelling is detected (PSC_POSXY_P: legacy cm names up to ArduPilot "
            "4.6; PSC_NE_POS_P: metric names of 4.7+, PSC_NE_*, PSC_D_*, WP_*) and the values "
            "converted to its units. A gain set whose press is the thrust press (aeroroof) also "
            "needs GUID_OPTIONS bit 3 (8: SET_ATTITUDE_TARGET thrust as thrust): push ORs it "
            "into the vehicle's GUID_OPTIONS, verify checks it. Prints name, file value, "
            "vehicle value, ok; exit 1 on a mismatch."
        ),
    )
    p.add_argument("action", choices=("push", "verify"), help="push and verify, or verify only")
    _connect_args(p)
    p.add_argument(
        "--gains", required=True, metavar="NAME",
        help="gain set: set1, set2, steep or a YAML file of ArduPilot (legacy) parameters",
    )  # fmt: skip
    p.set_defaults(func=_cmd_params)
    return p


# ---------------------------------------------------------------------------------- preflight
def print_checks(checks: list[Any], console: Console, title: str) -> None:
    """Print a pass/fail table of :class:`~aeroroof.mavlink.ground.preflight.Check` rows."""
    table = Table(title=title)
    for col in ("check", "result", "detail"):
        table.add_column(col)
    for c in checks:
        table.add_row(c.name, "pass" if c.passed else "FAIL", c.detail)
    console.print(table)


def _fraction(text: str) -> float:
    v = positive_float(text)
    if not _UNIT_FRACTION[0] < v <= _UNIT_FRACTION[1]:
        raise argparse.ArgumentTypeError(f"got {text!r}: expected a fraction in (0, 1]")
    return v


def _operator_prompt(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _cmd_preflight(args: argparse.Namespace, console: Console) -> int:
    from aeroroof.mavlink.ground.nailer import MavlinkNailer
    from aeroroof.mavlink.ground.preflight import PreflightOptions, run_preflight

    if args.mission is not None:
        from aeroroof.config.loader import load_mission

        load_mission(args.mission)  # bad mission: exit 2 before the link
    gains = _gains(args.gains) if args.gains else None
    stats: Path | None = args.mocap_stats
    opts = PreflightOptions(
        gains=gains,
        min_battery_fraction=args.min_battery,
        mocap_stats=stats,
        min_mocap_hz=args.min_mocap_hz,
        operator=args.operator,
        prompt=_operator_prompt,
        thrust_press=_thrust_press(args.gains),
    )
    ap = _connect(args.connect, args.connect_timeout)
    try:
        checks = run_preflight(ap, opts, MavlinkNailer(ap))
    finally:
        ap.close()
    print_checks(checks, console, "aeroroof preflight")
    failed = [c.name for c in checks if not c.passed]
    console.print(
        "aeroroof preflight: " + (f"FAILED: {', '.join(failed)}" if failed else "all checks pass")
    )
    return EXIT_FAILED if failed else 0


def add_preflight_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``preflight``: the vehicle's readiness and the nailer function test."""
    p = subparsers.add_parser(
        "preflight",
        help="check EKF, pre-arm, gains, safety parameters, battery, mocap and run the nailer "
        "function test",
        description=(
            "On a disarmed vehicle: EKF_STATUS_REPORT flags, the pre-arm state of SYS_STATUS, "
            "the gain file against the parameters (as `params verify`), the safety parameters the "
            "vehicle script's INSTALL.md sets (FS_GCS_ENABLE 1 or 5, GUID_TIMEOUT <= 0.5 s, "
            "NAIL_ENABLE 1, NAIL_EN_TMO <= 0.5 s, 0 < NAIL_PRESS_TMO <= 1 s), battery, mocap (the "
            "vehicle's vision sensor health and the bridge's measured rate from `aeroroof mocap "
            "--stats`), and the relay function test with the nailer UNLOADED or its tip clear "
            "(the switch released, so the gun cannot fire: it fires only with the tip pressed; "
            "NAILSW must read released before the TEST is sent; the vehicle script's TEST "
            "request: NAILRLY 1 then 0, NAILFIRE unchanged, NAILSW released). "
            "Prints a pass/fail table; exit 1 on a failure."
        ),
    )
    _connect_args(p)
    p.add_argument("--gains", metavar="NAME", help="verify this gain set (set1, set2, steep, YAML)")
    p.add_argument(
        "--mission", type=Path, metavar="FILE", help="mission file (validated before the link)"
    )
    p.add_argument(
        "--min-battery", type=_fraction, default=0.7, metavar="FRACTION",
        help="least battery remaining (0..1, default 0.7: a nailing flight starts near full)",
    )  # fmt: skip
    p.add_argument(
        "--mocap-stats", type=Path, metavar="FILE",
        help="the stats file of a running `aeroroof mocap --stats FILE` (its measured rate)",
    )  # fmt: skip
    p.add_argument(
        "--min-mocap-hz", type=positive_float, default=50.0, metavar="HZ",
        help="least mocap rate (Hz, default 50: ArduPilot needs 4, the nailing approach far more)",
    )  # fmt: skip
    p.add_argument(
        "--operator",
        action="store_true",
        help="also ask the operator to press and release the tip by hand; NAILSW must follow",
    )
    p.set_defaults(func=_cmd_preflight)
    return p


# ---------------------------------------------------------------------------------- fly
def add_fly_preflight_args(p: argparse.ArgumentParser) -> None:
    """Add ``fly``'s pre-flight options (the checks of ``preflight`` run before arming)."""
    p.add_argument(
        "--gains", metavar="NAME",
        help="pre-flight: verify the parameters against this gain set (as `params verify`)",
    )  # fmt: skip
    p.add_argument(
        "--mocap-stats", type=Path, metavar="FILE",
        help="pre-flight: the stats file of the running `aeroroof mocap --stats FILE`",
    )  # fmt: skip
    p.add_argument(
        "--operator", action="store_true",
        help="pre-flight: ask the operator to press and release the tip; NAILSW must follow",
    )  # fmt: skip


def fly_preflight_options(args: argparse.Namespace) -> Any:
    """Build the :class:`~aeroroof.mavlink.ground.preflight.PreflightOptions` of ``fly``.

    The battery threshold is the executive's take-off one. With ``--relay mavlink`` the
    vehicle script owns the relay, so a vehicle without it (no NAIL_* parameters) fails the
    function test: the flight could never fire. With ``--relay gpio`` the test is skipped.
    """
    from aeroroof.executive.config import ExecutiveConfig
    from aeroroof.mavlink.ground.preflight import PreflightOptions

    return PreflightOptions(
        gains=_gains(args.gains) if args.gains else None,
        min_battery_fraction=ExecutiveConfig().takeoff_battery_fraction,
        mocap_stats=args.mocap_stats,
        require_script=args.relay == "mavlink",
        operator=args.operator,
        prompt=_operator_prompt,
        thrust_press=_thrust_press(args.gains),
    )
