"""The flight for Foxglove: an MCAP file with Foxglove's schemas (``foxglove-sdk``).

Every message's log time is the recorded time in nanoseconds (``round(t * 1e9)``; the run's
own clock: simulation time, or the autopilot's clock of a real flight). Topics:

- ``/tf`` (``foxglove.FrameTransform``): ``world`` (Foxglove's z-up, MuJoCo's W =
  North-West-Up) -> ``ground_ned`` (G, a half turn about x) -> ``roof`` (R, the deck's lower
  left corner) once at the start; ``ground_ned`` -> ``vehicle`` (V: the recorded pose) and
  ``vehicle`` -> ``tool_tip`` (the tip contact point, moved by the slide's compression along
  the tool axis) at every sample;
- ``/scene`` (``foxglove.SceneUpdate``): the deck, the shingle with its shingle line (red) and
  tar line (black) in ``roof`` and the vehicle (propeller discs, arms, tool; locked to
  ``vehicle``) at the start, and one entity per nail at its fire time;
- ``/setpoint``, ``/estimate``, ``/truth`` (``foxglove.PoseInFrame`` in ``ground_ned``,
  plottable as ``.pose.position.x`` ...): the position setpoint, the autopilot's estimate and
  the truth (simulation) or motion capture, each only where the run recorded it;
- ``/tool`` (JSON): slide compression (m), force on the roof in R (N);
- ``/log`` (``foxglove.Log``): state transitions and the other events of events.jsonl.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from aeroroof.geometry.rotations import quat_from_matrix
from aeroroof.geometry.tool import tool_axis_in_vehicle, tooltip_in_vehicle
from aeroroof.replay.deps import require
from aeroroof.replay.track import ReplayTrack

__all__ = ["MCAP_TOPICS", "NS_PER_S", "write_mcap"]

NS_PER_S = 1_000_000_000
MCAP_TOPICS = ("/tf", "/scene", "/setpoint", "/estimate", "/truth", "/tool", "/log")
"""Every topic the file may hold (a pose topic is left out when the run lacks it)."""
#: Frame ids.
WORLD, GROUND, ROOF, VEHICLE, TIP = "world", "ground_ned", "roof", "vehicle", "tool_tip"
#: Drawn sizes (m): shingle thickness, line width, nail head diameter and height.
SHINGLE_THICKNESS_M = 0.003
LINE_WIDTH_M = 0.006
NAIL_HEAD_M = (0.0095, 0.0095, 0.002)
#: The vehicle drawn: rotors, disc thickness, arm and tool line widths (m).
ROTORS = 8
PROP_DISC_M = 0.004
ARM_WIDTH_M = 0.02
TOOL_WIDTH_M = 0.04
TOOL_SCHEMA_NAME = "aeroroof.Tool"
TOOL_SCHEMA = {
    "type": "object",
    "properties": {
        "compression_m": {"type": "number", "description": "tool slide compression (m)"},
        "fx_R_N": {"type": "number", "description": "tip force on the roof, x_R (N)"},
        "fy_R_N": {"type": "number", "description": "tip force on the roof, y_R (N)"},
        "fz_R_N": {"type": "number", "description": "tip force on the roof, z_R (N), >0 in"},
    },
}


def _ns(t: float) -> int:
    return round(float(t) * NS_PER_S)


def _stamp(m: Any, t: float) -> Any:
    ns = _ns(t)
    return m.Timestamp(ns // NS_PER_S, ns % NS_PER_S)


def _quat(m: Any, R: np.ndarray) -> Any:
    w, x, y, z = quat_from_matrix(np.asarray(R, float))
    return m.Quaternion(x=float(x), y=float(y), z=float(z), w=float(w))


def _vec(m: Any, p: np.ndarray) -> Any:
    return m.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def _pose(m: Any, p: np.ndarray, R: np.ndarray | None = None) -> Any:
    return m.Pose(position=_vec(m, p), orientation=_quat(m, np.eye(3) if R is None else R))


def _colour(m: Any, rgba: tuple[float, float, float, float]) -> Any:
    return m.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


def _vehicle_entity(m: Any, track: ReplayTrack) -> Any:
    """Draw the vehicle in V, frame-locked: propeller discs, arms and the tool (pivot to tip)."""
    mission = track.mission
    veh, tool = mission.vehicle, mission.tool
    mixer_p = _rotor_points_V(veh.arm_radius_m)
    d = veh.prop_radius_m * 2
    discs = [
        m.CylinderPrimitive(pose=_pose(m, p), size=m.Vector3(x=d, y=d, z=PROP_DISC_M),
                            bottom_scale=1.0, top_scale=1.0, color=_colour(m, (0.1, 0.1, 0.1, 0.4)))
        for p in mixer_p
    ]  # fmt: skip
    arms = [m.Point3(x=0.0, y=0.0, z=0.0) for _ in mixer_p]
    ends = [m.Point3(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in mixer_p]
    pts = [q for pair in zip(arms, ends, strict=True) for q in pair]
    pivot = np.array([0.0, 0.0, tool.h_m])
    tip = tooltip_in_vehicle(tool.w_m, tool.l_m, tool.h_m, mission.delta)
    tool_pts = [m.Point3(x=float(a[0]), y=float(a[1]), z=float(a[2])) for a in (pivot, tip)]
    lines = [
        m.LinePrimitive(type=m.LinePrimitiveLineType.LineList, pose=_pose(m, np.zeros(3)),
                        thickness=ARM_WIDTH_M, points=pts, color=_colour(m, (0.15, 0.15, 0.18, 1))),
        m.LinePrimitive(type=m.LinePrimitiveLineType.LineStrip, pose=_pose(m, np.zeros(3)),
                        thickness=TOOL_WIDTH_M, points=tool_pts,
                        color=_colour(m, (0.95, 0.45, 0.05, 1.0))),
    ]  # fmt: skip
    return m.SceneEntity(timestamp=_stamp(m, track.t0), frame_id=VEHICLE, id="vehicle",
                         frame_locked=True, cylinders=discs, lines=lines)  # fmt: skip


def _rotor_points_V(arm_radius_m: float) -> list[np.ndarray]:
    """Rotor centres in V (m): eight arms at 22.5 + k 45 deg (the S1000's octo-X)."""
    angles = np.radians(22.5 + 45.0 * np.arange(ROTORS))
    return [arm_radius_m * np.array([np.cos(a), np.sin(a), 0.0]) for a in angles]


def _roof_entities(m: Any, track: ReplayTrack) -> list[Any]:
    """Deck, shingle and its lines in the roof frame (R: z into the roof)."""
    roof, s = track.mission.roof, track.mission.shingle
    t0 = track.t0
    L, W, T = roof.deck_length_m, roof.deck_width_m, roof.deck_thickness_m
    deck = m.CubePrimitive(
        pose=_pose(m, np.array([L / 2, W / 2, T / 2])),
        size=_vec(m, np.array([L, W, T])),
        color=_colour(m, (0.78, 0.62, 0.42, 1.0)),
    )
    x0, y0 = s.origin_R_m
    shingle = m.CubePrimitive(
        pose=_pose(
            m, np.array([x0 + s.height_m / 2, y0 + s.length_m / 2, -SHINGLE_THICKNESS_M / 2])
        ),
        size=_vec(m, np.array([s.height_m, s.length_m, SHINGLE_THICKNESS_M])),
        color=_colour(m, (0.3, 0.3, 0.32, 1.0)),
    )
    lines = []
    for x, rgba in ((s.shingle_line_x_m, (0.9, 0.1, 0.1, 1.0)), (s.tar_line_x_m, (0, 0, 0, 1.0))):
        z = -SHINGLE_THICKNESS_M - 0.0005
        lines.append(
            m.LinePrimitive(
                type=m.LinePrimitiveLineType.LineStrip,
                pose=_pose(m, np.zeros(3)),
                thickness=LINE_WIDTH_M,
                points=[m.Point3(x=x, y=y0, z=z), m.Point3(x=x, y=y0 + s.length_m, z=z)],
                color=_colour(m, rgba),
            )
        )
    return [
        m.SceneEntity(timestamp=_stamp(m, t0), frame_id=ROOF, id="deck", cubes=[deck]),
        m.SceneEntity(
            timestamp=_stamp(m, t0), frame_id=ROOF, id="shingle", cubes=[shingle], lines=lines
        ),
    ]


def write_mcap(track: ReplayTrack, out: Path) -> dict[str, int]:
    """Write the MCAP of ``track`` to ``out`` (module docstring); returns messages per topic."""
    foxglove = require("foxglove", "replay", "--mcap")
    from foxglove import channels as ch
    from foxglove import messages as m

    out = Path(out)
    tmp = out.with_name(f".{out.name}.partial")
    tmp.unlink(missing_ok=True)
    ctx = foxglove.Context()
    counts: dict[str, int] = {}

    def log(channel: Any, topic: str, msg: Any, t: float) -> None:
        channel.log(msg, log_time=_ns(t))
        counts[topic] = counts.get(topic, 0) + 1

    mission = track.mission
    T = mission.roof.T_R2G()
    tip_V = tooltip_in_vehicle(mission.tool.w_m, mission.tool.l_m, mission.tool.h_m, mission.delta)
    axis_V = tool_axis_in_vehicle(mission.delta)
    M = np.diag([1.0, -1.0, -1.0])
    writer = foxglove.open_mcap(tmp, context=ctx)
    try:
        tf = ch.FrameTransformChannel("/tf", context=ctx)
        scene = ch.SceneUpdateChannel("/scene", context=ctx)
        logs = ch.LogChannel("/log", context=ctx)
        tool = foxglove.Channel(
            "/tool",
            schema=foxglove.Schema(
                name=TOOL_SCHEMA_NAME, encoding="jsonschema", data=json.dumps(TOOL_SCHEMA).encode()
            ),
            message_encoding="json",
            context=ctx,
        )
        poses = {
            topic: (ch.PoseInFrameChannel(topic, context=ctx), arr)
            for topic, arr in (
                ("/setpoint", track.setpoint_G),
                ("/estimate", track.estimate_G),
                ("/truth", track.truth_G),
            )
            if np.isfinite(arr).all(axis=1).any()
        }
        t0 = track.t0
        for parent, child, p, R in ((WORLD, GROUND, np.zeros(3), M), (GROUND, ROOF, T.t, T.R)):
            log(
                tf,
                "/tf",
                m.FrameTransform(
                    timestamp=_stamp(m, t0),
                    parent_frame_id=parent,
                    child_frame_id=child,
                    translation=_vec(m, p),
                    rotation=_quat(m, R),
                ),
                t0,
            )
        entities = [*_roof_entities(m, track), _vehicle_entity(m, track)]
        log(scene, "/scene", m.SceneUpdate(entities=entities), t0)
        events = sorted(
            [(e.t, 1, e) for e in track.events]
            + [(n.t_fire, 0, n) for n in track.nails if np.isfinite(n.t_fire)],
            key=lambda x: (x[0], x[1]),
        )
        ev = 0
        for i, t in enumerate(track.t):
            t = float(t)
            while ev < len(events) and events[ev][0] <= t:
                _log_event(m, log, logs, scene, events[ev][2], max(events[ev][0], t0))
                ev += 1
            p = track.at(t)
            log(
                tf,
                "/tf",
                m.FrameTransform(
                    timestamp=_stamp(m, t),
                    parent_frame_id=GROUND,
                    child_frame_id=VEHICLE,
                    translation=_vec(m, p.p_G),
                    rotation=_quat(m, p.R_V2G),
                ),
                t,
            )
            tip = tip_V - p.tip_compression * axis_V
            log(
                tf,
                "/tf",
                m.FrameTransform(
                    timestamp=_stamp(m, t),
                    parent_frame_id=VEHICLE,
                    child_frame_id=TIP,
                    translation=_vec(m, tip),
                    rotation=_quat(m, np.eye(3)),
                ),
                t,
            )
            for topic, (chan, arr) in poses.items():
                if np.isfinite(arr[i]).all():
                    log(
                        chan,
                        topic,
                        m.PoseInFrame(
                            timestamp=_stamp(m, t), frame_id=GROUND, pose=_pose(m, arr[i])
                        ),
                        t,
                    )
            f = track.f_tip_R[i]
            log(
                tool,
                "/tool",
                {
                    "compression_m": float(track.tip_compression[i]),
                    "fx_R_N": float(f[0]),
                    "fy_R_N": float(f[1]),
                    "fz_R_N": float(f[2]),
                },
                t,
            )
        for _, _, e in events[ev:]:
            _log_event(m, log, logs, scene, e, float(track.t[-1]))
    finally:
        writer.close()
    tmp.replace(out)
    return counts


def _log_event(m: Any, log: Any, logs: Any, scene: Any, e: Any, t: float) -> None:
    """Log a nail (a scene entity in R at its fire time) or an event (a Log message)."""
    from aeroroof.replay.track import ReplayNail

    if isinstance(e, ReplayNail):
        p = np.asarray(e.p_R, float) - [0.0, 0.0, SHINGLE_THICKNESS_M + NAIL_HEAD_M[2] / 2]
        cyl = m.CylinderPrimitive(
            pose=_pose(m, p),
            size=m.Vector3(x=NAIL_HEAD_M[0], y=NAIL_HEAD_M[1], z=NAIL_HEAD_M[2]),
            bottom_scale=1.0,
            top_scale=1.0,
            color=_colour(m, (0.2, 0.9, 1.0, 1.0)),
        )
        ent = m.SceneEntity(
            timestamp=_stamp(m, t), frame_id=ROOF, id=f"nail{e.nail}", cylinders=[cyl]
        )
        log(scene, "/scene", m.SceneUpdate(entities=[ent]), t)
        return
    level = (
        m.LogLevel.Info if e.kind in ("transition", "fire", "nailer_fire") else m.LogLevel.Warning
    )
    log(logs, "/log", m.Log(timestamp=_stamp(m, t), level=level, message=e.text, name=e.kind), t)
