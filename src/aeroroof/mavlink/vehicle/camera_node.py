"""The companion computer's camera node of the simulated vehicle (``sitl --localisation``).

On a real vehicle the camera and the detector run on the companion computer and only the fix
crosses the link (:mod:`aeroroof.vision.fix_link`). :class:`SimCameraNode` is that node in
``aeroroof sitl --vehicle sim --localisation vision|both``: it answers the ground's frame
requests (MAV_CMD_IMAGE_START_CAPTURE until MAV_CMD_IMAGE_STOP_CAPTURE) and sends each fix
as a DEBUG_FLOAT_ARRAY.

The companion is its own computer, so the camera runs in its own process
(:class:`CompanionProcess`): the simulated camera (:class:`aeroroof.vision.in_flight.
FlightCamera`, frames rendered from the TRUE pose as in ``aeroroof simulate``, then the
detector) renders and detects there while the vehicle's lock-step loop goes on serving
telemetry, heartbeats and the nailer's interlock (in the loop, a frame of tens of ms, the
first of seconds, held them all; on a thread, the GIL did). While frames are asked for, each
tick whose companion is idle hands it the world's true state at that tick (the camera renders
the pose of its exposure, never a later one); the fixes of a job go out when it is done, so a
fix leaves ``latency_s`` after its exposure or when the companion has it, whichever is later,
and the rate in vehicle time falls below ``fix_rate_hz`` when a frame costs more wall time
than ``1 / (fix_rate_hz x speedup)`` (the ground's pre-flight measures it).

The camera runs at its own configured rate (``sim.localisation.vision.fix_rate_hz``, like a
camera with a fixed frame rate); the interval the ground asks for is checked (positive and
finite, else DENIED) but not followed. The messages go out from the vehicle's own component
(the ground takes fixes from any component of the vehicle's system; a real companion would
send them as MAV_COMP_ID_ONBOARD_COMPUTER through the autopilot's routing).
"""

from __future__ import annotations

import math
import multiprocessing as mp
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, Any, Protocol, cast

from aeroroof.config.models import MissionConfig
from aeroroof.config.sim_localisation import VisionFixConfig
from aeroroof.interfaces import VehicleState
from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.vision.fix_link import START_CAPTURE, STOP_CAPTURE, encode_fix_message

if TYPE_CHECKING:
    from aeroroof.sim.world import SimWorld
    from aeroroof.vision.in_flight import CameraFix

__all__ = ["Companion", "CompanionProcess", "SimCameraNode"]

M = mavlink2
START_TIMEOUT_S = 120.0
"""Longest wait for the companion process to import the renderer and build the camera (s)."""
STOP_TIMEOUT_S = 10.0
"""Longest wait for it to free its renderer and end (s), then it is terminated."""


class Companion(Protocol):
    """Where frames are rendered and detected (:class:`CompanionProcess`)."""

    def submit(self, t: float, state: VehicleState) -> None:
        """Expose at vehicle time ``t`` (s) from the true ``state`` then (if due)."""
        ...

    def collect(self) -> list[CameraFix] | None:
        """Return the last job's fixes ready by its ``t``; None while it is still running."""
        ...

    def close(self) -> None:
        """Free the camera and end."""
        ...


class _StateAt:
    """What FlightCamera reads of its world: the true mission, and the true state of a tick."""

    def __init__(self, true_mission: MissionConfig) -> None:
        self.true_mission = true_mission
        self.readout = self
        self.state: VehicleState | None = None

    def true_state(self) -> VehicleState:
        assert self.state is not None
        return self.state


def _companion_main(
    conn: Connection, true_mission: MissionConfig, mission: MissionConfig, cfg: VisionFixConfig,
    seed: int,
) -> None:  # fmt: skip
    """Run the companion process: build the camera, then answer (t, state) jobs until None."""
    from aeroroof.vision.in_flight import FlightCamera

    world = _StateAt(true_mission)
    camera = FlightCamera(cast("SimWorld", world), mission, cfg, seed)  # duck-typed world
    camera.wanted = True  # the node asks only while frames are wanted
    conn.send("ready")
    try:
        while (job := conn.recv()) is not None:
            t, world.state = job
            conn.send(camera.poll(t))
    finally:
        camera.close()


class CompanionProcess:
    """The simulated camera in a process of its own (module doc).

    Parameters
    ----------
    true_mission : MissionConfig
        The world's true scene (what the camera sees).
    mission : MissionConfig
        The believed mission (the shingle the detector matches, the camera's mount).
    cfg : VisionFixConfig
        Rate, latency, binning, lighting.
    seed : int
        The flight's seed (the frames' noise: ``default_rng([seed, CAMERA_RNG_TAG])``).
    """

    def __init__(
        self, true_mission: MissionConfig, mission: MissionConfig, cfg: VisionFixConfig, seed: int
    ) -> None:
        ctx = mp.get_context("spawn")  # no inherited GL or numba state
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(
            target=_companion_main, args=(child, true_mission, mission, cfg, seed),
            name="aeroroof-camera", daemon=True,
        )  # fmt: skip
        self._proc.start()
        child.close()
        if not self._conn.poll(START_TIMEOUT_S) or self._conn.recv() != "ready":
            self._proc.terminate()
            raise RuntimeError(f"camera companion: not ready within {START_TIMEOUT_S:g} s")
        self._busy = False

    def submit(self, t: float, state: VehicleState) -> None:
        """Hand the companion a tick (module doc)."""
        self._conn.send((t, state))
        self._busy = True

    def collect(self) -> list[CameraFix] | None:
        """Return the last job's fixes, [] when none was handed, None while it runs."""
        if not self._busy:
            return []
        if not self._conn.poll():
            return None
        self._busy = False
        return self._conn.recv()

    def close(self) -> None:
        """Let the companion free its renderer and end."""
        try:
            if self._busy:
                self._conn.recv()
            self._conn.send(None)
        except (OSError, EOFError):
            pass
        self._proc.join(STOP_TIMEOUT_S)
        if self._proc.is_alive():
            self._proc.terminate()


class SimCameraNode:
    """Frame requests in, fixes out, for the simulated camera (module doc).

    Parameters
    ----------
    companion : Companion
        Where the frames are made (:class:`CompanionProcess`).
    world : object
        The vehicle's world (its ``readout.true_state()`` at each tick handed over).
    """

    def __init__(self, companion: Companion, world: Any) -> None:
        self.companion = companion
        self.world = world
        self.wanted = False
        self.sent = 0
        self.requests = 0
        self.busy_ticks = 0
        """Ticks that found the companion still at its last frame (-)."""

    def command(self, command: int, params: list[float]) -> int | None:
        """Answer a frame request (the MAV_RESULT), or None when ``command`` is not the camera's."""
        if command == START_CAPTURE:
            interval = float(params[1])
            if not (math.isfinite(interval) and interval > 0.0):
                return M.MAV_RESULT_DENIED
            self.wanted = True
        elif command == STOP_CAPTURE:
            self.wanted = False
        else:
            return None
        self.requests += 1
        return M.MAV_RESULT_ACCEPTED

    def tick(self, t: float) -> list[mavlink2.MAVLink_message]:
        """Collect the companion's last job; hand it tick ``t`` (s) if idle and asked."""
        fixes = self.companion.collect()
        if fixes is None:
            self.busy_ticks += 1
            return []
        out = []
        for fix in fixes:
            out.append(encode_fix_message(fix, self.sent))
            self.sent += 1
        if self.wanted:
            self.companion.submit(t, self.world.readout.true_state())
        return out

    def close(self) -> None:
        """End the companion."""
        self.companion.close()
