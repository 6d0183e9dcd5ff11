"""Pre-flight checks over MAVLink: estimate, pre-arm, gains, battery, mocap, nailer function test.

Each check gives a :class:`Check` (name, passed, detail); :func:`run_preflight` runs them all
on a connected, disarmed vehicle and returns the list in a fixed order. What each reads (what a
stock ArduPilot Copter sends):

- ``ekf``: EKF_STATUS_REPORT.flags has attitude, horizontal velocity, relative horizontal and
  absolute vertical position (:data:`EKF_REQUIRED`) and not ``EKF_UNINITIALIZED``.
- ``prearm``: SYS_STATUS. ArduPilot always marks MAV_SYS_STATUS_PREARM_CHECK present and
  enabled and sets its health bit while its pre-arm checks pass (GCS_Common.cpp); every
  enabled sensor must also be healthy.
- ``params``: the gain file read back (:func:`~aeroroof.mavlink.ground.params.verify_gains`).
- ``safety_params``: the failsafe, GUIDED and vehicle-script parameters INSTALL.md sets, each
  within its bound (:data:`~aeroroof.vehicle_script.site_params.SAFETY_RULES`; the script's only
  when the relay is the script's).
- ``battery``: SYS_STATUS/BATTERY_STATUS remaining against ``min_battery_fraction``.
- ``mocap``: a stock vehicle does not echo the vision messages it receives, nor their rate;
  what it does expose is the health of the VISION_POSITION sensor bit in SYS_STATUS
  (AP_VisualOdom is unhealthy after 300 ms without data, realism.md sec. 1). So the vehicle's
  bit says "vision arrives", and the rate comes from the ground's own bridge: ``aeroroof mocap
  --stats FILE`` writes its measured rate once a second (:mod:`aeroroof.mocap.bridge`), which
  this check reads when given (rate >= ``min_mocap_hz``, file fresher than its own age limit).
- ``guided_thrust`` (only with ``thrust_press``, a gain set whose press is the thrust press):
  GUID_OPTIONS has bit 3 (8) set, so ArduCopter takes SET_ATTITUDE_TARGET's thrust as the
  throttle (with it clear the press's thrust, ~0.4-0.6, reads as a climb rate near zero or a
  descent: the vehicle would sink into the roof), and MOT_THST_HOVER is reported in (0, 1)
  (the press scales its throttle from it).
- ``function_test``: the vehicle script's TEST request (DO_SEND_SCRIPT_MESSAGE, NAIL_MSG_ID
  20033, request 2) while disarmed, with the nailer unloaded or its tip clear (NAILSW must
  read released before the TEST is sent: the nailer fires only with the tip pressed), sent
  by the executive's own
  :class:`~aeroroof.mavlink.ground.nailer.MavlinkNailer` (one sequence for the TEST and the
  flight's ENABLEs): NAILRLY must report 1 then 0, NAILFIRE must not change and NAILSW must
  stay released; with ``operator`` the operator presses and releases the tip by hand and
  NAILSW must follow (1 then 0).
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from aeroroof.config.sim_gains import GainsConfig
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.hover import HOVER_PARAM
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.ground.params import (
    PROBE_ATTEMPTS,
    ParamClient,
    detect_family,
    verify_gains,
)
from aeroroof.mavlink.link.ardupilot import GUID_OPTIONS_THRUST_AS_THRUST, mavlink2
from aeroroof.vehicle_script.protocol import NAIL_MSG_ID, NailReport
from aeroroof.vehicle_script.site_params import SAFETY_RULES

__all__ = [
    "Check",
    "EKF_REQUIRED",
    "NAIL_MSG_ID",
    "NamedValues",
    "PreflightFailedError",
    "PreflightOptions",
    "run_preflight",
]

M = mavlink2
EKF_REQUIRED = M.EKF_ATTITUDE | M.EKF_VELOCITY_HORIZ | M.EKF_POS_HORIZ_REL | M.EKF_POS_VERT_ABS
"""EKF_STATUS_REPORT flags a flight needs (attitude, velocity, position)."""
OPERATOR_WAIT_FACTOR = 6
"""The operator gets this many ``timeout_s`` for each of the press and the release."""
NAIL_SCRIPT_PARAM = "NAIL_ENABLE"
"""A parameter the vehicle script adds: absent means no script is running."""
RATE_WAIT_S = 2.0
"""Wall time to wait after connecting for the vehicle clock rate to be measured (s)."""
RATE_POLL_S = 0.05
"""Poll period while waiting for the clock rate (s, wall)."""
_NO_MOCAP = "skipped: --localisation vision (no motion capture; the EKF's position, see ekf)"
MOCAP_STATS_MAX_AGE_S = 3.0
"""A bridge stats file older than this (s, wall) is stale: the bridge writes it every second."""


@dataclass(frozen=True)
class Check:
    """One pre-flight check's outcome.

    Attributes
    ----------
    name : str
        ``ekf``, ``prearm``, ``params``, ``battery``, ``mocap`` or ``function_test``.
    passed : bool
        It passed (a skipped check passes and says so in ``detail``).
    detail : str
        What was measured and what was expected.
    """

    name: str
    passed: bool
    detail: str


class PreflightFailedError(RuntimeError):
    """A pre-flight check failed, so the vehicle was not armed (ExitReason.PREFLIGHT_FAILED).

    Parameters
    ----------
    checks
        Every check's outcome (the failed ones have ``passed`` False).
    """

    def __init__(self, checks: list[Check]) -> None:
        self.checks = checks
        failed = [c for c in checks if not c.passed]
        super().__init__("preflight_failed: " + "; ".join(f"{c.name}: {c.detail}" for c in failed))


@dataclass(frozen=True)
class PreflightOptions:
    """What :func:`run_preflight` checks against.

    Attributes
    ----------
    gains : GainsConfig or None
        Gain file to verify (None: the params check is skipped).
    min_battery_fraction : float
        Least battery remaining (0..1).
    mocap_stats : Path or None
        The bridge's stats file (``aeroroof mocap --stats``); None: only the vehicle's bit.
    min_mocap_hz : float
        Least mocap rate the bridge must measure (Hz).
    require_script : bool
        A vehicle without the script (no NAIL_ENABLE) fails the function test; False skips it.
    operator : bool
        Ask the operator to press and release the tip (``prompt``) and check NAILSW follows.
    prompt : callable
        Shows the operator a line (and, in a terminal, waits for Enter).
    timeout_s : float
        Wall time to wait for telemetry and for each step of the function test (s).
    thrust_press : bool
        The executive may press through SET_ATTITUDE_TARGET (the gain set's ``press.mode``
        thrust): adds the ``guided_thrust`` check.
    mocap : bool
        The estimate is motion capture (check ``mocap``); False (``fly --localisation
        vision``: a roof without a mocap lab, the EKF's own position) skips it and says so.
    """

    gains: GainsConfig | None = None
    min_battery_fraction: float = 0.7
    mocap_stats: Path | None = None
    min_mocap_hz: float = 50.0
    require_script: bool = True
    operator: bool = False
    prompt: Callable[[str], None] = print
    timeout_s: float = 5.0
    thrust_press: bool = False
    mocap: bool = True


@dataclass
class NamedValues:
    """NAMED_VALUE_INT and NAMED_VALUE_FLOAT of the vehicle, as (name, value) in arrival order."""

    cond: threading.Condition = field(default_factory=threading.Condition)
    seen: list[tuple[str, float]] = field(default_factory=list)
    sys_status: M.MAVLink_sys_status_message | None = None

    def on_message(self, msg: M.MAVLink_message) -> None:
        """Receive-thread hook (:meth:`MavlinkAutopilot.on_message`)."""
        if isinstance(msg, M.MAVLink_named_value_float_message | M.MAVLink_named_value_int_message):
            name = msg.name.decode("ascii", "replace") if isinstance(msg.name, bytes) else msg.name
            with self.cond:
                self.seen.append((name.rstrip("\x00"), float(msg.value)))
                self.cond.notify_all()
        elif isinstance(msg, M.MAVLink_sys_status_message):
            with self.cond:
                self.sys_status = msg
                self.cond.notify_all()

    def latest(self, name: str) -> float | None:
        """Last value of ``name`` (None: never received)."""
        with self.cond:
            return next((v for n, v in reversed(self.seen) if n == name), None)

    def wait_for(self, pred: Callable[[], bool], timeout_s: float) -> bool:
        """Wait until ``pred()`` (called with the lock held) is true; False on timeout."""
        with self.cond:
            return self.cond.wait_for(pred, timeout_s)


def _ekf(ap: MavlinkAutopilot) -> Check:
    flags = ap._tel.ekf_flags
    if flags is None:
        return Check("ekf", False, "no EKF_STATUS_REPORT received")
    missing = EKF_REQUIRED & ~flags
    if missing or flags & M.EKF_UNINITIALIZED:
        return Check("ekf", False, f"flags 0x{flags:x}: need 0x{EKF_REQUIRED:x} set, uninit clear")
    return Check("ekf", True, f"flags 0x{flags:x}")


def _prearm(st: M.MAVLink_sys_status_message | None) -> Check:
    if st is None:
        return Check("prearm", False, "no SYS_STATUS received")
    enabled = int(st.onboard_control_sensors_enabled)
    health = int(st.onboard_control_sensors_health)
    present = int(st.onboard_control_sensors_present)
    unhealthy = enabled & ~health & ~M.MAV_SYS_STATUS_PREARM_CHECK
    if not present & M.MAV_SYS_STATUS_PREARM_CHECK:
        return Check("prearm", False, "the vehicle does not report its pre-arm state")
    if not health & M.MAV_SYS_STATUS_PREARM_CHECK:
        return Check("prearm", False, "pre-arm checks failing (see the vehicle's PreArm text)")
    if unhealthy:
        return Check("prearm", False, f"enabled sensors unhealthy: 0x{unhealthy:x}")
    return Check("prearm", True, "pre-arm checks pass, all enabled sensors healthy")


def _params(ap: MavlinkAutopilot, gains: GainsConfig | None) -> Check:
    if gains is None:
        return Check("params", True, "skipped: no --gains")
    client = ParamClient(ap)
    family = detect_family(client)
    rows = verify_gains(client, gains, family)
    bad = [r for r in rows if not r.ok]
    if bad:
        first = bad[0]
        return Check(
            "params",
            False,
            f"{len(bad)}/{len(rows)} differ ({family.value}); first {first.name}: file "
            f"{first.file_value:g}, vehicle {first.vehicle_value}",
        )
    return Check("params", True, f"{len(rows)} {family.value} parameters match")


def measured_clock_rate(ap: MavlinkAutopilot, wait_s: float = RATE_WAIT_S) -> float:
    """Return the vehicle clock's rate (vehicle s per wall s), waited for up to ``wait_s``.

    Taken as 1 (a real vehicle) when it is still not measured after ``wait_s`` (wall).
    """
    deadline = time.monotonic() + wait_s
    rate, known = ap.clock_rate()
    while not known and time.monotonic() < deadline:
        time.sleep(RATE_POLL_S)
        rate, known = ap.clock_rate()
    return rate


def _safety_params(ap: MavlinkAutopilot, script: bool) -> Check:
    """Read back the INSTALL.md safety parameters and check each against its rule."""
    client = ParamClient(ap)
    rate = measured_clock_rate(ap)
    problems: list[str] = []
    read = 0
    for rule in SAFETY_RULES:
        if rule.script and not script:
            continue
        value = client.read(rule.name, PROBE_ATTEMPTS)
        if value is None:
            problems.append(f"{rule.name} not reported (allowed: {rule.allowed})")
            continue
        read += 1
        if not rule.admits(value, rate):
            at = f" {rate:.3g}" if rule.per_clock_rate else ""
            problems.append(f"{rule.name} {value:g} (allowed: {rule.allowed}{at})")
    if problems:
        return Check(
            "safety_params",
            False,
            "; ".join(problems) + " (vehicle_script/INSTALL.md, aeroroof vehicle-script)",
        )
    which = "failsafe, GUIDED and script" if script else "failsafe and GUIDED"
    return Check("safety_params", True, f"{read} {which} parameters within their bounds")


def _guided_thrust(ap: MavlinkAutopilot) -> Check:
    """GUID_OPTIONS bit 3 and a reported MOT_THST_HOVER, for the thrust press."""
    client = ParamClient(ap)
    opts = client.read("GUID_OPTIONS", PROBE_ATTEMPTS)
    hover = client.read(HOVER_PARAM, PROBE_ATTEMPTS)
    problems = []
    if opts is None or not int(opts) & GUID_OPTIONS_THRUST_AS_THRUST:
        got = "not reported" if opts is None else f"{opts:g}"
        problems.append(
            f"GUID_OPTIONS {got} (allowed: bit 3 set, e.g. 8: SET_ATTITUDE_TARGET thrust as "
            "thrust; with it clear ArduCopter reads the press's thrust as a climb rate and "
            "descends into the roof; `aeroroof params push --gains NAME` sets it)"
        )
    if hover is None or not 0.0 < hover < 1.0:
        got = "not reported" if hover is None else f"{hover:g}"
        problems.append(f"{HOVER_PARAM} {got} (allowed: a hover throttle in (0, 1))")
    if problems:
        return Check("guided_thrust", False, "; ".join(problems))
    return Check(
        "guided_thrust", True, f"GUID_OPTIONS {opts:g} (bit 3 set), {HOVER_PARAM} {hover:.3f}"
    )


def _battery(ap: MavlinkAutopilot, least: float) -> Check:
    frac = ap.state().battery_fraction
    return Check("battery", frac >= least, f"{frac:.0%} remaining (need {least:.0%})")


def _mocap(st: M.MAVLink_sys_status_message | None, opts: PreflightOptions) -> Check:
    bit = M.MAV_SYS_STATUS_SENSOR_VISION_POSITION
    if st is None or not int(st.onboard_control_sensors_enabled) & bit:
        return Check("mocap", False, "the vehicle has no enabled vision position sensor")
    if not int(st.onboard_control_sensors_health) & bit:
        return Check("mocap", False, "the vehicle's vision position is unhealthy (no data)")
    if opts.mocap_stats is None:
        return Check("mocap", True, "vehicle receives vision (rate not given: no --mocap-stats)")
    try:
        stats = json.loads(opts.mocap_stats.read_text())
        rate, wall = float(stats["rate_hz"]), float(stats["wall_time_s"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        return Check("mocap", False, f"{opts.mocap_stats}: unreadable bridge stats ({err})")
    age = time.time() - wall
    if not math.isfinite(age) or age > MOCAP_STATS_MAX_AGE_S:
        return Check("mocap", False, f"bridge stats {age:.1f} s old (> {MOCAP_STATS_MAX_AGE_S} s)")
    ok = rate >= opts.min_mocap_hz
    return Check("mocap", ok, f"bridge {rate:.1f} Hz (need {opts.min_mocap_hz:g} Hz)")


def _has_script(ap: MavlinkAutopilot) -> bool:
    return ParamClient(ap).read(NAIL_SCRIPT_PARAM, PROBE_ATTEMPTS) is not None


def _function_test(
    ap: MavlinkAutopilot, nv: NamedValues, opts: PreflightOptions, nailer: MavlinkNailer | None
) -> Check:
    if nailer is None:
        return Check("function_test", True, "skipped: the relay is not the vehicle script's")
    if ap.state().armed:
        return Check("function_test", False, "vehicle armed: the function test runs disarmed")
    if ParamClient(ap).read(NAIL_SCRIPT_PARAM, PROBE_ATTEMPTS) is None:
        if opts.require_script:
            return Check("function_test", False, f"no vehicle script ({NAIL_SCRIPT_PARAM} absent)")
        return Check("function_test", True, f"skipped: no vehicle script ({NAIL_SCRIPT_PARAM})")
    # The nailer numbers the TEST above the script's last accepted sequence number (NAILSEQ),
    # so wait for that report first (5 Hz from the script).
    if not nv.wait_for(lambda: any(n == NailReport.SEQ.value for n, _ in nv.seen), opts.timeout_s):
        return Check("function_test", False, "no NAILSEQ report from the script")
    # The TEST closes the relay: with the tip pressed a loaded nailer would fire. Check the
    # switch is released first (the script refuses a TEST with it pressed, too).
    if not nv.wait_for(
        lambda: any(n == NailReport.SWITCH.value for n, _ in nv.seen), opts.timeout_s
    ):
        return Check("function_test", False, "no NAILSW report from the script")
    if nv.latest(NailReport.SWITCH.value) != 0.0:
        return Check("function_test", False, "NAILSW pressed: release the tip before the test")
    res = nailer.function_test(opts.timeout_s)
    if not res.ok:
        return Check("function_test", False, res.detail)
    detail = "NAILRLY 1 then 0, NAILFIRE unchanged, NAILSW released"
    if opts.operator:
        detail += _operator_test(nv, opts)
    ok = not detail.endswith(_NOT_FOLLOWED)
    return Check("function_test", ok, detail)


_NOT_FOLLOWED = "did not follow"


def _operator_test(nv: NamedValues, opts: PreflightOptions) -> str:
    """Prompt the operator to press and release the tip; the detail's tail."""

    def after(value: float, since: int) -> int | None:
        return next(
            (
                i
                for i, (n, v) in enumerate(nv.seen)
                if i >= since and n == NailReport.SWITCH.value and v == value
            ),
            None,
        )

    with nv.cond:
        mark = len(nv.seen)
    opts.prompt("function test: press the tooltip by hand, then release it")
    wait = OPERATOR_WAIT_FACTOR * opts.timeout_s
    if not nv.wait_for(lambda: after(1.0, mark) is not None, wait):
        return f"; NAILSW press {_NOT_FOLLOWED}"
    pressed = after(1.0, mark) or mark
    if not nv.wait_for(lambda: after(0.0, pressed) is not None, wait):
        return f"; NAILSW release {_NOT_FOLLOWED}"
    return "; NAILSW followed the operator's press and release"


def run_preflight(
    ap: MavlinkAutopilot, opts: PreflightOptions, nailer: MavlinkNailer | None = None
) -> list[Check]:
    """Run every check on the connected vehicle ``ap`` (disarmed, on the ground).

    Parameters
    ----------
    ap
        The connected link.
    opts
        Thresholds, gain file and function-test options.
    nailer
        The nailer whose TEST request runs the function test
        (:meth:`~aeroroof.mavlink.ground.nailer.MavlinkNailer.function_test`): the executive's
        own, so the TEST and the later ENABLEs share one sequence; None: the relay is not the
        script's (``fly --relay gpio``) and the function test is skipped.

    Returns
    -------
    list of Check
        ekf, prearm, params, safety_params, battery, mocap, function_test, and with
        ``opts.thrust_press`` guided_thrust after safety_params.
    """
    nv = NamedValues()
    ap.on_message(nv.on_message)
    deadline = time.monotonic() + opts.timeout_s
    while time.monotonic() < deadline and (ap._tel.ekf_flags is None or nv.sys_status is None):
        nv.wait_for(lambda: nv.sys_status is not None, 0.1)
    st = nv.sys_status
    thrust = [_guided_thrust(ap)] if opts.thrust_press else []
    return [
        _ekf(ap),
        _prearm(st),
        _params(ap, opts.gains),
        _safety_params(ap, nailer is not None and _has_script(ap)),
        *thrust,
        _battery(ap, opts.min_battery_fraction),
        _mocap(st, opts) if opts.mocap else Check("mocap", True, _NO_MOCAP),
        _function_test(ap, nv, opts, nailer),
    ]
