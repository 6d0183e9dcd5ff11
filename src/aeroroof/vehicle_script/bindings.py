"""A stand-in for exactly the ArduPilot scripting bindings ``nail_interlock.lua`` uses.

Reference: ArduPilot's ``libraries/AP_Scripting/docs/docs.lua`` (4.5). Each binding keeps the
name, the argument types and the return types docs.lua gives:

==========================================  ==============================================
``millis()``                                uint32_t_ud (``:tofloat()``, ``:toint()``), ms
``mission_receive()``                       uint32_t_ud, integer, number, number, number
                                            (or nil): DO_SEND_SCRIPT_MESSAGE items of a
                                            running mission (time, param1 = id, p2..p4)
``arming:is_armed()``                       boolean
``vehicle:get_mode()``                      integer (Copter mode number, GUIDED = 4)
``vehicle:set_mode(mode)``                  boolean (the mode change was accepted)
``gpio:read(pin)`` / ``gpio:pinMode(pin,    boolean / nothing
mode)``
``relay:on(i)`` ``relay:off(i)``            nothing; ``i`` from 0 (0 = RELAY1)
``relay:get(i)`` / ``relay:enabled(i)``     integer (uint8_t 0/1) / boolean
``gcs:last_seen()``                         uint32_t_ud: ms of the last heartbeat from
                                            SYSID_MYGCS (seeded at boot, not 0, before
                                            the first one)
``gcs:send_named_float(name, value)``       NAMED_VALUE_FLOAT
``gcs:send_text(severity, text)``           STATUSTEXT
``param:add_table(key, prefix, n)``         boolean
``param:add_param(key, idx, name, dflt)``   boolean
``param:get(name)``                         number or nil (the script's own, or the
                                            autopilot's: SYSID_THISMAV, SYSID_MYGCS)
``mavlink:init(queue_size, num_msgs)``      nothing: rx queue depth and how many msgids may
                                            be registered, each 0..25 (lua_bindings.cpp's
                                            ``lua_mavlink_init`` reads them in this order)
``mavlink:register_rx_msgid(id)``           boolean
``mavlink:receive_chan()``                  string (mavlink_message_t bytes), integer
                                            (channel), uint32_t_ud (time) or nil
``mavlink:block_command(id)``               boolean
==========================================  ==============================================

Anything else (a global, a method, a ``uint32_t_ud`` method) raises a Lua error and is recorded
in :attr:`ScriptVehicle.binding_errors`, so a test fails where the script reaches for a binding
this stand-in (and therefore, as far as we checked, ArduPilot) does not have. Integer arguments
must have an integer representation, as ``luaL_checkinteger`` demands.

The Python side is :class:`ScriptVehicle`: the vehicle state the bindings read and the sinks
they write to; the host (a simulated vehicle) sets its fields before each update.
"""

from __future__ import annotations

import struct
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = [
    "AUTOPILOT_DEFAULTS",
    "LUA_PRELUDE",
    "ScriptParams",
    "ScriptVehicle",
    "command_long_bytes",
]

MAVLINK_MESSAGE_T_BYTES = 2 + 7 + 3 + 264 + 2 + 13
"""sizeof(mavlink_message_t): checksum, 7 header bytes, 24-bit msgid, payload64[33], ck, sig."""


def command_long_bytes(
    params: tuple[float, ...], command: int, sysid: int, compid: int, target_system: int = 1
) -> bytes:
    """Pack a COMMAND_LONG as the ``mavlink_message_t`` bytes ``mavlink:receive_chan`` returns.

    Parameters
    ----------
    params : tuple of 7 float
        param1..param7.
    command : int
        MAV_CMD.
    sysid, compid : int
        Sender (header bytes 8 and 9 of ``mavlink_message_t``).
    target_system : int
        COMMAND_LONG's target_system (0: broadcast).
    """
    payload = struct.pack("<7fHBBB", *params, command, target_system, 1, 0)
    head = struct.pack("<HBBBBBBB", 0, 0xFD, len(payload), 0, 0, 0, sysid, compid)
    msgid = (76).to_bytes(3, "little")
    body = head + msgid + payload
    return body + bytes(MAVLINK_MESSAGE_T_BYTES - len(body))


AUTOPILOT_DEFAULTS: dict[str, float] = {"SYSID_THISMAV": 1.0, "SYSID_MYGCS": 255.0}
"""The autopilot parameters the script reads, at ArduPilot's defaults (stand-in without one)."""


class ScriptParams:
    """The parameters a script adds with ``param:add_table`` / ``param:add_param``.

    Names are ``prefix + name`` (at most 16 characters, as AP_Param allows); ``preset`` values
    (what the parameter file on the SD card holds) replace the defaults when added.
    ``autopilot`` answers ``param:get`` for the vehicle's own parameters (default:
    :data:`AUTOPILOT_DEFAULTS`); :meth:`get` itself returns only the script's.
    """

    def __init__(
        self,
        preset: dict[str, float] | None = None,
        autopilot: Callable[[str], float | None] | None = None,
    ) -> None:
        self._tables: dict[int, tuple[str, int]] = {}
        self._values: dict[str, float] = {}
        self._preset = dict(preset or {})
        self._autopilot = autopilot or AUTOPILOT_DEFAULTS.get

    def add_table(self, key: int, prefix: str, n: int) -> bool:
        """``param:add_table``: False if the key or prefix is taken or ``n`` is out of 1..63."""
        if key in self._tables or any(p == prefix for p, _ in self._tables.values()):
            return False
        if not 1 <= n <= 63 or not 0 <= key <= 200:
            return False
        self._tables[key] = (prefix, n)
        return True

    def add_param(self, key: int, idx: int, name: str, default: float) -> bool:
        """``param:add_param``: False without the table, or an index/name out of range."""
        if key not in self._tables:
            return False
        prefix, n = self._tables[key]
        full = prefix + name
        if not 1 <= idx <= n or len(full) > 16:
            return False
        self._values[full] = float(self._preset.get(full, default))
        return True

    def get(self, name: str) -> float | None:
        """Value of ``name`` (None when no script added it)."""
        return self._values.get(name)

    def lua_get(self, name: str) -> float | None:
        """``param:get``: the script's parameter, else the autopilot's (None: neither)."""
        if name in self._values:
            return self._values[name]
        value = self._autopilot(name)
        return None if value is None else float(value)

    def set(self, name: str, value: float) -> float | None:
        """Set an added parameter (a PARAM_SET); the value, or None when unknown."""
        if name not in self._values:
            return None
        self._values[name] = float(value)
        return self._values[name]

    def names(self) -> list[str]:
        """Return the added parameter names, in the order they were added."""
        return list(self._values)


@dataclass
class ScriptVehicle:
    """What the bindings read and write: the host sets the inputs before each update.

    Attributes
    ----------
    now_ms : int
        Vehicle time since boot (ms), what ``millis()`` returns (wrapped to uint32).
    armed : bool
        ``arming:is_armed()``.
    mode : int
        ``vehicle:get_mode()`` (Copter numbers).
    pins : dict of int to bool
        ``gpio:read`` per pin (an unset pin reads False).
    relays : dict of int to bool
        Relay instance (from 0) -> closed; ``relay:enabled`` is True for the keys present.
    gcs_last_seen_ms : int
        ``gcs:last_seen()`` (ms; the host seeds it with the load time, as ArduPilot seeds
        it at boot).
    command_longs : deque
        The script's mavlink receive queue (bytes, channel) for ``mavlink:receive_chan``: the
        host delivers with :meth:`deliver_command_long`, which (as ArduPilot's ObjectBuffer)
        drops a message when the queue holds ``rx_queue_size`` already or msgid 76 is not
        registered; the script pops.
    rx_queue_size, rx_num_msgs : int
        What ``mavlink:init`` set (0 before: no queue, nothing can be registered).
    mission_items : deque
        (time ms, id, p2, p3, p4) for ``mission_receive``.
    on_named_float, on_text : callable
        Sinks of ``gcs:send_named_float(name, value)`` and ``gcs:send_text(severity, text)``.
    on_set_mode : callable
        ``vehicle:set_mode(mode)``: asks the vehicle for Copter mode ``mode``; True when it
        changed (the default refuses every change).
    params : ScriptParams
        The script's parameters.
    binding_errors : list of str
        Bindings the script used that do not exist here.
    """

    now_ms: int = 0
    armed: bool = False
    mode: int = 0
    pins: dict[int, bool] = field(default_factory=dict)
    relays: dict[int, bool] = field(default_factory=lambda: {0: False})
    gcs_last_seen_ms: int = 0
    command_longs: deque[tuple[bytes, int]] = field(default_factory=deque)
    mission_items: deque[tuple[int, int, float, float, float]] = field(default_factory=deque)
    on_named_float: Callable[[str, float], None] = lambda name, value: None
    on_text: Callable[[int, str], None] = lambda severity, text: None
    on_set_mode: Callable[[int], bool] = lambda mode: False
    params: ScriptParams = field(default_factory=ScriptParams)
    binding_errors: list[str] = field(default_factory=list)
    registered_msgids: set[int] = field(default_factory=set)
    rx_queue_size: int = 0
    rx_num_msgs: int = 0
    rx_dropped: int = 0
    blocked_commands: set[int] = field(default_factory=set)

    # -- the Python ends of the bindings (called from LUA_PRELUDE)
    def unknown(self, what: str) -> None:
        """Record a binding the script used that does not exist."""
        self.binding_errors.append(what)

    def relay_set(self, instance: int, on: bool) -> None:
        """``relay:on`` / ``relay:off`` (an instance not configured does nothing)."""
        if instance in self.relays:
            self.relays[instance] = bool(on)

    def relay_get(self, instance: int) -> int:
        """``relay:get``: 1 closed, 0 open (or not configured)."""
        return int(self.relays.get(instance, False))

    def mavlink_init(self, queue_size: int, num_msgs: int) -> None:
        """``mavlink:init(queue_size, num_msgs)``: both 0..25 (``get_uint32(L, i, 0, 25)``).

        As in ArduPilot, the first call allocates; a later one changes nothing.
        """
        for what, n in (("queue_size", queue_size), ("num_msgs", num_msgs)):
            if not 0 <= n <= 25:
                raise ValueError(f"mavlink:init: {what} {n} out of 0..25")
        if self.rx_queue_size == 0 and self.rx_num_msgs == 0:
            self.rx_queue_size, self.rx_num_msgs = int(queue_size), int(num_msgs)

    def register_rx_msgid(self, msgid: int) -> bool:
        """``mavlink:register_rx_msgid``: False once ``num_msgs`` ids are registered."""
        if msgid in self.registered_msgids:
            return True
        if len(self.registered_msgids) >= self.rx_num_msgs:
            return False
        self.registered_msgids.add(int(msgid))
        return True

    def deliver_command_long(self, raw: bytes, channel: int = 0) -> bool:
        """Queue a COMMAND_LONG for the script; False: dropped (full or not registered)."""
        if 76 not in self.registered_msgids:
            return False
        if len(self.command_longs) >= self.rx_queue_size:
            self.rx_dropped += 1
            return False
        self.command_longs.append((raw, channel))
        return True

    def pop_command_long(self) -> bytes | None:
        """Next COMMAND_LONG for ``mavlink:receive_chan`` (None: none, or not registered)."""
        if 76 not in self.registered_msgids or not self.command_longs:
            return None
        return self.command_longs.popleft()[0]

    def pop_mission_item(self) -> tuple[int, int, float, float, float] | None:
        """Next mission DO_SEND_SCRIPT_MESSAGE for ``mission_receive``."""
        return self.mission_items.popleft() if self.mission_items else None


LUA_PRELUDE = r"""
local py = ...
local function strict(name)
  return {
    __index = function(_, k)
      py.unknown(name .. "." .. tostring(k))
      error("ArduPilot has no binding " .. name .. ":" .. tostring(k), 2)
    end,
    __newindex = function(_, k)
      py.unknown("assign " .. name .. "." .. tostring(k))
      error("cannot assign " .. name .. "." .. tostring(k), 2)
    end,
  }
end
local function int_arg(x, what)
  local i = math.tointeger(x)
  if i == nil then error(what .. ": number has no integer representation", 3) end
  return i
end
local function num_arg(x, what)
  if type(x) ~= "number" then error(what .. ": number expected, got " .. type(x), 3) end
  return x
end
local function str_arg(x, what)
  if type(x) ~= "string" then error(what .. ": string expected, got " .. type(x), 3) end
  return x
end
local U32 = {}
local u32_methods = {
  tofloat = function(self) return self.v + 0.0 end,
  toint = function(self) return self.v end,
}
U32.__index = function(_, k)
  local m = u32_methods[k]
  if m == nil then
    py.unknown("uint32_t_ud." .. tostring(k))
    error("uint32_t_ud has no method " .. tostring(k), 2)
  end
  return m
end
local function u32(v) return setmetatable({ v = math.tointeger(v) % 4294967296 }, U32) end

local B = {}
B.millis = function() return u32(py.now_ms()) end
B.mission_receive = function()
  local t, id, a, b, c = py.pop_mission_item()
  if t == nil then return nil end
  return u32(t), math.tointeger(id), a + 0.0, b + 0.0, c + 0.0
end
local function object(name, methods)
  return setmetatable(methods, strict(name))
end
B.arming = object("arming", { is_armed = function(_) return py.armed() end })
B.vehicle = object("vehicle", {
  get_mode = function(_) return math.tointeger(py.mode()) end,
  set_mode = function(_, mode) return py.set_mode(int_arg(mode, "vehicle:set_mode")) end,
})
B.gpio = object("gpio", {
  read = function(_, pin) return py.gpio_read(int_arg(pin, "gpio:read")) end,
  pinMode = function(_, pin, mode)
    int_arg(pin, "gpio:pinMode"); int_arg(mode, "gpio:pinMode")
  end,
})
B.relay = object("relay", {
  on = function(_, i) py.relay_set(int_arg(i, "relay:on"), true) end,
  off = function(_, i) py.relay_set(int_arg(i, "relay:off"), false) end,
  get = function(_, i) return math.tointeger(py.relay_get(int_arg(i, "relay:get"))) end,
  enabled = function(_, i) return py.relay_enabled(int_arg(i, "relay:enabled")) end,
})
B.gcs = object("gcs", {
  last_seen = function(_) return u32(py.gcs_last_seen_ms()) end,
  send_named_float = function(_, name, v)
    str_arg(name, "gcs:send_named_float"); num_arg(v, "gcs:send_named_float")
    if #name > 10 then error("gcs:send_named_float: name longer than 10", 2) end
    py.named_float(name, v + 0.0)
  end,
  send_text = function(_, sev, text)
    py.text(int_arg(sev, "gcs:send_text"), str_arg(text, "gcs:send_text"))
  end,
})
B.param = object("param", {
  add_table = function(_, key, prefix, n)
    local w = "param:add_table"
    return py.add_table(int_arg(key, w), str_arg(prefix, w), int_arg(n, w))
  end,
  add_param = function(_, key, idx, name, default)
    local w = "param:add_param"
    return py.add_param(int_arg(key, w), int_arg(idx, w), str_arg(name, w), num_arg(default, w))
  end,
  get = function(_, name) return py.param_get(str_arg(name, "param:get")) end,
})
B.mavlink = object("mavlink", {
  init = function(_, queue_size, num_msgs)
    py.mavlink_init(int_arg(queue_size, "mavlink:init"), int_arg(num_msgs, "mavlink:init"))
  end,
  register_rx_msgid = function(_, id)
    return py.register_rx_msgid(int_arg(id, "mavlink:register_rx_msgid"))
  end,
  block_command = function(_, id)
    return py.block_command(int_arg(id, "mavlink:block_command"))
  end,
  receive_chan = function(_)
    local raw = py.pop_command_long()
    if raw == nil then return nil end
    return raw, 0, u32(py.now_ms())
  end,
})
-- Lua's own library as ArduPilot's scripting offers it (no os, io, package, load*, debug).
local lib = { "assert", "error", "ipairs", "next", "pairs", "pcall", "print", "select",
              "tonumber", "tostring", "type", "xpcall", "setmetatable", "getmetatable",
              "rawequal", "rawget", "rawlen", "rawset", "math", "string", "table", "utf8" }
for _, k in ipairs(lib) do
  B[k] = _G[k]
end
B.print = function(text) py.text(7, tostring(text)) end
B._G = B
return setmetatable(B, strict("_G"))
"""
"""Lua that builds the binding environment; called with a table of the Python ends."""
