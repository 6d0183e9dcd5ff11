"""Camera fixes over MAVLink: the layout of one fix in a DEBUG_FLOAT_ARRAY, and the frame request.

On a real vehicle the camera and the detector run on the companion computer; what crosses the
link to the ground station is the fix, not the image (issue 16, item 3): the shingle's pose in
the camera frame C with its covariance, stamped with the mid-exposure time on the vehicle's
clock, or "no fix" with the reason. One fix is one DEBUG_FLOAT_ARRAY (MAVLink 2, message 350;
a standard common.xml message that ArduPilot routes between its links unchanged):

============  ==================================================================================
field         content
============  ==================================================================================
name          :data:`FIX_NAME` (``"AR_FIX"``, NUL padded to 10 characters)
time_usec     mid-exposure on the vehicle clock (us since boot: the clock of ``time_boot_ms``,
              which the ground already maps, :mod:`aeroroof.mavlink.ground.clock`)
array_id      the camera's frame counter modulo 2**16 (gaps show frames lost on the link)
data[0]       :data:`LAYOUT_VERSION` (1)
data[1]       :data:`STATUS_POSE` (1: a pose follows) or :data:`STATUS_NO_FIX` (0)
data[2]       the companion's latency: the fix was ready this long after the exposure (s)
data[3:12]    pose: ``R_S2C`` row by row (-)
data[12:15]   pose: ``t_S2C``, the shingle's origin in C (m)
data[15:51]   pose: the 6x6 covariance of (rvec (rad), tvec (m)) row by row (rad^2, rad m, m^2)
data[3]       no fix: the reason's length in bytes (UTF-8), at most :data:`MAX_REASON_BYTES`
data[4:]      no fix: the reason, three bytes per float (``b0 * 65536 + b1 * 256 + b2``: an
              integer below 2**24, exact in float32)
============  ==================================================================================

Unused floats are zero. The floats are float32 (MAVLink's ``float``): 1e-7 relative, 0.1 um at
1 m, far below the detector's millimetres. A fix whose values are float32 numbers comes back
exactly (:func:`decode_fix` of :func:`encode_fix_message`); a reason longer than
:data:`MAX_REASON_BYTES` is cut there (it is a log line, not a measurement).

The ground asks for frames with the MAVLink camera protocol's MAV_CMD_IMAGE_START_CAPTURE
(param2 the interval it asks for, s; param3 0: until stopped) and MAV_CMD_IMAGE_STOP_CAPTURE,
as COMMAND_LONG to the camera component (MAV_COMP_ID_CAMERA, 100): the executive's ``wanted``
(:class:`aeroroof.executive.reaim.FixSource`). The camera answers COMMAND_ACK.
"""

from __future__ import annotations

import numpy as np

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.units import US_PER_S
from aeroroof.vision.in_flight import CameraFix

__all__ = [
    "CAMERA_COMPONENT_ID",
    "FIX_NAME",
    "LAYOUT_VERSION",
    "MAX_REASON_BYTES",
    "START_CAPTURE",
    "STATUS_NO_FIX",
    "STATUS_POSE",
    "STOP_CAPTURE",
    "capture_command",
    "decode_fix",
    "encode_fix_message",
    "fix_data",
    "fix_from_data",
    "is_fix_message",
]

M = mavlink2
FIX_NAME = "AR_FIX"
"""DEBUG_FLOAT_ARRAY.name of a camera fix."""
LAYOUT_VERSION = 1.0
"""data[0]: the version of this layout (a ground refuses another)."""
STATUS_POSE = 1.0
STATUS_NO_FIX = 0.0
"""data[1]: a pose follows, or no fix (a reason follows)."""
ARRAY_LEN = 58
"""Floats in DEBUG_FLOAT_ARRAY.data (MAVLink common.xml)."""
_NAME_LEN = 10
_R, _T, _COV, _END = slice(3, 12), slice(12, 15), slice(15, 51), 51
_REASON_AT = 4
_BYTES_PER_FLOAT = 3
MAX_REASON_BYTES = (ARRAY_LEN - _REASON_AT) * _BYTES_PER_FLOAT
"""Longest reason carried (bytes of UTF-8): 162."""
FRAME_ID_MODULO = 2**16
"""array_id is a uint16."""
CAMERA_COMPONENT_ID = M.MAV_COMP_ID_CAMERA
"""Component the frame requests are addressed to (100)."""
START_CAPTURE = M.MAV_CMD_IMAGE_START_CAPTURE
STOP_CAPTURE = M.MAV_CMD_IMAGE_STOP_CAPTURE
"""The camera protocol's commands the ground's ``wanted`` becomes (2000, 2001)."""


def fix_data(fix: CameraFix) -> np.ndarray:
    """Return the 58 floats of ``fix`` (module doc), float32, shape (58,).

    Raises
    ------
    ValueError
        A fix marked ``ok`` without its pose, or with arrays of the wrong shape.
    """
    d = np.zeros(ARRAY_LEN, np.float32)
    d[0] = LAYOUT_VERSION
    d[2] = fix.t_available - fix.t_exposure
    if fix.ok:
        if fix.R_S2C is None or fix.t_S2C is None or fix.cov is None:
            raise ValueError("fix_data: a fix with ok=True needs R_S2C, t_S2C and cov")
        R, t, cov = (np.asarray(x, float) for x in (fix.R_S2C, fix.t_S2C, fix.cov))
        if R.shape != (3, 3) or t.shape != (3,) or cov.shape != (6, 6):
            raise ValueError(
                f"fix_data: got shapes {R.shape}, {t.shape}, {cov.shape}: expected (3, 3), "
                "(3,), (6, 6)"
            )
        d[1] = STATUS_POSE
        d[_R], d[_T], d[_COV] = R.ravel(), t, cov.ravel()
        return d
    d[1] = STATUS_NO_FIX
    raw = fix.reason.encode("utf-8")[:MAX_REASON_BYTES]
    d[3] = len(raw)
    padded = raw + b"\0" * (-len(raw) % _BYTES_PER_FLOAT)
    triples = np.frombuffer(padded, np.uint8).reshape(-1, _BYTES_PER_FLOAT).astype(np.int64)
    d[_REASON_AT : _REASON_AT + len(triples)] = triples @ np.array([65536, 256, 1])
    return d


def fix_from_data(data: np.ndarray, t_exposure: float, t_available: float) -> CameraFix:
    """Return the :class:`CameraFix` of 58 floats (:func:`fix_data`'s layout).

    Parameters
    ----------
    data : ndarray, shape (58,)
        The floats.
    t_exposure : float
        Mid-exposure on the vehicle clock (s).
    t_available : float
        When the executive may use it (s, vehicle clock): the ground's time of arrival.

    Raises
    ------
    ValueError
        Another layout version, status or length (not a fix of this layout).
    """
    d = np.asarray(data, np.float32)
    if (
        d.shape != (ARRAY_LEN,)
        or d[0] != LAYOUT_VERSION
        or d[1] not in (STATUS_POSE, STATUS_NO_FIX)
    ):
        head = [float(x) for x in d.ravel()[:2]]
        raise ValueError(
            f"fix_from_data: got {d.shape[0] if d.ndim else 0} floats starting {head}: expected "
            f"{ARRAY_LEN} starting [{LAYOUT_VERSION}, {STATUS_POSE} or {STATUS_NO_FIX}]"
        )
    if d[1] == STATUS_POSE:
        return CameraFix(
            t_exposure, t_available, True, "",
            d[_R].astype(float).reshape(3, 3), d[_T].astype(float),
            d[_COV].astype(float).reshape(6, 6),
        )  # fmt: skip
    n = int(d[3])
    if not 0 <= n <= MAX_REASON_BYTES:
        raise ValueError(f"fix_from_data: reason length {n}: expected 0..{MAX_REASON_BYTES}")
    codes = d[_REASON_AT:].astype(np.int64)
    triples = np.stack([codes // 65536, (codes // 256) % 256, codes % 256], axis=1)
    raw = triples.astype(np.uint8).tobytes()[:n]
    return CameraFix(t_exposure, t_available, False, raw.decode("utf-8", "replace"))


def encode_fix_message(fix: CameraFix, frame: int) -> mavlink2.MAVLink_debug_float_array_message:
    """Return the DEBUG_FLOAT_ARRAY of ``fix`` (module doc); ``frame`` is the camera's counter."""
    return M.MAVLink_debug_float_array_message(
        round(fix.t_exposure * US_PER_S),
        FIX_NAME.encode("ascii"),
        int(frame) % FRAME_ID_MODULO,
        [float(x) for x in fix_data(fix)],
    )


def _name(msg: mavlink2.MAVLink_debug_float_array_message) -> str:
    name = msg.name
    if isinstance(name, bytes):
        name = name.decode("ascii", "replace")
    return name.rstrip("\x00")[:_NAME_LEN]


def is_fix_message(msg: mavlink2.MAVLink_message) -> bool:
    """Whether ``msg`` is a DEBUG_FLOAT_ARRAY named :data:`FIX_NAME`."""
    return isinstance(msg, M.MAVLink_debug_float_array_message) and _name(msg) == FIX_NAME


def decode_fix(msg: mavlink2.MAVLink_message, t_available: float) -> tuple[CameraFix, int]:
    """Return the fix of a DEBUG_FLOAT_ARRAY and its frame counter (modulo 2**16).

    Parameters
    ----------
    msg
        A message for which :func:`is_fix_message` holds.
    t_available : float
        Vehicle time at which it arrived (s): when the executive may use it.

    Raises
    ------
    ValueError
        Not a fix of this layout.
    """
    if not isinstance(msg, M.MAVLink_debug_float_array_message) or _name(msg) != FIX_NAME:
        raise ValueError(f"decode_fix: got {msg.get_type()}: expected DEBUG_FLOAT_ARRAY {FIX_NAME}")
    t_exp = int(msg.time_usec) / US_PER_S
    return fix_from_data(np.asarray(msg.data, np.float32), t_exp, t_available), int(msg.array_id)


def capture_command(
    target_system: int, start: bool, interval_s: float
) -> mavlink2.MAVLink_command_long_message:
    """COMMAND_LONG MAV_CMD_IMAGE_START_CAPTURE (every ``interval_s``, until stopped) or _STOP."""
    if start:
        params = [0.0, float(interval_s), 0.0, 0.0, 0.0, 0.0, 0.0]
        return M.MAVLink_command_long_message(
            target_system, CAMERA_COMPONENT_ID, START_CAPTURE, 0, *params
        )
    return M.MAVLink_command_long_message(
        target_system, CAMERA_COMPONENT_ID, STOP_CAPTURE, 0, *[0.0] * 7
    )
