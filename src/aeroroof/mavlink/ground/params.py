"""``aeroroof params push|verify``: a gain set onto the vehicle's ArduPilot parameters.

:class:`ParamClient` reads (PARAM_REQUEST_READ) and writes (PARAM_SET) one parameter at a time
and waits for the vehicle's PARAM_VALUE, as ArduPilot answers both. :func:`detect_family` reads
one name of each spelling (:data:`~aeroroof.mavlink.link.param_names.FAMILY_PROBE`) to tell a
legacy (cm, up to 4.6) from a metric (m, 4.7+) vehicle; :func:`push_gains` and
:func:`verify_gains` convert every field of the gain set to that family's name and unit
(:func:`~aeroroof.mavlink.link.param_names.vehicle_from_legacy`) and compare the vehicle's value
with the file's within :data:`REL_TOL` (PARAM_VALUE carries a float32).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass

from aeroroof.config.errors import ConfigError
from aeroroof.config.sim_gains import GainsConfig
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.link.ardupilot import GUID_OPTIONS_THRUST_AS_THRUST, mavlink2
from aeroroof.mavlink.link.param_names import (
    FAMILY_PROBE,
    ParamFamily,
    vehicle_from_legacy,
)

__all__ = [
    "ABS_TOL",
    "PROBE_ATTEMPTS",
    "REL_TOL",
    "ParamClient",
    "ParamRow",
    "detect_family",
    "guid_options_row",
    "push_gains",
    "verify_gains",
]

REL_TOL = 1e-5
"""Relative tolerance of a parameter read back: float32 keeps 24 bits (6e-8 relative), so a
value that differs by more than 1e-5 was not the one pushed."""
ABS_TOL = 1e-7
"""Absolute tolerance (for values that are zero in the file)."""
PROBE_ATTEMPTS = 2
"""Attempts before a parameter that may be absent counts as absent: ArduPilot does not answer a
PARAM_REQUEST_READ of an unknown name, so absence costs this many timeouts (one lost packet
does not make a parameter absent)."""
_NAME_LEN = 16
"""PARAM_* param_id length (characters)."""


def _name(param_id: str | bytes) -> str:
    if isinstance(param_id, bytes):
        param_id = param_id.decode("ascii", "replace")
    return param_id.rstrip("\x00")


class ParamClient:
    """One-parameter reads and writes over an open :class:`MavlinkAutopilot`.

    Parameters
    ----------
    ap
        The connected link.
    timeout_s
        Wait this long for each PARAM_VALUE (s, wall).
    retries
        Attempts per read or write.
    """

    def __init__(self, ap: MavlinkAutopilot, timeout_s: float = 1.0, retries: int = 3) -> None:
        self._ap = ap
        self._timeout_s = timeout_s
        self._retries = retries
        self._cond = threading.Condition()
        self._values: dict[str, float] = {}
        ap.on_message(self._on_message)

    def _on_message(self, msg: mavlink2.MAVLink_message) -> None:
        if isinstance(msg, mavlink2.MAVLink_param_value_message):
            with self._cond:
                self._values[_name(msg.param_id)] = float(msg.param_value)
                self._cond.notify_all()

    def _exchange(
        self, name: str, msg: mavlink2.MAVLink_message, attempts: int | None = None
    ) -> float | None:
        for _ in range(attempts or self._retries):
            with self._cond:
                self._values.pop(name, None)
            self._ap.send(msg)
            deadline = time.monotonic() + self._timeout_s
            with self._cond:
                while name not in self._values:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        break
                    self._cond.wait(left)
                if name in self._values:
                    return self._values[name]
        return None

    def read(self, name: str, attempts: int | None = None) -> float | None:
        """Read ``name`` from the vehicle (None: no answer, so it has no such parameter).

        ``attempts`` overrides the client's retries (a probe of a name that may be absent).
        """
        target = self._ap.target_system or 0
        msg = mavlink2.MAVLink_param_request_read_message(
            target, self._ap.target_component, name.encode()[:_NAME_LEN], -1
        )
        return self._exchange(name, msg, attempts)

    def write(self, name: str, value: float) -> float | None:
        """PARAM_SET ``name`` = ``value``; the value the vehicle answers with (None: no answer)."""
        target = self._ap.target_system or 0
        msg = mavlink2.MAVLink_param_set_message(
            target,
            self._ap.target_component,
            name.encode()[:_NAME_LEN],
            float(value),
            mavlink2.MAV_PARAM_TYPE_REAL32,
        )
        return self._exchange(name, msg)


def detect_family(client: ParamClient) -> ParamFamily:
    """Return the family whose probe parameter the vehicle has.

    Raises
    ------
    ConfigError
        The vehicle has both probes or neither (not an ArduPilot Copter we know).
    """
    has = {f: client.read(name, PROBE_ATTEMPTS) is not None for f, name in FAMILY_PROBE.items()}
    found = [f for f, ok in has.items() if ok]
    if len(found) != 1:
        names = ", ".join(FAMILY_PROBE.values())
        raise ConfigError(
            f"--connect: the vehicle answered {len(found)} of the parameters {names}; expected "
            "exactly one (legacy ArduPilot up to 4.6 or metric 4.7+)"
        )
    return found[0]


@dataclass(frozen=True)
class ParamRow:
    """One line of the push/verify table.

    Attributes
    ----------
    name : str
        The vehicle's name of the parameter.
    file_value : float
        The gain set's value in the vehicle's unit.
    vehicle_value : float or None
        What the vehicle reports (None: it has no such parameter or did not answer).
    """

    name: str
    file_value: float
    vehicle_value: float | None

    @property
    def ok(self) -> bool:
        """The vehicle's value equals the file's within :data:`REL_TOL` / :data:`ABS_TOL`."""
        v = self.vehicle_value
        return v is not None and math.isclose(v, self.file_value, rel_tol=REL_TOL, abs_tol=ABS_TOL)


def _targets(gains: GainsConfig, family: ParamFamily) -> list[tuple[str, float]]:
    return [
        vehicle_from_legacy(k, float(getattr(gains, k)), family) for k in GainsConfig.model_fields
    ]


def verify_gains(client: ParamClient, gains: GainsConfig, family: ParamFamily) -> list[ParamRow]:
    """Read every gain of ``gains`` (in ``family``'s names and units) back from the vehicle."""
    return [ParamRow(n, v, client.read(n)) for n, v in _targets(gains, family)]


def push_gains(client: ParamClient, gains: GainsConfig, family: ParamFamily) -> list[ParamRow]:
    """PARAM_SET every gain of ``gains`` and keep the PARAM_VALUE each write answers with."""
    return [ParamRow(n, v, client.write(n, v)) for n, v in _targets(gains, family)]


def guid_options_row(client: ParamClient, push: bool) -> ParamRow:
    """GUID_OPTIONS with bit 3 (thrust as thrust) for the thrust press; ``push``: OR it in.

    The other bits are the vehicle's and are kept. The row's file value is the vehicle's
    value with bit 3 set, so a vehicle with it clear (or without GUID_OPTIONS) mismatches.
    """
    name = "GUID_OPTIONS"
    now = client.read(name)
    if now is None:
        return ParamRow(name, float(GUID_OPTIONS_THRUST_AS_THRUST), None)
    want = float(int(now) | GUID_OPTIONS_THRUST_AS_THRUST)
    got = client.write(name, want) if push and want != now else now
    return ParamRow(name, want, got)
