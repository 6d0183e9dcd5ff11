"""Run a vehicle script in ``lupa`` against a :class:`~.bindings.ScriptVehicle`.

ArduPilot's contract: loading the script runs its top level, which returns ``update, ms``; the
scheduler calls ``update()`` again ``ms`` after the previous run started, and each call returns
the next ``(function, ms)``. :meth:`ScriptRuntime.run_due` does that on the host's vehicle
clock: a call at vehicle time ``now_ms`` runs the script once if it is due.

Sandbox: the script sees only the bindings of :mod:`~aeroroof.vehicle_script.bindings` and
Lua's own math/string/table/utf8 (no os, io, package, load, debug, Python).
"""

from __future__ import annotations

import importlib
from importlib import resources
from typing import Any

from aeroroof.vehicle_script.bindings import LUA_PRELUDE, ScriptVehicle

lua54: Any = importlib.import_module("lupa.lua54")
"""Lua 5.4 (ArduPilot 4.5 runs 5.4 semantics), imported by name: the module ships no stubs."""

__all__ = ["SCRIPT_NAME", "ScriptError", "ScriptRuntime", "script_source"]

SCRIPT_NAME = "nail_interlock.lua"
"""The interlock script shipped in this package."""


class ScriptError(RuntimeError):
    """The script used a binding ArduPilot lacks, raised, or broke the scheduler contract."""


def script_source(name: str = SCRIPT_NAME) -> str:
    """Return the text of a script shipped in this package."""
    return resources.files("aeroroof.vehicle_script").joinpath(name).read_text(encoding="utf-8")


class ScriptRuntime:
    """One loaded script and its schedule.

    Parameters
    ----------
    vehicle
        The vehicle the bindings read and write (its ``now_ms`` is the load time).
    source
        Lua source (default: the shipped interlock).
    chunk_name
        Name in Lua error messages.

    Raises
    ------
    ScriptError
        The script does not compile, fails at load, or does not return ``function, ms``.
    """

    def __init__(
        self, vehicle: ScriptVehicle, source: str | None = None, chunk_name: str = SCRIPT_NAME
    ) -> None:
        self.vehicle = vehicle
        self.runs = 0
        self._lua = lua54.LuaRuntime(
            register_eval=False, register_builtins=False, unpack_returned_tuples=True
        )
        v = vehicle
        ends: dict[str, Any] = {
            "unknown": v.unknown,
            "now_ms": lambda: int(v.now_ms),
            "armed": lambda: bool(v.armed),
            "mode": lambda: int(v.mode),
            "set_mode": self._set_mode,
            "gpio_read": lambda pin: bool(v.pins.get(int(pin), False)),
            "relay_set": v.relay_set,
            "relay_get": v.relay_get,
            "relay_enabled": lambda i: int(i) in v.relays,
            "gcs_last_seen_ms": lambda: int(v.gcs_last_seen_ms),
            "named_float": lambda name, value: v.on_named_float(str(name), float(value)),
            "text": lambda sev, text: v.on_text(int(sev), str(text)),
            "add_table": lambda k, prefix, n: v.params.add_table(int(k), str(prefix), int(n)),
            "add_param": lambda k, i, name, d: v.params.add_param(int(k), int(i), str(name), d),
            "param_get": lambda name: v.params.lua_get(str(name)),
            "mavlink_init": lambda q, n: v.mavlink_init(int(q), int(n)),
            "register_rx_msgid": self._register,
            "block_command": self._block,
            "pop_command_long": v.pop_command_long,
            "pop_mission_item": v.pop_mission_item,
        }
        py = self._lua.table_from(ends)
        env = self._lua.execute(LUA_PRELUDE, py)
        loader = self._lua.execute(
            "local src, name, env = ...\n"
            "local f, err = load(src, '@' .. name, 't', env)\n"
            "if f == nil then return nil, err end\n"
            "return f",
            source if source is not None else script_source(),
            chunk_name,
            env,
        )
        if isinstance(loader, tuple) or loader is None:
            raise ScriptError(f"{chunk_name} does not compile: {loader}")
        # Only the prelude's environment is visible from here on: drop the globals that gave
        # it its library (load, the Python ends) from the runtime's own table.
        g = self._lua.globals()
        for k in ("load", "loadfile", "dofile", "require", "package", "os", "io", "debug"):
            g[k] = None
        self._fn, self.next_ms = self._call(loader, chunk_name + " (load)")

    def _set_mode(self, mode: int) -> bool:
        # ArduPilot's vehicle:get_mode() reads the new mode at once after an accepted change.
        ok = bool(self.vehicle.on_set_mode(int(mode)))
        if ok:
            self.vehicle.mode = int(mode)
        return ok

    def _register(self, msgid: int) -> bool:
        return self.vehicle.register_rx_msgid(int(msgid))

    def _block(self, command: int) -> bool:
        self.vehicle.blocked_commands.add(int(command))
        return True

    def _call(self, fn: Any, what: str) -> tuple[Any, int]:
        try:
            out = fn()
        except lupa_errors() as exc:
            raise ScriptError(f"{what}: {exc}") from exc
        if self.vehicle.binding_errors:
            raise ScriptError(f"{what}: unknown bindings {self.vehicle.binding_errors}")
        if not isinstance(out, tuple) or len(out) != 2:
            raise ScriptError(f"{what}: must return function, ms; got {out!r}")
        nxt, ms = out
        if not (isinstance(ms, int | float) and ms >= 0):
            raise ScriptError(f"{what}: bad reschedule {ms!r} ms")
        return nxt, int(self.vehicle.now_ms) + int(ms)

    def run_due(self, now_ms: int) -> bool:
        """Run ``update`` once if it is due at vehicle time ``now_ms`` (ms); True when it ran."""
        if now_ms < self.next_ms:
            return False
        self.vehicle.now_ms = int(now_ms)
        self._fn, self.next_ms = self._call(self._fn, "update")
        self.runs += 1
        return True


def lupa_errors() -> tuple[type[BaseException], ...]:
    """Return the exceptions a Lua call can raise through lupa."""
    return (lua54.LuaError,)
