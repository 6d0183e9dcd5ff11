"""The companion computer's camera node of the simulated vehicle (``sitl --localisation``).

On a real vehicle the camera and the detector run on the companion computer and only the fix
crosses the link (:mod:`aeroroof.vision.fix_link`). :class:`SimCameraNode` is that node in
``aeroroof sitl --vehicle sim --localisation vision|both``: the simulated camera
(:class:`aeroroof.vision.in_flight.FlightCamera`, frames rendered from the world's TRUE pose,
as in ``aeroroof simulate``) and the detector, exposing frames while the ground asks for them
(MAV_CMD_IMAGE_START_CAPTURE until MAV_CMD_IMAGE_STOP_CAPTURE) and sending each fix as a
DEBUG_FLOAT_ARRAY once it is ready (``latency_s`` after the exposure, the companion's time).

The camera runs at its own configured rate (``sim.localisation.vision.fix_rate_hz``, like a
camera with a fixed frame rate); the interval the ground asks for is checked (positive and
finite, else DENIED) but not followed. The messages go out from the vehicle's own component
(the ground takes fixes from any component of the vehicle's system; a real companion would
send them as MAV_COMP_ID_ONBOARD_COMPUTER through the autopilot's routing).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from aeroroof.mavlink.link.ardupilot import mavlink2
from aeroroof.vision.fix_link import START_CAPTURE, STOP_CAPTURE, encode_fix_message

if TYPE_CHECKING:
    from aeroroof.vision.in_flight import FlightCamera

__all__ = ["SimCameraNode"]

M = mavlink2


class SimCameraNode:
    """Frame requests in, fixes out, for the simulated camera (module doc).

    Parameters
    ----------
    camera : FlightCamera
        The simulated camera on the vehicle's world.
    """

    def __init__(self, camera: FlightCamera) -> None:
        self.camera = camera
        self.sent = 0
        self.requests = 0

    def command(self, command: int, params: list[float]) -> int | None:
        """Answer a frame request (the MAV_RESULT), or None when ``command`` is not the camera's."""
        if command == START_CAPTURE:
            interval = float(params[1])
            if not (math.isfinite(interval) and interval > 0.0):
                return M.MAV_RESULT_DENIED
            self.camera.wanted = True
        elif command == STOP_CAPTURE:
            self.camera.wanted = False
        else:
            return None
        self.requests += 1
        return M.MAV_RESULT_ACCEPTED

    def tick(self, t: float) -> list[mavlink2.MAVLink_message]:
        """Expose if asked and due at vehicle time ``t`` (s); the fixes ready by then, encoded."""
        out = []
        for fix in self.camera.poll(t):
            out.append(encode_fix_message(fix, self.sent))
            self.sent += 1
        return out

    def close(self) -> None:
        """Free the camera's renderer."""
        self.camera.close()
