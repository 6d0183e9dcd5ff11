"""The vehicle's learned hover throttle (MOT_THST_HOVER) read over MAVLink in flight.

ArduCopter learns the hover throttle into the parameter itself (``AP_MotorsMulticopter::
update_throttle_hover``, MOT_HOVER_LEARN 1 or 2), so a PARAM_REQUEST_READ of MOT_THST_HOVER
answers with the value learned so far. The thrust press
(:mod:`aeroroof.executive.press`) scales its throttle from it, reading it once per approach
before the tip touches; the simulated path reads the same quantity from the world
(:meth:`aeroroof.sim.backend.SimAutopilot.hover_throttle`).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

from aeroroof.mavlink.link.ardupilot import mavlink2

__all__ = ["HOVER_PARAM", "HoverThrottleReader"]

HOVER_PARAM = "MOT_THST_HOVER"
"""ArduCopter's learned hover throttle (thrust fraction; range 0.125-0.6875)."""
_NAME_LEN = 16
"""PARAM_* param_id length (characters)."""


class HoverThrottleReader:
    """Reads MOT_THST_HOVER with PARAM_REQUEST_READ and waits for a fresh PARAM_VALUE.

    Parameters
    ----------
    send
        Sends a message to the vehicle.
    target
        Returns (target_system, target_component) of the vehicle.
    timeout_s
        Wall time to wait for each answer (s).
    attempts
        Requests before giving up on a fresh value.
    """

    def __init__(
        self,
        send: Callable[[mavlink2.MAVLink_message], None],
        target: Callable[[], tuple[int, int]],
        timeout_s: float,
        attempts: int,
    ) -> None:
        self._send = send
        self._target = target
        self._timeout_s = timeout_s
        self._attempts = attempts
        self._cond = threading.Condition()
        self._value = math.nan
        self._count = 0

    def on_message(self, msg: mavlink2.MAVLink_message) -> None:
        """Receive-thread hook: keep every PARAM_VALUE of MOT_THST_HOVER."""
        if not isinstance(msg, mavlink2.MAVLink_param_value_message):
            return
        name = msg.param_id
        if isinstance(name, bytes):
            name = name.decode("ascii", "replace")
        if name.rstrip("\x00") != HOVER_PARAM:
            return
        with self._cond:
            self._value = float(msg.param_value)
            self._count += 1
            self._cond.notify_all()

    def read(self) -> float:
        """Return the vehicle's MOT_THST_HOVER (0..1), fresh from this call's request.

        When no answer comes the last value received is returned (the parameter changes
        slowly: its learning time constant is seconds).

        Raises
        ------
        ValueError
            The vehicle never reported MOT_THST_HOVER, or reported a value outside (0, 1).
        """
        system, component = self._target()
        req = mavlink2.MAVLink_param_request_read_message(
            system, component, HOVER_PARAM.encode()[:_NAME_LEN], -1
        )
        for _ in range(self._attempts):
            with self._cond:
                seen = self._count
            self._send(req)
            deadline = time.monotonic() + self._timeout_s
            with self._cond:
                while self._count == seen:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        break
                    self._cond.wait(left)
                if self._count != seen:
                    break
        with self._cond:
            value = self._value
        if not 0.0 < value < 1.0:
            raise ValueError(
                f"the vehicle's {HOVER_PARAM}: got {value!r}: expected a hover throttle in (0, 1) "
                "(the thrust press scales its throttle from it; ArduCopter reports it as a "
                "parameter)"
            )
        return value
