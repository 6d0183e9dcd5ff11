"""The executive on the ground: PREFLIGHT checks, then ARMING and the take-off command.

A check that fails is retried every tick until ``preflight_timeout_s``; arming and take-off
likewise until ``arming_timeout_s``. A run that runs out of either ends in FAILED without
leaving the ground.
"""

from __future__ import annotations

from aeroroof.executive.config import ExecutiveConfig
from aeroroof.executive.machine import MissionMachine
from aeroroof.executive.states import ExitReason, MissionState, Reason
from aeroroof.guidance.plan import MissionPlan
from aeroroof.interfaces import Autopilot, FlightMode, VehicleState

__all__ = ["GroundSteps"]


class GroundSteps:
    """Steps PREFLIGHT and ARMING.

    Parameters
    ----------
    plan
        The mission plan; its take-off altitude goes with the take-off command.
    config
        Limits and timings.
    autopilot
        Backend that is put in GUIDED, armed and told to take off.
    machine
        The executive's mission state.
    """

    def __init__(
        self,
        plan: MissionPlan,
        config: ExecutiveConfig,
        autopilot: Autopilot,
        machine: MissionMachine,
    ) -> None:
        self.config = config
        self.autopilot = autopilot
        self.machine = machine
        g = plan.mission.guidance
        self._takeoff_alt_m = float(g.takeoff_G_m[2] - g.hold_waypoint_G_m[2])
        self._arm_ok = False

    def preflight(self, t: float, st: VehicleState, switch: bool) -> None:
        """Check link, estimate, battery, switch and mode; ARMING when all pass."""
        c = self.config
        fail: tuple[Reason, str] | None = None
        if t - st.t > c.max_state_age_s:
            fail = (Reason.LINK_LOST, f"state age {t - st.t:.3f} s > {c.max_state_age_s} s")
        elif not st.position_healthy:
            fail = (Reason.ESTIMATE_LOST, "position estimate unhealthy")
        elif st.battery_fraction < c.takeoff_battery_fraction:
            fail = (
                Reason.LOW_BATTERY,
                f"battery {st.battery_fraction:.3f} < {c.takeoff_battery_fraction} for take-off",
            )
        elif switch:
            fail = (Reason.STUCK_SWITCH, "switch pressed on the ground")
        elif st.mode is not FlightMode.GUIDED and not self.autopilot.set_mode(FlightMode.GUIDED):
            fail = (Reason.MODE_REJECTED, f"GUIDED refused in {st.mode.value}")
        m = self.machine
        if fail is None:
            m.transition(MissionState.ARMING, Reason.PREFLIGHT_OK)
            return
        assert m.t_enter is not None
        if t - m.t_enter >= c.preflight_timeout_s:
            m.fail(fail[0], ExitReason.PREFLIGHT_FAILED, fail[1])

    def arming(self, t: float) -> bool:
        """Arm, then take off if configured; True once the vehicle is on its way up."""
        if not self._arm_ok:
            self._arm_ok = bool(self.autopilot.arm())
        took_off = self._arm_ok and (
            not self.config.use_takeoff_command or self.autopilot.takeoff(self._takeoff_alt_m)
        )
        if took_off:
            return True
        m = self.machine
        assert m.t_enter is not None
        if t - m.t_enter >= self.config.arming_timeout_s:
            if self._arm_ok:
                self.autopilot.disarm()
            what = "take-off" if self._arm_ok else "arming"
            m.fail(Reason.ARMING_REJECTED, ExitReason.ARMING_FAILED, f"{what} refused")
        return False
