"""A small pymavlink vehicle on 127.0.0.1 for ground-side tests (mocap bridge, pre-flight).

It sends HEARTBEAT (and, when asked, the telemetry a pre-flight reads), answers TIMESYNC with
its own clock (the ground's monotonic clock plus ``clock_offset_s``), PARAM_REQUEST_READ of the
names in ``params``, and the vehicle script's TEST request (DO_SEND_SCRIPT_MESSAGE 20033,
request 2, a sequence number above the last) with NAILRLY 1 then 0 as NAMED_VALUE_FLOAT and
reports NAILSEQ, like the Lua interlock does; ``test_mode``
makes it misbehave (``stuck``: the relay stays 1; ``fires``: NAILFIRE counts up). Everything it
receives is kept in ``received``.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from pymavlink import mavutil

from aeroroof.mavlink.link.ardupilot import mavlink2

M = mavlink2

NS_PER_S = 1_000_000_000


class FakeVehicle:
    """See the module docstring; use as a context manager."""

    def __init__(
        self,
        clock_offset_s: float = 0.0,
        params: dict[str, float] | None = None,
        telemetry: bool = False,
        test_mode: str = "ok",
        sensors_health_mask: int = 0,
        timesync: bool = True,
    ) -> None:
        self.conn: Any = mavutil.mavlink_connection(
            "udpin:127.0.0.1:0", source_system=1, source_component=1, dialect="ardupilotmega"
        )
        self.port = self.conn.port.getsockname()[1]
        self.offset_ns = round(clock_offset_s * NS_PER_S)
        self.params = dict(params or {})
        self.telemetry = telemetry
        self.test_mode = test_mode
        self.unhealthy = sensors_health_mask
        self.timesync = timesync
        self.received: list[Any] = []
        self.fires = 0.0
        self.relay = 0.0
        self.switch = 0.0
        self.last_seq = 0.0
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._t0 = time.monotonic()

    def __enter__(self) -> FakeVehicle:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(2.0)
        self.conn.close()

    def of_type(self, name: str) -> list[Any]:
        with self._lock:
            return [m for m in self.received if m.get_type() == name]

    def press_by_hand(self, hold_s: float = 0.3) -> None:
        """The operator presses the tip now and releases it ``hold_s`` later (NAILSW 1, 0)."""
        self.switch = 1.0

        def release() -> None:
            time.sleep(hold_s)
            self.switch = 0.0

        threading.Thread(target=release, daemon=True).start()

    def _boot_ms(self) -> int:
        return int((time.monotonic() - self._t0) * 1000)

    def _named(self, name: str, value: float) -> None:
        self.conn.mav.named_value_float_send(self._boot_ms(), name.encode(), value)

    def _periodic(self) -> None:
        mav = self.conn.mav
        mav.heartbeat_send(M.MAV_TYPE_OCTOROTOR, M.MAV_AUTOPILOT_ARDUPILOTMEGA, 0, 4, 3)
        if not self.telemetry:
            return
        t = self._boot_ms()
        mav.local_position_ned_send(t, 0, 0, 0, 0, 0, 0)
        mav.attitude_send(t, 0, 0, 0, 0, 0, 0)
        sensors = M.MAV_SYS_STATUS_PREARM_CHECK | M.MAV_SYS_STATUS_SENSOR_VISION_POSITION
        sensors |= M.MAV_SYS_STATUS_SENSOR_3D_GYRO
        mav.sys_status_send(
            sensors, sensors, sensors & ~self.unhealthy, 0, 24000, -1, 90, 0, 0, 0, 0, 0, 0
        )
        flags = M.EKF_ATTITUDE | M.EKF_VELOCITY_HORIZ | M.EKF_POS_HORIZ_REL | M.EKF_POS_VERT_ABS
        mav.ekf_status_report_send(flags, 0, 0, 0, 0, 0)
        if "NAIL_ENABLE" in self.params:
            self._named("NAILFIRE", self.fires)
            self._named("NAILSW", self.switch)
            self._named("NAILRLY", self.relay)
            self._named("NAILSEQ", self.last_seq)

    def _handle(self, msg: Any) -> None:
        mav = self.conn.mav
        kind = msg.get_type()
        if kind == "TIMESYNC" and msg.tc1 == 0 and self.timesync:
            mav.timesync_send(time.monotonic_ns() + self.offset_ns, msg.ts1)
        elif kind == "PARAM_REQUEST_READ":
            name = msg.param_id.rstrip("\x00")
            if name in self.params:
                mav.param_value_send(
                    name.encode(), self.params[name], M.MAV_PARAM_TYPE_REAL32, len(self.params), 0
                )
        elif kind == "PARAM_SET":
            name = msg.param_id.rstrip("\x00")
            if name in self.params:
                self.params[name] = float(msg.param_value)
                mav.param_value_send(
                    name.encode(), self.params[name], M.MAV_PARAM_TYPE_REAL32, len(self.params), 0
                )
        elif (
            kind == "COMMAND_LONG"
            and msg.command == M.MAV_CMD_DO_SEND_SCRIPT_MESSAGE
            and msg.param1 == 20033
            and msg.param3 == 2
            and msg.param2 > self.last_seq  # the script ignores a stale sequence number
        ):
            self.last_seq = float(msg.param2)
            self.relay = 1.0
            self._named("NAILRLY", self.relay)
            if self.test_mode == "fires":
                self.fires += 1
                self._named("NAILFIRE", self.fires)
            if self.test_mode != "stuck":
                self.relay = 0.0
                self._named("NAILRLY", self.relay)

    def _run(self) -> None:
        next_hb = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if now >= next_hb:
                next_hb = now + 0.1
                self._periodic()
            msg = self.conn.recv_match(blocking=True, timeout=0.02)
            if msg is None or msg.get_type() == "BAD_DATA":
                continue
            with self._lock:
                self.received.append(msg)
            self._handle(msg)
