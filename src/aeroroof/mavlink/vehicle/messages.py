"""Telemetry the simulated vehicle sends, built from a :class:`VehicleState` as ArduPilot does.

Positions are NED in G about home (the take-off point); GLOBAL_POSITION_INT places G on the
Earth at a configurable home (flat-Earth offsets, exact enough for a roof). Streams and the
legacy REQUEST_DATA_STREAM groups follow ArduPilot's GCS_MAVLink.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from aeroroof.interfaces import FlightMode, VehicleState
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.units import CM_PER_M, MM_PER_M, MS_PER_S, PERCENT, US_PER_S

__all__ = ["DATA_STREAM_GROUPS", "DEFAULT_INTERVALS_S", "STREAM_IDS", "Home", "TelemetryBuilder"]

EARTH_RADIUS_M = 6_378_137.0
"""WGS-84 equatorial radius (m), for the flat-Earth home offsets."""
E7 = 1e7
CELLS = 6
"""6S LiPo (the S1000's pack)."""
CELL_EMPTY_V = 3.5
CELL_FULL_V = 4.2
UINT16_UNKNOWN = 0xFFFF
INT16_UNKNOWN = 0x7FFF
MAVLINK_VERSION = 3
ARDUPILOT_VERSION = (4 << 24) | (5 << 16) | (0 << 8) | mavlink2.FIRMWARE_VERSION_TYPE_OFFICIAL
"""flight_sw_version we claim: Copter 4.5.0 official (only the behaviour we model)."""

_SENSORS = (
    mavlink2.MAV_SYS_STATUS_SENSOR_3D_GYRO
    | mavlink2.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | mavlink2.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
    | mavlink2.MAV_SYS_STATUS_AHRS
    | mavlink2.MAV_SYS_STATUS_SENSOR_BATTERY
    | mavlink2.MAV_SYS_STATUS_SENSOR_VISION_POSITION
)
_EKF_GOOD = (
    mavlink2.EKF_ATTITUDE
    | mavlink2.EKF_VELOCITY_HORIZ
    | mavlink2.EKF_VELOCITY_VERT
    | mavlink2.EKF_POS_HORIZ_REL
    | mavlink2.EKF_POS_HORIZ_ABS
    | mavlink2.EKF_POS_VERT_ABS
    | mavlink2.EKF_PRED_POS_HORIZ_REL
    | mavlink2.EKF_PRED_POS_HORIZ_ABS
)
_CAPABILITIES = (
    mavlink2.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    | mavlink2.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
    | mavlink2.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    | mavlink2.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
)

M = mavlink2
DEFAULT_INTERVALS_S: dict[int, float] = {
    M.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
    M.MAVLINK_MSG_ID_SYS_STATUS: 1.0,
    M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 1.0,
    M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 0.25,
    M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 0.25,
    M.MAVLINK_MSG_ID_ATTITUDE: 0.25,
}
"""Streams a new peer gets before it asks for any (vehicle clock, s)."""

DATA_STREAM_GROUPS: dict[int, tuple[int, ...]] = {
    M.MAV_DATA_STREAM_EXTENDED_STATUS: (
        M.MAVLINK_MSG_ID_SYS_STATUS,
        M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE,
        M.MAVLINK_MSG_ID_BATTERY_STATUS,
    ),
    M.MAV_DATA_STREAM_POSITION: (
        M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
        M.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    ),
    M.MAV_DATA_STREAM_EXTRA1: (M.MAVLINK_MSG_ID_ATTITUDE,),
    M.MAV_DATA_STREAM_EXTRA3: (
        M.MAVLINK_MSG_ID_EKF_STATUS_REPORT,
        M.MAVLINK_MSG_ID_SYSTEM_TIME,
    ),
}
"""REQUEST_DATA_STREAM groups (MAV_DATA_STREAM_ALL is their union)."""

STREAM_IDS: frozenset[int] = frozenset(
    {
        M.MAVLINK_MSG_ID_HEARTBEAT,
        M.MAVLINK_MSG_ID_SYS_STATUS,
        M.MAVLINK_MSG_ID_BATTERY_STATUS,
        M.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
        M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
        M.MAVLINK_MSG_ID_ATTITUDE,
        M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE,
        M.MAVLINK_MSG_ID_EKF_STATUS_REPORT,
        M.MAVLINK_MSG_ID_SYSTEM_TIME,
        M.MAVLINK_MSG_ID_RELAY_STATUS,
        M.MAVLINK_MSG_ID_AUTOPILOT_VERSION,
    }
)
"""Message ids :meth:`TelemetryBuilder.by_id` builds: the only ones a stream can carry."""


@dataclass(frozen=True)
class Home:
    """Where G's origin (the take-off point) is on the Earth."""

    lat_deg: float = -35.363261
    lon_deg: float = 149.165230
    alt_amsl_m: float = 584.0


@dataclass(frozen=True)
class NailerReport:
    """What the vehicle knows about the nailer."""

    switch: bool
    relay: bool
    fires: int


class TelemetryBuilder:
    """Encodes the vehicle's telemetry messages.

    Parameters
    ----------
    home
        Home position for GLOBAL_POSITION_INT.
    """

    def __init__(self, home: Home | None = None) -> None:
        self.home = home or Home()

    @staticmethod
    def boot_ms(t_s: float) -> int:
        """time_boot_ms of vehicle time ``t_s`` (s)."""
        return round(t_s * MS_PER_S)

    def heartbeat(self, st: VehicleState, failsafe: bool) -> mavlink2.MAVLink_message:
        """Build HEARTBEAT: an ArduPilot octorotor in ``st.mode`` (CRITICAL in the failsafe)."""
        base = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | M.MAV_MODE_FLAG_STABILIZE_ENABLED
        if st.mode is FlightMode.GUIDED:
            base |= M.MAV_MODE_FLAG_GUIDED_ENABLED
        if st.armed:
            base |= M.MAV_MODE_FLAG_SAFETY_ARMED
        status = M.MAV_STATE_ACTIVE if st.armed else M.MAV_STATE_STANDBY
        if failsafe:
            status = M.MAV_STATE_CRITICAL
        return M.MAVLink_heartbeat_message(
            M.MAV_TYPE_OCTOROTOR,
            M.MAV_AUTOPILOT_ARDUPILOTMEGA,
            base,
            st.mode.ardupilot_number,
            status,
            MAVLINK_VERSION,
        )

    @staticmethod
    def _voltage_mv(st: VehicleState) -> int:
        cell = CELL_EMPTY_V + (CELL_FULL_V - CELL_EMPTY_V) * st.battery_fraction
        return int(CELLS * cell * MM_PER_M)

    def sys_status(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build SYS_STATUS: sensor health, pack voltage (mV) and battery remaining (%)."""
        health = (
            _SENSORS
            if st.position_healthy
            else _SENSORS & ~(M.MAV_SYS_STATUS_SENSOR_VISION_POSITION)
        )
        return M.MAVLink_sys_status_message(
            _SENSORS, _SENSORS, health, 0, self._voltage_mv(st), -1,
            round(st.battery_fraction * PERCENT), 0, 0, 0, 0, 0, 0,
        )  # fmt: skip

    def battery_status(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build BATTERY_STATUS: the pack voltage in the first cell slot (mV) and remaining (%)."""
        volts = [self._voltage_mv(st)] + [UINT16_UNKNOWN] * 9
        return M.MAVLink_battery_status_message(
            0, M.MAV_BATTERY_FUNCTION_ALL, M.MAV_BATTERY_TYPE_LIPO, INT16_UNKNOWN, volts,
            -1, -1, -1, round(st.battery_fraction * PERCENT),
        )  # fmt: skip

    def local_position(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build LOCAL_POSITION_NED: position (m) and velocity (m/s) in G, NED."""
        p, v = st.p_G, st.v_G
        return M.MAVLink_local_position_ned_message(
            self.boot_ms(st.t), float(p[0]), float(p[1]), float(p[2]),
            float(v[0]), float(v[1]), float(v[2]),
        )  # fmt: skip

    def attitude(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build ATTITUDE: roll, pitch, yaw of V in G (rad) and body rates in V (rad/s)."""
        yaw, pitch, roll = (float(x) for x in st.euler)
        w = st.omega_V
        return M.MAVLink_attitude_message(
            self.boot_ms(st.t), roll, pitch, yaw, float(w[0]), float(w[1]), float(w[2])
        )

    def global_position(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build GLOBAL_POSITION_INT: G placed at :attr:`home` by flat-Earth offsets.

        Latitude and longitude in degE7, altitudes AMSL and above home (mm), velocity in G, NED
        (cm/s) and heading (cdeg).
        """
        h = self.home
        n, e, d = (float(x) for x in st.p_G)
        lat = h.lat_deg + math.degrees(n / EARTH_RADIUS_M)
        lon = h.lon_deg + math.degrees(e / (EARTH_RADIUS_M * math.cos(math.radians(h.lat_deg))))
        hdg = round(math.degrees(st.euler[0]) % 360.0 * PERCENT)
        v = st.v_G * CM_PER_M
        return M.MAVLink_global_position_int_message(
            self.boot_ms(st.t), round(lat * E7), round(lon * E7),
            round((h.alt_amsl_m - d) * MM_PER_M), round(-d * MM_PER_M),
            round(v[0]), round(v[1]), round(v[2]), hdg,
        )  # fmt: skip

    @staticmethod
    def extended_sys_state(st: VehicleState) -> mavlink2.MAVLink_message:
        """Build EXTENDED_SYS_STATE: on the ground, landing (in LAND) or in the air."""
        if st.landed:
            landed = M.MAV_LANDED_STATE_ON_GROUND
        elif st.mode is FlightMode.LAND:
            landed = M.MAV_LANDED_STATE_LANDING
        else:
            landed = M.MAV_LANDED_STATE_IN_AIR
        return M.MAVLink_extended_sys_state_message(M.MAV_VTOL_STATE_UNDEFINED, landed)

    @staticmethod
    def ekf_status(st: VehicleState) -> mavlink2.MAVLink_message:
        """Build EKF_STATUS_REPORT: position flags set while the position is healthy, else not."""
        flags = _EKF_GOOD if st.position_healthy else M.EKF_ATTITUDE
        return M.MAVLink_ekf_status_report_message(flags, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    def system_time(self, st: VehicleState) -> mavlink2.MAVLink_message:
        """Build SYSTEM_TIME: wall-clock Unix time (us) and the vehicle's time_boot_ms."""
        return M.MAVLink_system_time_message(int(time.time() * US_PER_S), self.boot_ms(st.t))

    def relay_status(
        self, t_s: float, rep: NailerReport, instance: int
    ) -> mavlink2.MAVLink_message:
        """Build RELAY_STATUS at vehicle time ``t_s`` (s): relay ``instance``, set when closed."""
        return M.MAVLink_relay_status_message(
            self.boot_ms(t_s), int(rep.relay) << instance, 1 << instance
        )

    @staticmethod
    def autopilot_version() -> mavlink2.MAVLink_message:
        """Build AUTOPILOT_VERSION: our protocol capabilities and the Copter version we claim."""
        zeros8 = [0] * 8
        return M.MAVLink_autopilot_version_message(
            _CAPABILITIES, ARDUPILOT_VERSION, 0, 0, 0, zeros8, zeros8, zeros8, 0, 0, 0
        )

    def by_id(
        self, msg_id: int, st: VehicleState, failsafe: bool, rep: NailerReport, relay: int
    ) -> list[mavlink2.MAVLink_message]:
        """Build the message(s) of a stream id; empty for ids we do not stream."""
        makers = {
            M.MAVLINK_MSG_ID_HEARTBEAT: lambda: [self.heartbeat(st, failsafe)],
            M.MAVLINK_MSG_ID_SYS_STATUS: lambda: [self.sys_status(st)],
            M.MAVLINK_MSG_ID_BATTERY_STATUS: lambda: [self.battery_status(st)],
            M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: lambda: [self.local_position(st)],
            M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: lambda: [self.global_position(st)],
            M.MAVLINK_MSG_ID_ATTITUDE: lambda: [self.attitude(st)],
            M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: lambda: [self.extended_sys_state(st)],
            M.MAVLINK_MSG_ID_EKF_STATUS_REPORT: lambda: [self.ekf_status(st)],
            M.MAVLINK_MSG_ID_SYSTEM_TIME: lambda: [self.system_time(st)],
            M.MAVLINK_MSG_ID_RELAY_STATUS: lambda: [self.relay_status(st.t, rep, relay)],
            M.MAVLINK_MSG_ID_AUTOPILOT_VERSION: lambda: [self.autopilot_version()],
        }
        make = makers.get(msg_id)
        return make() if make is not None else []
