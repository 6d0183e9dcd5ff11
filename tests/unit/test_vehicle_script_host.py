"""The interlock script on :class:`NailScriptHost` (the simulated vehicle's side, real lupa):
which relay instance is the nailer's, and the GCS last-seen time the host gives the script."""

from __future__ import annotations

import pytest

from aeroroof.vehicle_script.host import NailScriptHost
from aeroroof.vehicle_script.protocol import NailRequest

GUIDED = 4
GCS_TMO_MS = 2000


class _Wire:
    """A nailer's relay wire and switch (the host's Nailer side)."""

    def __init__(self) -> None:
        self.closed = False

    def relay_closed(self) -> bool:
        return self.closed

    def set_relay(self, closed: bool) -> None:
        self.closed = closed

    def switch_pressed(self) -> bool:
        return False


def test_nail_relay_is_the_one_relay_instance_of_the_nailer() -> None:
    """DO_SET_RELAY on another instance cannot latch the nailer, before or after NAIL_RELAY
    changes; a NAIL_RELAY preset that disagrees with the wiring is refused."""
    with pytest.raises(ValueError, match="NAIL_RELAY 3"):
        NailScriptHost(_Wire(), 0, params={"NAIL_RELAY": 3.0})  # type: ignore[arg-type]
    wire = _Wire()
    host = NailScriptHost(wire, 0, t0_s=60.0)  # type: ignore[arg-type]
    assert not host.set_relay_command(1, True) and not wire.closed
    host.params.set("NAIL_RELAY", 2)
    host.step(60.1, armed=False, mode=0, gcs_last_seen_s=60.0)
    assert host.relay_instance == 2
    assert not host.set_relay_command(0, True) and not wire.closed  # the old instance is gone
    assert host.set_relay_command(2, True) and wire.closed  # stock latch on the nailer's relay
    host.step(60.2, armed=False, mode=0, gcs_last_seen_s=60.0)
    assert not wire.closed  # the script opens what it did not close


def test_gcs_last_seen_is_seeded_at_load_and_ages_out() -> None:
    """No GCS heartbeat since load: last_seen is the load time (as ArduPilot seeds it at
    boot), so the relay may close at first and opens NAIL_GCS_TMO after load."""
    wire = _Wire()
    host = NailScriptHost(  # a long NAIL_HOLD: only the GCS age may open it here
        wire, 0, params={"NAIL_HOLD": 5.0}, t0_s=60.0, switch=lambda: True
    )  # type: ignore[arg-type]
    assert host.vehicle.gcs_last_seen_ms == 60_000
    seq, closed_at = 0, []
    for k in range(1, 300):
        t = 60.0 + 0.01 * k
        if k % 10 == 0 or k == 1:
            seq += 1
            host.script_message(seq, NailRequest.ENABLE, 1 + seq)
        host.step(t, armed=True, mode=GUIDED, gcs_last_seen_s=None)
        if wire.closed:
            closed_at.append(t)
    assert closed_at and closed_at[0] < 60.1
    assert 61.9 <= max(closed_at) <= 60.0 + GCS_TMO_MS / 1000 + 0.0101
