"""A simulated vehicle's side of the interlock: the script, wired to a nailer's relay and switch.

:class:`NailScriptHost` owns a :class:`~aeroroof.vehicle_script.runtime.ScriptRuntime` of the
shipped ``nail_interlock.lua`` and does what the autopilot's hardware does around it: the
tooltip switch appears on the gpio pin the script reads (NAIL_SW_PIN, as if wired there), the
relay the script drives is the nailer's trigger relay (relay instance NAIL_RELAY: the one source
of truth for which instance is the nailer; a PARAM_SET of NAIL_RELAY moves the nailer there,
opened, so no other instance can latch it), and
a GCS's COMMAND_LONG reaches the script's ``mavlink:receive_chan`` once the script registered
COMMAND_LONG. The host calls :meth:`step` on its vehicle clock; the script runs when due.
"""

from __future__ import annotations

from collections.abc import Callable

from aeroroof.interfaces import Nailer
from aeroroof.vehicle_script.bindings import ScriptParams, ScriptVehicle, command_long_bytes
from aeroroof.vehicle_script.protocol import NAIL_MSG_ID
from aeroroof.vehicle_script.runtime import ScriptRuntime

__all__ = ["MAV_CMD_DO_SEND_SCRIPT_MESSAGE", "NailScriptHost"]

MAV_CMD_DO_SEND_SCRIPT_MESSAGE = 217
"""The command the ground sends the script (pymavlink's MAV_CMD_DO_SEND_SCRIPT_MESSAGE)."""
_MS_PER_S = 1000.0


class NailScriptHost:
    """Run the interlock script for ``nailer`` (see module doc).

    Parameters
    ----------
    nailer
        The physical nailer (relay actuator and switch).
    relay_instance
        The relay instance (from 0) wired to the trigger: NAIL_RELAY's value at load (a
        ``params`` NAIL_RELAY that differs is refused with ValueError).
    on_named_float, on_text
        Where ``gcs:send_named_float`` and ``gcs:send_text`` go.
    params
        Values of the script's parameters (``NAIL_*``) as a parameter file would set them.
    t0_s
        Vehicle time the script is loaded at (s).
    switch
        How the switch pin reads (default: ``nailer.switch_pressed``).
    autopilot_params
        The autopilot's own parameters for the script's ``param:get`` (SYSID_THISMAV,
        SYSID_MYGCS; default: ArduPilot's defaults 1 and 255).
    set_mode
        The vehicle's mode change for the script's ``vehicle:set_mode`` (Copter mode number
        -> accepted); default: every change refused.
    """

    def __init__(
        self,
        nailer: Nailer,
        relay_instance: int = 0,
        on_named_float: Callable[[str, float], None] = lambda name, value: None,
        on_text: Callable[[int, str], None] = lambda severity, text: None,
        params: dict[str, float] | None = None,
        t0_s: float = 0.0,
        switch: Callable[[], bool] | None = None,
        autopilot_params: Callable[[str], float | None] | None = None,
        set_mode: Callable[[int], bool] | None = None,
    ) -> None:
        self.nailer = nailer
        self._switch = switch or nailer.switch_pressed
        self.relay_instance = int(relay_instance)
        preset = dict(params or {})
        if preset.setdefault("NAIL_RELAY", float(relay_instance)) != float(relay_instance):
            raise ValueError(
                f"NAIL_RELAY {preset['NAIL_RELAY']:g} is not the nailer's relay instance "
                f"{relay_instance}: NAIL_RELAY names the one relay the nailer is wired to"
            )
        self.vehicle = ScriptVehicle(
            now_ms=self.ms(t0_s),
            relays={self.relay_instance: nailer.relay_closed()},
            on_named_float=on_named_float,
            on_text=on_text,
            params=ScriptParams(preset, autopilot_params),
        )
        if set_mode is not None:
            self.vehicle.on_set_mode = set_mode
        self._load_ms = self.ms(t0_s)
        self.vehicle.gcs_last_seen_ms = self._load_ms  # seeded, as ArduPilot does at boot
        self.runtime = ScriptRuntime(self.vehicle)
        self._apply_relay()

    @staticmethod
    def ms(t_s: float) -> int:
        """Vehicle time in whole milliseconds (what ``millis()`` counts)."""
        return int(t_s * _MS_PER_S)

    @property
    def params(self) -> ScriptParams:
        """The script's parameters (PARAM_SET changes them)."""
        return self.vehicle.params

    def relay_closed(self) -> bool:
        """Return the trigger relay's state."""
        return self.vehicle.relays[self.relay_instance]

    def _follow_nail_relay(self) -> None:
        """Move the nailer to NAIL_RELAY's instance (opened) when a PARAM_SET changed it."""
        want = self.vehicle.params.get("NAIL_RELAY")
        if want is None or int(want) == self.relay_instance:
            return
        self.relay_instance = int(want)
        self.vehicle.relays = {self.relay_instance: False}
        self._apply_relay()

    def _apply_relay(self) -> None:
        closed = self.vehicle.relays[self.relay_instance]
        if closed != self.nailer.relay_closed():
            self.nailer.set_relay(closed)

    def step(self, t_s: float, armed: bool, mode: int, gcs_last_seen_s: float | None) -> bool:
        """Run the script if due at vehicle time ``t_s`` (s); True when it ran.

        Parameters
        ----------
        t_s : float
            Vehicle time (s).
        armed : bool
            Motors armed.
        mode : int
            Copter mode number.
        gcs_last_seen_s : float or None
            Vehicle time of the last SYSID_MYGCS heartbeat (s); None: none since the script
            loaded. ArduPilot seeds ``gcs:last_seen()`` at boot (it is not 0 before the first
            heartbeat), so None reads as the load time: with no GCS the relay still opens
            NAIL_GCS_TMO after load.
        """
        self._follow_nail_relay()
        now = self.ms(t_s)
        if now < self.runtime.next_ms:
            return False
        v = self.vehicle
        v.armed = bool(armed)
        v.mode = int(mode)
        seen_ms = self._load_ms if gcs_last_seen_s is None else self.ms(gcs_last_seen_s)
        v.gcs_last_seen_ms = max(seen_ms, self._load_ms)
        pin = v.params.get("NAIL_SW_PIN")
        v.pins = {int(pin): self._switch()} if pin is not None else {}
        ran = self.runtime.run_due(now)
        self._apply_relay()
        return ran

    def set_relay_command(self, instance: int, closed: bool) -> bool:
        """MAV_CMD_DO_SET_RELAY as stock ArduPilot does it (latched); False: no such relay.

        The only relay is the nailer's (NAIL_RELAY): another instance is refused.
        """
        self._follow_nail_relay()
        if instance not in self.vehicle.relays:
            return False
        self.vehicle.relays[instance] = bool(closed)
        self._apply_relay()
        return True

    def takes_command(self, command: int) -> bool:
        """Tell whether the script blocked ``command`` from ArduPilot and receives it."""
        v = self.vehicle
        return command in v.blocked_commands and 76 in v.registered_msgids

    def command_long(
        self,
        params: tuple[float, ...],
        command: int,
        sysid: int,
        compid: int,
        target_system: int | None = None,
    ) -> None:
        """Queue a COMMAND_LONG for the script's ``mavlink:receive_chan``.

        ``target_system`` None: addressed to this vehicle (its SYSID_THISMAV).
        """
        if target_system is None:
            target_system = int(self.vehicle.params.lua_get("SYSID_THISMAV") or 1)
        raw = command_long_bytes(params, command, sysid, compid, target_system)
        self.vehicle.deliver_command_long(raw)

    def script_message(self, seq: int, request: int, nail: int, sysid: int = 255) -> None:
        """Queue the protocol's DO_SEND_SCRIPT_MESSAGE (in-process ground stations)."""
        p = (float(NAIL_MSG_ID), float(seq), float(request), float(nail), 0.0, 0.0, 0.0)
        self.command_long(p, MAV_CMD_DO_SEND_SCRIPT_MESSAGE, sysid, 190)
