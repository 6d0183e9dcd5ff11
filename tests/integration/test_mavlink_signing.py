"""Acceptance: with signing required, clients with no key or a wrong key cannot arm, change
mode, move the vehicle or fire the nailer; the signed executive link can. And a GCS told to
reject unsigned telemetry does not accept an unsigned vehicle."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from aeroroof.config import ConfigError, load_mission
from aeroroof.guidance.plan import plan_mission
from aeroroof.interfaces import FlightMode, Setpoint
from aeroroof.mavlink.ground.autopilot import MavlinkAutopilot
from aeroroof.mavlink.ground.config import GcsConfig
from aeroroof.mavlink.ground.nailer import MavlinkNailer
from aeroroof.mavlink.link.ardupilot import POS_VEL_ACC_YAW_MASK, mavlink2
from aeroroof.mavlink.link.channel import Channel
from aeroroof.mavlink.link.signing import SigningKey, load_signing_key
from aeroroof.mavlink.link.transport import UdpTransport
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mavlink.vehicle.kinematic import KinematicNailer, KinematicVehicle
from aeroroof.mavlink.vehicle.server import SitlConfig, SitlServer

M = mavlink2
LISTEN_S = 1.0
"""How long an attacker's commands get to take effect (s, wall)."""
TAKEOFF_ALT_M = 2.0
SETTLE_S = 2.0


@pytest.fixture
def key_file(tmp_path: Path) -> Path:
    p = tmp_path / "key.hex"
    p.write_text("00112233445566778899aabbccddeeff" * 2 + "\n")
    return p


@pytest.fixture
def vehicle(key_file: Path) -> Iterator[tuple[SitlServer, KinematicVehicle, KinematicNailer]]:
    plan = plan_mission(load_mission(None, 30.0))
    veh = KinematicVehicle(plan)
    nailer = KinematicNailer(veh, plan)
    server = SitlServer(
        veh, nailer, parse_url("udpin:127.0.0.1:0"), config=SitlConfig(speedup=1.0),
        signing_key=load_signing_key(key_file),
    ).start()  # fmt: skip
    yield server, veh, nailer
    server.stop()


class Attacker:
    """A raw MAVLink client (no key, or its own key)."""

    def __init__(self, port: int, key: SigningKey | None) -> None:
        self.t = UdpTransport(parse_url(f"udpout:127.0.0.1:{port}"))
        peer = self.t.peers()[0]
        self.ch = Channel(lambda b: self.t.send(b, peer), 255, 190, key=key, require_signed=False)
        self.acks: list[int] = []
        self.heard = 0

    def pump(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            for _, data in self.t.recv(0.02):
                for m in self.ch.feed(data):
                    self.heard += 1
                    if m.get_type() == "COMMAND_ACK":
                        self.acks.append(int(m.command))

    def command(self, cmd: int, *p: float) -> None:
        params = [float(x) for x in p] + [0.0] * (7 - len(p))
        self.ch.send(M.MAVLink_command_long_message(1, 1, cmd, 0, *params))

    def attack(self) -> None:
        self.ch.send(
            M.MAVLink_heartbeat_message(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3)
        )
        self.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                     FlightMode.LAND.ardupilot_number)  # fmt: skip
        self.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 0.0, 21196)
        self.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
        self.command(M.MAV_CMD_DO_SET_RELAY, 0, 1)
        # A far-ahead sequence number would make the real ground's messages stale.
        self.command(M.MAV_CMD_DO_SEND_SCRIPT_MESSAGE, 20033, 2.0**23, 1, 1)
        self.ch.send(M.MAVLink_set_mode_message(1, 1, FlightMode.RTL.ardupilot_number))
        self.ch.send(M.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, M.MAV_FRAME_LOCAL_NED, POS_VEL_ACC_YAW_MASK,
            5.0, 5.0, -5.0, 1, 1, 0, 0, 0, 0, 0, 0))  # fmt: skip

    def close(self) -> None:
        self.t.close()


@pytest.mark.slow  # a take-off and hover over UDP at real time, per key
@pytest.mark.parametrize("attacker_key", [None, SigningKey(b"\x01" * 32, "wrong")],
                         ids=["no-key", "wrong-key"])  # fmt: skip
def test_unsigned_and_wrong_key_clients_are_ignored(
    vehicle: tuple[SitlServer, KinematicVehicle, KinematicNailer],
    key_file: Path,
    attacker_key: SigningKey | None,
) -> None:
    server, veh, nailer = vehicle
    port = server.local_address[1]
    bad = Attacker(port, attacker_key)
    try:
        # On the ground, disarmed: nothing the attacker sends takes effect.
        bad.attack()
        bad.pump(LISTEN_S)
        assert bad.acks == []
        assert not veh.armed and veh.mode is FlightMode.STABILIZE and not nailer.relay_closed()
        if attacker_key is None:
            assert bad.heard > 0  # signed telemetry is still readable without the key

        # The signed GCS can fly, and its relay messages reach the vehicle script (which
        # keeps the relay open here: the tip touches nothing, so the switch is released).
        cfg = GcsConfig(connect_timeout_s=5.0, require_signed=True)
        with MavlinkAutopilot(f"udpout:127.0.0.1:{port}", cfg, load_signing_key(key_file)) as ap:
            nl = MavlinkNailer(ap)
            assert ap.set_mode(FlightMode.GUIDED)
            assert ap.arm()
            assert ap.takeoff(TAKEOFF_ALT_M)
            ap.wait_until(ap.time_s() + SETTLE_S)
            hover = veh.p.copy()
            ap.send_setpoint(Setpoint(hover))
            nl.set_relay(True)
            ap.wait_until(ap.time_s() + 0.5)
            assert not nailer.relay_closed()
            seq = ap.named_value("NAILSEQ")
            assert seq is not None and seq[1] == nl.last_sequence >= 1
            nl.set_relay(False)
            ap.wait_until(ap.time_s() + 0.5)
            assert not nailer.relay_closed()
            accepted = nl.last_sequence

            # In the air: the attacker can neither land it, disarm it, move it nor fire.
            bad.attack()
            bad.pump(LISTEN_S)
            assert bad.acks == []
            assert veh.armed and veh.mode is FlightMode.GUIDED
            assert not nailer.relay_closed()
            seq = ap.named_value("NAILSEQ")
            assert seq is not None and seq[1] == accepted  # nothing of the attacker's accepted
            assert np.linalg.norm(veh.p - hover) < 0.05
            assert ap.state().mode is FlightMode.GUIDED
            assert ap.set_mode(FlightMode.LAND)
    finally:
        bad.close()
    assert server.rejected_packets > 0


def test_gcs_rejects_unsigned_telemetry(key_file: Path) -> None:
    plan = plan_mission(load_mission(None, 30.0))
    veh = KinematicVehicle(plan)
    with SitlServer(veh, KinematicNailer(veh, plan), parse_url("udpin:127.0.0.1:0")) as server:
        port = server.local_address[1]
        cfg = GcsConfig(connect_timeout_s=1.5, require_signed=True)
        ap = MavlinkAutopilot(f"udpout:127.0.0.1:{port}", cfg, load_signing_key(key_file))
        with pytest.raises(ConfigError, match="no vehicle"):
            ap.connect()
        # Without require_signed the same key still talks to an unsigned vehicle.
        relaxed = GcsConfig(connect_timeout_s=5.0)
        with MavlinkAutopilot(
            f"udpout:127.0.0.1:{port}", relaxed, load_signing_key(key_file)
        ) as ok:
            assert ok.state().mode is FlightMode.STABILIZE
