"""The camera fix's MAVLink carriage (aeroroof.vision.fix_link): packed to bytes and back.

References are independent of the codec: float32 rounding of the inputs (numpy), the
MAVLink wire format (pymavlink packs and parses the bytes), the detector's own reasons.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.mavlink.vehicle.camera_node import SimCameraNode
from aeroroof.vision.detect import NoFix
from aeroroof.vision.fix_link import (
    CAMERA_COMPONENT_ID,
    FIX_NAME,
    MAX_REASON_BYTES,
    START_CAPTURE,
    STOP_CAPTURE,
    capture_command,
    decode_fix,
    encode_fix_message,
    fix_data,
    fix_from_data,
    is_fix_message,
)
from aeroroof.vision.in_flight import CameraFix

T_EXP_S = 12.345678
"""A mid-exposure time on whole microseconds (the wire's unit)."""
T_AV_S = 12.5


def _wire(msg: mavlink2.MAVLink_message) -> mavlink2.MAVLink_message:
    """Pack ``msg`` into MAVLink 2 bytes as a vehicle would and parse them back."""
    tx = mavlink2.MAVLink(None, srcSystem=1, srcComponent=191)
    data = msg.pack(tx)
    rx = mavlink2.MAVLink(None)
    out = rx.parse_buffer(bytes(data))
    assert out is not None and len(out) == 1
    return out[0]


def _f32(x: np.ndarray) -> np.ndarray:
    return np.asarray(x, np.float32).astype(float)


def _pose_fix(rng: np.random.Generator, *, exact: bool) -> CameraFix:
    R = Rotation.from_rotvec(rng.normal(0, 0.3, 3)).as_matrix()
    t = np.array([0.03, -0.02, 1.1]) + rng.normal(0, 0.05, 3)
    A = rng.normal(0, 1e-3, (6, 6))
    cov = A @ A.T
    if exact:
        R, t, cov = _f32(R), _f32(t), _f32(cov)
    return CameraFix(T_EXP_S, T_AV_S, True, "", R, t, cov)


def test_pose_round_trip_is_exact_through_the_wire() -> None:
    fix = _pose_fix(np.random.default_rng(1), exact=True)
    msg = _wire(encode_fix_message(fix, 70_001))
    assert is_fix_message(msg)
    got, frame = decode_fix(msg, T_AV_S)
    assert frame == 70_001 % 2**16
    assert (got.t_exposure, got.t_available, got.ok, got.reason) == (T_EXP_S, T_AV_S, True, "")
    assert np.array_equal(got.R_S2C, fix.R_S2C)
    assert np.array_equal(got.t_S2C, fix.t_S2C)
    assert np.array_equal(got.cov, fix.cov)
    assert int(msg.time_usec) == 12_345_678
    name = msg.name.decode() if isinstance(msg.name, bytes) else msg.name
    assert name.rstrip("\x00") == FIX_NAME


def test_any_pose_comes_back_as_its_float32_rounding() -> None:
    fix = _pose_fix(np.random.default_rng(2), exact=False)
    got, _ = decode_fix(_wire(encode_fix_message(fix, 3)), T_AV_S)
    assert got.R_S2C is not None and got.t_S2C is not None and got.cov is not None
    assert fix.R_S2C is not None and fix.t_S2C is not None and fix.cov is not None
    assert np.array_equal(got.R_S2C, _f32(fix.R_S2C))
    assert np.array_equal(got.t_S2C, _f32(fix.t_S2C))
    assert np.array_equal(got.cov, _f32(fix.cov))
    # float32 keeps 24 bits: at 1.1 m that is below 0.2 um (the detector's error is mm)
    assert np.max(np.abs(got.t_S2C - fix.t_S2C)) < 2e-7


@pytest.mark.parametrize(
    "reason", [r.value for r in NoFix] + ["", "é, ü: non-ASCII text", "x" * MAX_REASON_BYTES]
)
def test_no_fix_reason_round_trip_is_exact(reason: str) -> None:
    fix = CameraFix(T_EXP_S, T_AV_S, False, reason)
    got, _ = decode_fix(_wire(encode_fix_message(fix, 0)), T_AV_S)
    assert got == fix


def test_a_longer_reason_is_cut_at_its_limit() -> None:
    fix = CameraFix(1.0, 1.1, False, "ab" * MAX_REASON_BYTES)
    got = fix_from_data(fix_data(fix), 1.0, 1.1)
    assert got.reason == ("ab" * MAX_REASON_BYTES)[:MAX_REASON_BYTES]


def test_layout_fields_and_refusals() -> None:
    fix = CameraFix(2.0, 2.0625, False, "no")
    d = fix_data(fix)
    assert d.dtype == np.float32 and d.shape == (58,)
    assert d[0] == 1.0 and d[1] == 0.0 and d[2] == 0.0625 and d[3] == 2.0
    assert d[4] == ord("n") * 65536 + ord("o") * 256 and not d[5:].any()
    bad = d.copy()
    bad[0] = 2.0
    with pytest.raises(ValueError, match="expected 58"):
        fix_from_data(bad, 2.0, 2.1)
    with pytest.raises(ValueError, match="needs R_S2C"):
        fix_data(CameraFix(1.0, 1.0, True))
    other = mavlink2.MAVLink_debug_float_array_message(0, b"OTHER", 0, [0.0] * 58)
    assert not is_fix_message(other)
    with pytest.raises(ValueError, match="AR_FIX"):
        decode_fix(other, 0.0)


class _World:
    """The vehicle's world as the node reads it: the true state of the tick."""

    def __init__(self) -> None:
        self.readout = self
        self.t = 0.0

    def true_state(self) -> float:
        return self.t


class _Companion:
    """A companion that finishes each job when told to; it answers 'out of view'."""

    def __init__(self) -> None:
        self.jobs: list[tuple[float, object]] = []
        self.done = False
        self.closed = False

    def submit(self, t: float, state: object) -> None:
        self.jobs.append((t, state))
        self.done = False

    def collect(self) -> list[CameraFix] | None:
        if not self.jobs or self.done is None:
            return []
        if not self.done:
            return None
        self.done = None  # collected
        t = self.jobs[-1][0]
        return [CameraFix(t - 0.06, t, False, "out of view")]

    def close(self) -> None:
        self.closed = True


def test_camera_node_answers_the_capture_commands() -> None:
    comp, world = _Companion(), _World()
    node = SimCameraNode(comp, world)
    start = _wire(capture_command(1, True, 0.2))
    assert isinstance(start, mavlink2.MAVLink_command_long_message)
    assert (start.command, start.target_component, start.param2) == (
        START_CAPTURE,
        CAMERA_COMPONENT_ID,
        pytest.approx(0.2),
    )
    assert node.tick(1.0) == [] and comp.jobs == []  # nothing asked: nothing handed over
    p = [start.param1, start.param2, start.param3, start.param4, 0.0, 0.0, 0.0]
    assert node.command(START_CAPTURE, p) == mavlink2.MAV_RESULT_ACCEPTED and node.wanted
    world.t = 3.0
    assert node.tick(3.0) == [] and comp.jobs == [(3.0, 3.0)]  # the state of its own tick
    world.t = 3.0025
    assert node.tick(3.0025) == [] and len(comp.jobs) == 1  # busy: not handed again
    comp.done = True
    msgs = node.tick(3.005)  # the last job's fix goes out; the next tick is handed over
    assert len(msgs) == 1 and decode_fix(_wire(msgs[0]), 3.0)[0].reason == "out of view"
    assert comp.jobs[-1][0] == 3.005 and node.busy_ticks == 1
    assert node.command(START_CAPTURE, [0.0, float("nan")] + [0.0] * 5) == (
        mavlink2.MAV_RESULT_DENIED
    )
    assert node.command(STOP_CAPTURE, [0.0] * 7) == mavlink2.MAV_RESULT_ACCEPTED
    comp.done = True
    assert len(node.tick(3.2)) == 1 and len(comp.jobs) == 2  # collected, not handed again
    assert node.command(mavlink2.MAV_CMD_DO_SET_RELAY, [0.0] * 7) is None
    node.close()
    assert comp.closed
