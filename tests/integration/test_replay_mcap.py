"""`aeroroof replay --mcap`: the flight for Foxglove, read back with the `mcap` reader.

The protobuf messages are decoded with the schemas the file carries (their descriptor sets),
so the test reads what Foxglove would read.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader

from aeroroof.analysis.rundir import read_run_dir
from aeroroof.geometry.tool import tooltip_in_vehicle
from aeroroof.replay.mcap_writer import write_mcap
from aeroroof.replay.track import read_track
from support.replay_runs import FIRE_T, write_hover_run

NS = 1_000_000_000


def _decoder(schema: Any) -> Any:
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for f in fds.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


def _read(path: Path) -> dict[str, list[tuple[int, Any, str]]]:
    """topic -> [(log_time ns, decoded message, schema name)] in file order."""
    out: dict[str, list[tuple[int, Any, str]]] = {}
    classes: dict[int, Any] = {}
    with path.open("rb") as f:
        for schema, channel, msg in make_reader(f).iter_messages(log_time_order=False):
            if schema.encoding == "protobuf":
                cls = classes.setdefault(schema.id, _decoder(schema))
                body = cls.FromString(msg.data)
            else:
                assert channel.message_encoding == "json"
                body = json.loads(msg.data)
            out.setdefault(channel.topic, []).append((msg.log_time, body, schema.name))
    return out


def _rot(q: Any) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w), written out."""
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, list]]:
    d = write_hover_run(tmp_path_factory.mktemp("hover"))
    out = d / "replay.mcap"
    write_mcap(read_track(d), out)
    return d, _read(out)


def test_topics_schemas_and_counts(written: tuple[Path, dict[str, list]]) -> None:
    d, msgs = written
    run = read_run_dir(d)
    n = len(run.telemetry["t"])
    schemas = {topic: {s for _, _, s in rows} for topic, rows in msgs.items()}
    assert schemas == {
        "/tf": {"foxglove.FrameTransform"},
        "/scene": {"foxglove.SceneUpdate"},
        "/setpoint": {"foxglove.PoseInFrame"},
        "/estimate": {"foxglove.PoseInFrame"},
        "/truth": {"foxglove.PoseInFrame"},
        "/tool": {"aeroroof.Tool"},
        "/log": {"foxglove.Log"},
    }
    counts = {topic: len(rows) for topic, rows in msgs.items()}
    fired = sum(r.fired for r in run.nails)
    assert counts == {
        "/tf": 2 + 2 * n,  # world->ground_ned, ground_ned->roof once; vehicle, tip per row
        "/scene": 1 + fired,  # the roof, then one update per nail driven
        "/setpoint": n, "/estimate": n, "/truth": n, "/tool": n,
        "/log": len(run.events),
    }  # fmt: skip


def test_log_times_are_the_recorded_times(written: tuple[Path, dict[str, list]]) -> None:
    d, msgs = written
    t = read_run_dir(d).telemetry["t"]
    for topic in ("/truth", "/estimate", "/tool"):
        got = np.array([lt for lt, _, _ in msgs[topic]])
        assert np.array_equal(got, np.round(t * NS).astype(np.int64)), topic
    every = sorted(lt for rows in msgs.values() for lt, _, _ in rows)
    assert every[0] == 0 and every[-1] == round(t[-1] * NS)
    for topic, rows in msgs.items():
        lts = [lt for lt, _, _ in rows]
        assert lts == sorted(lts), f"{topic}: log times not monotonic"
    first = msgs["/scene"][0][1]
    assert {e.id: e.frame_id for e in first.entities} == {
        "deck": "roof", "shingle": "roof", "vehicle": "vehicle",
    }  # fmt: skip
    (veh,) = [e for e in first.entities if e.id == "vehicle"]
    assert veh.frame_locked and len(veh.cylinders) == 8  # the eight propeller discs
    nail = [(lt, m) for lt, m, _ in msgs["/scene"] if m.entities[0].id == "nail1"]
    assert len(nail) == 1 and nail[0][0] == round(FIRE_T * NS)
    logs = [(lt, m.message) for lt, m, _ in msgs["/log"]]
    assert (round(FIRE_T * NS), "contact -> fired (switch_pressed)") in logs


def test_transforms_match_the_telemetry(written: tuple[Path, dict[str, list]]) -> None:
    d, msgs = written
    run = read_run_dir(d)
    tel, mission = run.telemetry, run.mission
    tf = [m for _, m, _ in msgs["/tf"]]
    by_child: dict[str, list[Any]] = {}
    for m in tf:
        by_child.setdefault(m.child_frame_id, []).append(m)
    (g,) = by_child["ground_ned"]
    assert g.parent_frame_id == "world"
    assert np.allclose(_rot(g.rotation), np.diag([1.0, -1.0, -1.0]), atol=1e-12)
    (r,) = by_child["roof"]
    T = mission.roof.T_R2G()
    p = np.array([r.translation.x, r.translation.y, r.translation.z])
    assert np.allclose(p, mission.roof.corner_G_m, atol=1e-12)
    # the roof's x axis runs up the slope: rising (NED z decreasing) at the slope angle
    x_R = _rot(r.rotation) @ [1.0, 0.0, 0.0]
    assert np.isclose(-x_R[2], np.sin(np.radians(mission.roof.slope_deg)), atol=1e-12)
    assert np.allclose(_rot(r.rotation), T.R, atol=1e-12)
    veh = by_child["vehicle"]
    pos = np.array([[m.translation.x, m.translation.y, m.translation.z] for m in veh])
    assert np.allclose(pos, np.column_stack([tel["x"], tel["y"], tel["z"]]), atol=1e-12)
    psi = mission.roof.psi
    for m in veh[:: len(veh) // 5]:  # level at the roof's yaw: a rotation about z (down)
        assert np.allclose(_rot(m.rotation), [[np.cos(psi), -np.sin(psi), 0],
                                              [np.sin(psi), np.cos(psi), 0], [0, 0, 1]],
                           atol=1e-12)  # fmt: skip
    tip = by_child["tool_tip"][0]
    assert tip.parent_frame_id == "vehicle"
    t_V = tooltip_in_vehicle(mission.tool.w_m, mission.tool.l_m, mission.tool.h_m, mission.delta)
    assert np.allclose([tip.translation.x, tip.translation.y, tip.translation.z], t_V)
    est = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z]
                    for _, m, _ in msgs["/estimate"]])  # fmt: skip
    assert np.allclose(est, np.column_stack([tel["est_x"], tel["est_y"], tel["est_z"]]))
    fz = np.array([m["fz_R_N"] for _, m, _ in msgs["/tool"]])
    assert np.array_equal(fz, tel["tip_fz_r"])
