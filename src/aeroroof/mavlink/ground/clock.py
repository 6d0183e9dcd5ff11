"""The vehicle's clock as the GCS sees it: newest time_boot_ms, measured rate, extrapolation.

The executive runs on the vehicle clock, so a simulated vehicle at N x real time sets its pace.
The rate (vehicle seconds per wall second) is fitted over a short window of arrivals so that,
while the link is down and no time_boot_ms arrives, the clock can be extrapolated and the
executive keeps ticking.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["VehicleClock"]

_MIN_RATE_SPAN_S = 0.2
"""Wall time the samples must span before their rate is trusted (s)."""
_MIN_CLOCK_RATE = 0.1
"""Lower bound on the measured rate, so waits on the vehicle clock stay bounded."""


@dataclass
class VehicleClock:
    """Vehicle time from arriving time_boot_ms (guarded by the autopilot's lock).

    Attributes
    ----------
    vehicle_t : float
        Newest vehicle time seen in any message (s).
    samples : list of (float, float)
        (``time.monotonic()``, vehicle time) pairs within the rate window (s, s).
    floor : float
        Vehicle time latched when the link was lost (s); the clock never reads below it.
    """

    vehicle_t: float = 0.0
    samples: list[tuple[float, float]] = field(default_factory=list)
    floor: float = 0.0

    def observe(self, now: float, vehicle_t: float, window_s: float) -> None:
        """Record ``vehicle_t`` (s) arriving at wall time ``now`` (s); keep ``window_s`` of them."""
        self.vehicle_t = max(self.vehicle_t, vehicle_t)
        self.samples.append((now, vehicle_t))
        while self.samples and now - self.samples[0][0] > window_s:
            self.samples.pop(0)

    def rate_known(self) -> bool:
        """Enough arrivals span the window for :meth:`rate` to be measured, not assumed."""
        s = self.samples
        return len(s) >= 2 and s[-1][0] - s[0][0] >= _MIN_RATE_SPAN_S

    def rate(self) -> float:
        """Vehicle seconds per wall second over the window (1.0 until enough is known)."""
        s = self.samples
        if not self.rate_known():
            return 1.0
        return max((s[-1][1] - s[0][1]) / (s[-1][0] - s[0][0]), _MIN_CLOCK_RATE)

    def latest(self) -> float:
        """Return the newest vehicle time, not below the latched floor (s)."""
        return max(self.vehicle_t, self.floor)

    def extrapolated(self, now: float, silent_since: float) -> float:
        """:meth:`latest` run on at the measured rate from wall time ``silent_since`` to ``now``."""
        return self.latest() + (now - silent_since) * self.rate()
