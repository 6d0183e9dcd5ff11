"""The mocap bridge over loopback: a UDP stand-in source -> the bridge -> a pymavlink vehicle.

Rates are counted on the stand-in's clock (its frame times) and the vehicle's (usec), never on
the wall clock; the latency stamping is checked against the vehicle's own clock, which runs a
known offset from the ground's, to within half the TIMESYNC round trip the bridge measured; the
frames against closed forms.
"""

from __future__ import annotations

import math
import socket
import time

import numpy as np
import pytest
from tests.support.fake_vehicle import FakeVehicle

from aeroroof.cli import main
from aeroroof.mavlink.ground.config import GcsConfig, MocapMessage
from aeroroof.mavlink.ground.connection import GcsLink
from aeroroof.mavlink.link.url import parse_url
from aeroroof.mocap.bridge import BridgeConfig, MocapBridge, TimeSync
from aeroroof.mocap.frames import MocapAxes
from aeroroof.mocap.source import MOCK_BODY, UdpStandInSource, standin_packet

RATE_HZ = 200.0
"""The stand-in's frame rate (Vicon with ArduPilot, realism.md sec. 1)."""
N_FRAMES = 40
LATENCY_S = 0.007
CLOCK_OFFSET_S = 1234.5
"""The fake vehicle's clock minus the ground's monotonic clock (s)."""
US = 1e-6
ANGLE = math.radians(30.0)


def _quat_about(axis: int, angle: float) -> np.ndarray:
    q = np.zeros(4)
    q[0] = math.cos(angle / 2)
    q[1 + axis] = math.sin(angle / 2)
    return q


# (world axes, p_W, q_B2W) -> (p_G, (yaw, pitch, roll)) by hand from the axis layouts:
# Z-up: north = x, east = -y, down = -z; a positive turn about z (up) is a turn to the left,
# i.e. a negative NED yaw; about y (left) the nose goes down, a negative pitch; about x the
# right side goes down, a positive roll. Y-up: north = x, east = z, down = -y; about y (up)
# again a left turn.
CASES = [
    (MocapAxes.ZUP, (1.0, 2.0, 3.0), _quat_about(2, ANGLE), (1.0, -2.0, -3.0), (-ANGLE, 0, 0)),
    (MocapAxes.ZUP, (0.5, 0.0, 1.0), _quat_about(1, ANGLE), (0.5, 0.0, -1.0), (0, -ANGLE, 0)),
    (MocapAxes.ZUP, (0.0, -1.0, 2.0), _quat_about(0, ANGLE), (0.0, 1.0, -2.0), (0, 0, ANGLE)),
    (MocapAxes.YUP, (1.0, 2.0, 3.0), _quat_about(1, ANGLE), (1.0, 3.0, -2.0), (-ANGLE, 0, 0)),
    (MocapAxes.YUP, (1.0, 2.0, 3.0), _quat_about(2, ANGLE), (1.0, 3.0, -2.0), (0, ANGLE, 0)),
]


def _run_bridge(
    axes: MocapAxes, message: MocapMessage, p_W: tuple, q: np.ndarray
) -> tuple[FakeVehicle, MocapBridge, list[float]]:
    with FakeVehicle(clock_offset_s=CLOCK_OFFSET_S) as veh:
        source = UdpStandInSource()
        ts = TimeSync()
        link = GcsLink(
            parse_url(f"udpout:127.0.0.1:{veh.port}"),
            GcsConfig(component_id=197),
            None,
            None,
            ts.on_message,
            lambda _now: None,
            lambda: 0.0,
        )
        link.open()
        try:
            ts.measure(link.send)
            cfg = BridgeConfig(axes=axes, latency_s=LATENCY_S, message=message)
            bridge = MocapBridge(source, link.send, 1, cfg, ts)
            bridge.set_origin()
            t0 = time.monotonic()
            frame_t = [t0 + k / RATE_HZ for k in range(N_FRAMES)]
            tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            tx.sendto(standin_packet(0.0, np.full(3, np.nan), q), source.address)  # a dropout
            for t in frame_t:
                tx.sendto(standin_packet(t, np.array(p_W), q), source.address)
            tx.close()
            bridge.run(max_frames=N_FRAMES, duration_s=10.0)
            kind = message.value
            deadline = time.monotonic() + 5.0
            while len(veh.of_type(kind)) < N_FRAMES:
                assert time.monotonic() < deadline, "the vehicle did not get every frame"
                time.sleep(0.01)
        finally:
            link.close()
            source.close()
    return veh, bridge, frame_t


@pytest.mark.parametrize(("axes", "p_W", "q", "p_G", "euler"), CASES)
def test_vision_position_estimate_rate_stamps_and_frames(
    axes: MocapAxes, p_W: tuple, q: np.ndarray, p_G: tuple, euler: tuple
) -> None:
    veh, bridge, frame_t = _run_bridge(axes, MocapMessage.VISION_POSITION_ESTIMATE, p_W, q)
    msgs = veh.of_type("VISION_POSITION_ESTIMATE")
    assert len(msgs) == N_FRAMES and bridge.stats.dropouts == 1
    # The EKF origin and home, once each.
    assert len(veh.of_type("SET_GPS_GLOBAL_ORIGIN")) == 1
    assert len(veh.of_type("SET_HOME_POSITION")) == 1
    # Rate on the stand-in's clock and on the vehicle's (usec), not the wall clock.
    assert bridge.stats.rate_hz == pytest.approx(RATE_HZ, rel=1e-9)
    usec = np.array([m.usec for m in msgs], float)
    assert np.diff(usec) * US == pytest.approx(np.full(N_FRAMES - 1, 1 / RATE_HZ), abs=1.01 * US)
    # usec = capture time (frame time - latency) on the vehicle clock, to within half the
    # TIMESYNC round trip (the vehicle stamped its reply between our send and our receive).
    ts = bridge.timesync
    assert ts.offset_s is not None and abs(ts.offset_s - CLOCK_OFFSET_S) <= ts.rtt_s / 2
    expected = (np.array(frame_t) - LATENCY_S + CLOCK_OFFSET_S) / US
    assert np.max(np.abs(usec - expected)) * US <= ts.rtt_s / 2 + 1.01 * US
    m = msgs[0]
    assert (m.x, m.y, m.z) == pytest.approx(p_G, abs=1e-6)
    assert (m.yaw, m.pitch, m.roll) == pytest.approx(euler, abs=1e-6)


def test_odometry_quaternion_is_scalar_first_ned() -> None:
    """A 30 deg left turn in a Z-up world is q_V2G = (cos 15, 0, 0, -sin 15) in NED/FRD."""
    veh, bridge, _ = _run_bridge(MocapAxes.ZUP, MocapMessage.ODOMETRY, (1, 2, 3), CASES[0][2])
    msgs = veh.of_type("ODOMETRY")
    assert len(msgs) == N_FRAMES and bridge.stats.frames == N_FRAMES
    half = ANGLE / 2
    assert list(msgs[0].q) == pytest.approx([math.cos(half), 0, 0, -math.sin(half)], abs=1e-6)
    assert (msgs[0].x, msgs[0].y, msgs[0].z) == pytest.approx((1, -2, -3), abs=1e-6)


def test_cli_streams_the_motioncapture_mock(tmp_path) -> None:
    """`aeroroof mocap --system mock` end to end: origin once, poses, a stats file."""
    stats = tmp_path / "mocap.json"
    with FakeVehicle() as veh:
        rc = main(
            ["mocap", "--system", "mock", "--host", "localhost", "--body", MOCK_BODY,
             "--connect", f"udpout:127.0.0.1:{veh.port}", "--duration", "2.5",
             "--stats", str(stats)]
        )  # fmt: skip
        time.sleep(0.1)
    assert rc == 0
    assert len(veh.of_type("SET_GPS_GLOBAL_ORIGIN")) == 1
    vpe = veh.of_type("VISION_POSITION_ESTIMATE")
    assert len(vpe) > 2 and all((m.x, m.y, m.z) == (0.0, 0.0, 0.0) for m in vpe)
    assert stats.is_file()
    # The bridge is a companion (the vehicle's system 1, component 197), never SYSID_MYGCS
    # 255: its heartbeats must not keep the vehicle's GCS failsafe and NAIL_GCS_TMO fed.
    beats = veh.of_type("HEARTBEAT")
    assert beats and {(m.get_srcSystem(), m.get_srcComponent()) for m in beats} == {(1, 197)}


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--system", "bogus"),
        ("--host", "127.0.0.1"),  # with --system qualisys: nothing listens there
        ("--body", "nosuch"),
        ("--connect", "carrier-pigeon:1"),
    ],
)
def test_bad_system_host_body_url_exit_2(option: str, value: str, capsys) -> None:
    args = {"--system": "mock", "--host": "localhost", "--body": MOCK_BODY}
    args["--connect"] = "udpout:127.0.0.1:9"
    args[option] = value
    if option == "--host":
        args["--system"] = "qualisys"
    argv = ["mocap"] + [x for kv in args.items() for x in kv]
    try:
        rc = main(argv)
    except SystemExit as stop:  # argparse's own refusal of a choice
        rc = stop.code
    out = capsys.readouterr()
    assert rc == 2
    assert option in out.out + out.err
    assert "Traceback" not in out.out + out.err


def test_without_timesync_the_ground_clock_is_stamped() -> None:
    """A vehicle that ignores TIMESYNC: usec is the capture time on the ground's clock."""
    with FakeVehicle(timesync=False) as veh:
        source = UdpStandInSource()
        ts = TimeSync()
        link = GcsLink(
            parse_url(f"udpout:127.0.0.1:{veh.port}"), GcsConfig(component_id=197), None, None,
            ts.on_message, lambda _now: None, lambda: 0.0,
        )  # fmt: skip
        link.open()
        try:
            ts.measure(link.send, samples=2, timeout_s=0.2)
            bridge = MocapBridge(source, link.send, 1, BridgeConfig(latency_s=LATENCY_S), ts)
            tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            t = 100.0
            tx.sendto(standin_packet(t, np.zeros(3), np.array([1.0, 0, 0, 0])), source.address)
            tx.close()
            bridge.run(max_frames=1, duration_s=5.0)
            deadline = time.monotonic() + 5.0
            while not veh.of_type("VISION_POSITION_ESTIMATE"):
                assert time.monotonic() < deadline
                time.sleep(0.01)
        finally:
            link.close()
            source.close()
    assert ts.offset_s is None and "no TIMESYNC" in bridge.summary()
    usec = veh.of_type("VISION_POSITION_ESTIMATE")[0].usec
    assert abs(usec - (t - LATENCY_S) * 1e6) <= 1.0  # whole microseconds
