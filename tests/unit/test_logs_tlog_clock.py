"""A tlog of a vehicle whose clock runs N x the recorder's wall clock (a simulator at N x real
time): setpoints the ground station sent, stamped only by the wall clock, land on the vehicle's
clock where they belong."""

import struct

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from aeroroof.analysis.logs import read_flight_log

SPEEDUP = 10.0
T0_US = 1_700_000_000_000_000
US = 1e6
POS_TYPE_MASK = 0x0C00 | 0x0800  # position, velocity, acceleration; ignore yaw and yaw rate


def test_gcs_setpoints_follow_a_fast_vehicle_clock(tmp_path):
    veh = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    gcs = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    out = bytearray()

    def put(wall_s: float, msg, mav) -> None:
        out.extend(struct.pack(">Q", T0_US + round(wall_s * US)))
        out.extend(msg.pack(mav))

    for k in range(200):
        wall = k * 0.01
        boot_s = 5.0 + SPEEDUP * wall
        put(wall, mavlink.MAVLink_local_position_ned_message(int(boot_s * 1000), boot_s, 0, 0,
                                                             1, 0, 0), veh)  # fmt: skip
        # the GCS commands x = boot time (a ramp), stamped by the wall clock only
        put(wall + 0.001, mavlink.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, 1, POS_TYPE_MASK, boot_s, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0), gcs)  # fmt: skip
    log_path = tmp_path / "fast.tlog"
    log_path.write_bytes(bytes(out))
    log = read_flight_log(log_path)
    tel = log.telemetry
    # time_boot_ms is whole milliseconds: the fitted rate is 10 to that resolution
    assert abs(log.meta["vehicle_clock_rate"] - SPEEDUP) < 1e-4
    ok = np.isfinite(tel["sp_x"])
    assert ok.sum() > 150
    # held setpoint: the command in force at boot time t was sent at most one period earlier
    lag = tel["t"][ok] - tel["sp_x"][ok]
    assert lag.min() > -0.02 and lag.max() < SPEEDUP * 0.01 + 0.02
