"""The ground station's link to the in-process vehicle: outages, a killed ground, GCS failsafe.

:class:`LinkFaults` is the API the reliability campaign uses (``simulate_mission(...,
link_faults=LinkFaults(...))``):

- ``outages``: windows ``[t0, t1)`` (s, sim time) during which nothing from the ground reaches
  the vehicle (setpoints, mode/arm/take-off commands, script messages, heartbeats) and the
  ground's state reads go stale (the last state read before the window);
- ``ground_killed_at_s``: from then on the ground is gone for good (the executive keeps running
  in-process, but nothing it sends arrives and nothing it reads changes: to the vehicle that is
  a dead ground station);
- ArduPilot's GCS failsafe, with SitlCopter's FS_GCS_ENABLE / FS_GCS_TIMEOUT semantics: armed,
  with no ground heartbeat for ``fs_gcs_timeout_s``, the vehicle switches to RTL (1) or LAND
  (5, or when landed), once, until it is armed again.

:class:`GroundLinkAutopilot` wraps a :class:`~aeroroof.sim.backend.SimAutopilot` with them; the
ground's heartbeat is taken to be sent every controller tick while the link is up (the real
ground sends 1 Hz; the failsafe timeout is what matters, and it is >= 2 s).
"""

from __future__ import annotations

from dataclasses import dataclass

from aeroroof.interfaces import FlightMode, Setpoint, VehicleState
from aeroroof.sim.backend import SimAutopilot

__all__ = ["GroundLinkAutopilot", "LinkFaults"]


@dataclass(frozen=True)
class LinkFaults:
    """Link faults of one simulated flight (see the module doc).

    Attributes
    ----------
    outages : tuple of (float, float)
        ``(t0_s, t1_s)`` windows, sim time (s), ``t0 < t1``.
    ground_killed_at_s : float or None
        Sim time the ground process dies (s); None: never.
    fs_gcs_enable : int
        FS_GCS_ENABLE: 0 off, 1 RTL, 5 LAND (ArduPilot Copter's numbering).
    fs_gcs_timeout_s : float
        FS_GCS_TIMEOUT (s; ArduPilot's default 5, range 2-120).
    """

    outages: tuple[tuple[float, float], ...] = ()
    ground_killed_at_s: float | None = None
    fs_gcs_enable: int = 1
    fs_gcs_timeout_s: float = 5.0

    def __post_init__(self) -> None:
        """Refuse windows that are empty or reversed and values ArduPilot does not allow."""
        for t0, t1 in self.outages:
            if not t0 < t1:
                raise ValueError(f"link outage ({t0}, {t1}): t0 must be < t1")
        if self.fs_gcs_enable not in (0, 1, 5):
            raise ValueError(f"fs_gcs_enable {self.fs_gcs_enable}: expected 0, 1 or 5")
        if not 2.0 <= self.fs_gcs_timeout_s <= 120.0:
            raise ValueError(f"fs_gcs_timeout_s {self.fs_gcs_timeout_s}: expected 2-120 s")

    def up(self, t_s: float) -> bool:
        """Tell whether the ground reaches the vehicle at sim time ``t_s`` (s)."""
        if self.ground_killed_at_s is not None and t_s >= self.ground_killed_at_s:
            return False
        return not any(t0 <= t_s < t1 for t0, t1 in self.outages)


class GroundLinkAutopilot:
    """The executive's view of a :class:`SimAutopilot` through a faulty link (``Autopilot``).

    Parameters
    ----------
    inner
        The vehicle.
    faults
        Outages, the kill time and the GCS failsafe settings.

    Attributes
    ----------
    last_heartbeat_s : float or None
        Vehicle time the last ground heartbeat arrived (s).
    failsafe_t : float or None
        When the GCS failsafe triggered (s).
    """

    def __init__(self, inner: SimAutopilot, faults: LinkFaults) -> None:
        self.inner = inner
        self.faults = faults
        t = inner.time_s()
        self.last_heartbeat_s: float | None = t if faults.up(t) else None
        self.failsafe_t: float | None = None
        self._latched = False
        self._hover: float | None = None
        self._stale: VehicleState | None = None
        inner.tick_hooks.append(self._on_tick)

    def up(self) -> bool:
        """Tell whether the link is up now."""
        return self.faults.up(self.inner.time_s())

    def _on_tick(self, t: float) -> None:
        if self.faults.up(t):
            self.last_heartbeat_s = t
        w = self.inner.world
        if not w.armed:
            return
        f = self.faults
        last = self.last_heartbeat_s
        if self._latched or f.fs_gcs_enable == 0 or last is None:
            return
        if t - last <= f.fs_gcs_timeout_s:
            return
        self._latched = True
        self.failsafe_t = t
        land = f.fs_gcs_enable == 5 or w.landed
        self.inner.set_mode(FlightMode.LAND if land else FlightMode.RTL)

    # -- Autopilot protocol --------------------------------------------------------------
    def time_s(self) -> float:
        """Sim time (s): the ground's clock runs on whatever the link does."""
        return self.inner.time_s()

    def wait_until(self, t_s: float) -> None:
        """Step the vehicle (it, its failsafe and its script run without the ground)."""
        self.inner.wait_until(t_s)

    def state(self) -> VehicleState:
        """Return the vehicle's state; while the link is down, the last one read before it went."""
        if self.up():
            self._stale = self.inner.state()
            return self._stale
        return self._stale if self._stale is not None else self.inner.state()

    def arm(self) -> bool:
        """Arm (no answer while the link is down); re-arming clears the failsafe latch."""
        if not self.up():
            return False
        ok = self.inner.arm()
        if ok:
            self._latched = False
        return ok

    def disarm(self) -> None:
        """Disarm (lost while the link is down)."""
        if self.up():
            self.inner.disarm()

    def set_mode(self, mode: FlightMode) -> bool:
        """Change mode (no answer while the link is down)."""
        return self.up() and self.inner.set_mode(mode)

    def takeoff(self, altitude_m: float) -> bool:
        """Take off (no answer while the link is down)."""
        return self.up() and self.inner.takeoff(altitude_m)

    def hover_throttle(self) -> float:
        """MOT_THST_HOVER read over the link (the last value read while the link is down)."""
        if self.up() or self._hover is None:
            self._hover = self.inner.hover_throttle()
        return self._hover

    def send_setpoint(self, sp: Setpoint) -> None:
        """Send a GUIDED target (lost while the link is down)."""
        if self.up():
            self.inner.send_setpoint(sp)
