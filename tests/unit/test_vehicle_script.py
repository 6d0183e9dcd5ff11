"""The vehicle-side interlock nail_interlock.lua in real Lua (lupa) against the stand-in.

Invariants over random input sequences (hypothesis), checked after every update against an
independent reference of the protocol (what a message with a greater sequence number enables,
when), not against the script's own state:

- the relay is closed only armed, in GUIDED, with the switch pressed, an ENABLE accepted less
  than NAIL_EN_TMO ago and the GCS seen within NAIL_GCS_TMO, or during an accepted TEST pulse
  while disarmed; since the check follows the update that saw the inputs, every open condition
  opens the relay within that one update;
- a stale sequence number (not above the greatest accepted) never enables anything;
- the relay is never closed for longer than NAIL_HOLD (plus one update) within one press;
- at most one fire per nail number in one flight (between disarms).
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aeroroof.vehicle_script.bindings import ScriptVehicle, command_long_bytes
from aeroroof.vehicle_script.host import MAV_CMD_DO_SEND_SCRIPT_MESSAGE
from aeroroof.vehicle_script.protocol import NAIL_MSG_ID, NailRequest
from aeroroof.vehicle_script.runtime import ScriptError, ScriptRuntime, script_source
from support.profiles import examples

GUIDED = 4
SW_PIN = 50
EN_TMO_MS = 300
GCS_TMO_MS = 2000
HOLD_MS = 700
TEST_MS = 150
UPDATE_MS = 10
BOOT_MS = 60_000
"""The script is loaded a minute after boot (a GCS seen at 0 ms would mean never)."""


class Rig:
    """The script on a stand-in vehicle, with a message helper."""

    def __init__(self) -> None:
        self.texts: list[str] = []
        self.floats: dict[str, float] = {}
        self.v = ScriptVehicle(
            now_ms=BOOT_MS,
            on_text=lambda sev, text: self.texts.append(text),
            on_named_float=lambda name, value: self.floats.__setitem__(name, value),
        )
        self.rt = ScriptRuntime(self.v)

    def send(
        self,
        seq: float,
        req: int,
        nail: int,
        msg_id: int = NAIL_MSG_ID,
        sysid: int = 255,
        target: int = 1,
    ) -> None:
        p = (float(msg_id), float(seq), float(req), float(nail), 0.0, 0.0, 0.0)
        cmd = MAV_CMD_DO_SEND_SCRIPT_MESSAGE
        self.v.deliver_command_long(command_long_bytes(p, cmd, sysid, 190, target))

    def step(self, *, armed: bool, mode: int, switch: bool, gcs_age_ms: int | None = 0) -> int:
        now = self.rt.next_ms
        v = self.v
        v.armed, v.mode, v.pins = armed, mode, {SW_PIN: switch}
        v.gcs_last_seen_ms = 0 if gcs_age_ms is None else now - gcs_age_ms
        assert self.rt.run_due(now)
        return now

    @property
    def closed(self) -> bool:
        return self.v.relays[0]


def test_closes_only_with_everything_and_opens_on_each_condition() -> None:
    r = Rig()
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    r.step(**ok)
    assert not r.closed  # no ENABLE yet
    r.send(1, NailRequest.ENABLE, 1)
    r.step(**ok)
    assert r.closed
    for bad in ({"armed": False}, {"mode": 5}, {"switch": False}, {"gcs_age_ms": GCS_TMO_MS + 50}):
        r2 = Rig()
        r2.send(1, NailRequest.ENABLE, 1)
        r2.step(**ok)
        assert r2.closed
        r2.send(2, NailRequest.ENABLE, 1)
        r2.step(**{**ok, **bad})
        assert not r2.closed, bad
        assert any("relay open" in t for t in r2.texts)
    # The enable runs out NAIL_EN_TMO after it was accepted.
    t_en = r.rt.next_ms - UPDATE_MS
    while r.rt.next_ms < t_en + EN_TMO_MS:
        r.step(**ok)
        assert r.closed
    r.step(**ok)
    assert not r.closed and "NAIL: relay open: enable timed out" in r.texts


def test_stale_close_after_open_cannot_close_the_relay() -> None:
    """The race of the issue: a re-sent ENABLE reaches the vehicle after the OPEN."""
    r = Rig()
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    r.send(7, NailRequest.ENABLE, 1)
    r.step(**ok)
    assert r.closed
    r.send(9, NailRequest.OPEN, 0)
    r.send(8, NailRequest.ENABLE, 1)  # decided before the OPEN, on the wire after it
    r.step(**ok)
    assert not r.closed
    for _ in range(40):
        r.send(8, NailRequest.ENABLE, 1)
        r.step(**ok)
        assert not r.closed
    assert r.floats["NAILSEQ"] == 9.0
    assert any("stale seq 8 <= 9" in t for t in r.texts)


def test_hold_limits_one_press_and_one_fire_per_nail() -> None:
    r = Rig()
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    seq = 0
    closed_ms = 0
    for _ in range(200):  # 2 s of 10 Hz ENABLEs for nail 1, tip held down all along
        seq += 1
        r.send(seq, NailRequest.ENABLE, 1)
        r.step(**ok)
        closed_ms += UPDATE_MS if r.closed else 0
    assert HOLD_MS - UPDATE_MS <= closed_ms <= HOLD_MS + UPDATE_MS
    assert r.floats["NAILFIRE"] == 1.0 and r.floats["NAILNAIL"] == 1.0
    # A new press for the same (fired) nail does not close it again; a new nail does.
    r.step(armed=True, mode=GUIDED, switch=False)
    for _ in range(5):
        seq += 1
        r.send(seq, NailRequest.ENABLE, 1)
        r.step(**ok)
        assert not r.closed
    seq += 1
    r.send(seq, NailRequest.ENABLE, 2)
    r.step(**ok)
    assert r.closed


def test_hold_is_per_press_not_per_closure() -> None:
    """A GUIDED flicker reopens the relay; reclosing must not restart NAIL_HOLD."""
    r = Rig()
    seq, closed_ms = 0, 0
    for k in range(300):  # 3 s, tip held down, ENABLE at 10 Hz, every 5th 100 ms not GUIDED
        if k % 10 == 0:
            seq += 1
            r.send(seq, NailRequest.ENABLE, 1 + seq)  # fresh nails: no fire blocks a reclose
        mode = 5 if (k // 10) % 5 == 4 else GUIDED
        r.step(armed=True, mode=mode, switch=True)
        closed_ms += UPDATE_MS if r.closed else 0
    assert HOLD_MS - UPDATE_MS <= closed_ms <= HOLD_MS + UPDATE_MS
    # Released and pressed again: a new press has its own NAIL_HOLD.
    r.step(armed=True, mode=GUIDED, switch=False)
    seq += 1
    r.send(seq, NailRequest.ENABLE, 99)
    r.step(armed=True, mode=GUIDED, switch=True)
    assert r.closed


def test_open_then_enable_of_the_next_nail_in_one_update_opens_and_restarts() -> None:
    """OPEN then ENABLE(n+1) read in the same update: the relay opens for that update and
    nail n+1 fires only NAIL_FIRE_T after it closes again, not on nail n's timer."""
    fire_t_ms = 500
    r = Rig()
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    seq = 0
    for _ in range(40):  # 400 ms together for nail 1 (< NAIL_FIRE_T: no fire yet)
        if r.rt.next_ms % 100 == 0 or seq == 0:
            seq += 1
            r.send(seq, NailRequest.ENABLE, 1)
        r.step(**ok)
    assert r.closed and r.floats["NAILFIRE"] == 0.0
    r.send(seq + 1, NailRequest.OPEN, 0)
    r.send(seq + 2, NailRequest.ENABLE, 2)
    seq += 2
    r.step(**ok)
    assert not r.closed and r.v.relays[0] is False
    for _ in range(80):  # the same press: nail 1's closed time counts toward NAIL_HOLD
        if r.rt.next_ms % 100 == 0:
            seq += 1
            r.send(seq, NailRequest.ENABLE, 2)
        r.step(**ok)
        assert r.floats["NAILFIRE"] == 0.0
    assert not r.closed  # held out
    # A fresh press: nail 2 fires NAIL_FIRE_T after the relay closes, not earlier.
    r.step(armed=True, mode=GUIDED, switch=False)
    reclosed: int | None = None
    for _ in range(80):
        if r.rt.next_ms % 100 == 0 or reclosed is None:
            seq += 1
            r.send(seq, NailRequest.ENABLE, 2)
        now = r.step(**ok)
        if r.closed and reclosed is None:
            reclosed = now
        if r.floats["NAILFIRE"] == 1.0:
            assert reclosed is not None and now - reclosed >= fire_t_ms
            assert r.floats["NAILNAIL"] == 2.0
            break
    else:
        raise AssertionError("nail 2 never fired")


def test_fired_nails_are_per_flight_cleared_on_disarm() -> None:
    """Ground nail numbers restart per session: after a disarm nail 1 may fire again."""
    r = Rig()
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    seq = 0
    for flight in (1, 2):
        for _ in range(80):  # ENABLE nail 1 at 10 Hz, tip held: it fires once
            if r.rt.next_ms % 100 == 0 or seq == 0:
                seq += 1
                r.send(seq, NailRequest.ENABLE, 1)
            r.step(**ok)
        assert r.floats["NAILFIRE"] == float(flight) and r.floats["NAILNAIL"] == 1.0
        r.step(armed=True, mode=GUIDED, switch=False)
        seq += 1
        r.send(seq, NailRequest.ENABLE, 1)
        r.step(**ok)
        assert not r.closed  # the same flight: nail 1 fired already
        r.step(armed=False, mode=GUIDED, switch=False)  # landed, disarmed: the flight ends


def test_test_pulse_only_disarmed() -> None:
    r = Rig()
    r.send(1, NailRequest.TEST, 0)
    closed = []
    for _ in range(30):
        r.step(armed=False, mode=0, switch=False)
        closed.append(r.closed)
    assert 0 < sum(closed) * UPDATE_MS <= 200 and not closed[-1]
    r.send(2, NailRequest.TEST, 0)
    for _ in range(30):
        r.step(armed=True, mode=GUIDED, switch=True)
        assert not r.closed
    assert "NAIL: test refused: armed" in r.texts


def test_test_refused_unless_enabled_released_and_not_flooded() -> None:
    """A TEST needs NAIL_ENABLE, the tip clear and a second since the last pulse."""
    r = Rig()
    r.v.params.set("NAIL_ENABLE", 0)
    r.send(1, NailRequest.TEST, 0)
    r.step(armed=False, mode=0, switch=False)
    assert not r.closed and "NAIL: test refused: NAIL_ENABLE 0" in r.texts
    r.v.params.set("NAIL_ENABLE", 1)
    r.send(2, NailRequest.TEST, 0)
    r.step(armed=False, mode=0, switch=True)
    assert not r.closed and "NAIL: test refused: switch pressed" in r.texts
    # A TEST every 100 ms for 3 s: at most one 150 ms pulse per second.
    seq, closed_ms = 2, []
    for k in range(300):
        if k % 10 == 0:
            seq += 1
            r.send(seq, NailRequest.TEST, 0)
        r.step(armed=False, mode=0, switch=False)
        closed_ms.append(UPDATE_MS if r.closed else 0)
    for start in range(0, 300 - 100 + 1, 10):  # every 1 s window
        assert sum(closed_ms[start : start + 100]) <= TEST_MS + UPDATE_MS
    assert sum(closed_ms) <= 3 * TEST_MS + UPDATE_MS
    assert 0 < sum(closed_ms) and "NAIL: test refused: one pulse per second" in r.texts


def test_only_our_gcs_to_this_vehicle_is_heard() -> None:
    """target_system must be SYSID_THISMAV (1) or 0, the sender SYSID_MYGCS (255)."""
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    for sysid, target, heard in ((255, 1, True), (255, 0, True), (255, 2, False), (42, 1, False)):
        r = Rig()
        r.send(1, NailRequest.ENABLE, 1, sysid=sysid, target=target)
        r.step(**ok)
        assert r.closed is heard, (sysid, target)
        assert r.floats["NAILSEQ"] == (1.0 if heard else 0.0)
        if sysid == 42:
            assert "NAIL: message from sysid 42 ignored (not SYSID_MYGCS)" in r.texts


def test_mavlink_init_queue_holds_a_burst_and_drops_when_full() -> None:
    """mavlink:init(queue_size, num_msgs) in lua_bindings.cpp's order: an ENABLE then an OPEN
    between two updates are both read (a 1-deep queue would drop the OPEN and close)."""
    r = Rig()
    assert (r.v.rx_queue_size, r.v.rx_num_msgs) == (10, 1)
    ok = {"armed": True, "mode": GUIDED, "switch": True}
    r.send(1, NailRequest.ENABLE, 1)
    r.send(2, NailRequest.OPEN, 0)
    r.step(**ok)
    assert not r.closed and r.floats["NAILSEQ"] == 2.0
    for k in range(12):  # 12 into a 10-deep queue: the last 2 are dropped, as ArduPilot does
        r.send(10 + k, NailRequest.OPEN, 0)
    assert len(r.v.command_longs) == 10 and r.v.rx_dropped == 2
    r.step(**ok)
    assert r.floats["NAILSEQ"] == 19.0
    assert not r.v.register_rx_msgid(33)  # num_msgs = 1: COMMAND_LONG only


def test_unknown_binding_and_sandbox_raise() -> None:
    for src in (
        "relay:set(0, 1)\nreturn function() end, 10",
        "os.exit(1)",
        "io.open('x')",
        "local t = millis(); t:wrap()\nreturn function() end, 10",
        "return 5",
    ):
        with pytest.raises(ScriptError):
            ScriptRuntime(ScriptVehicle(), src, "bad.lua")
    v = ScriptVehicle()
    with pytest.raises(ScriptError):  # float where docs.lua has an integer
        ScriptRuntime(v, "relay:on(0.5)\nreturn function() end, 10", "bad.lua")


def test_script_params_and_mission_receive_path() -> None:
    r = Rig()
    assert r.v.params.names()[:7] == [
        "NAIL_ENABLE", "NAIL_RELAY", "NAIL_SW_PIN", "NAIL_EN_TMO", "NAIL_HOLD", "NAIL_GCS_TMO",
        "NAIL_MSG_ID",
    ]  # fmt: skip
    assert r.v.params.get("NAIL_MSG_ID") == NAIL_MSG_ID
    assert 76 in r.v.registered_msgids and 217 in r.v.blocked_commands
    # A mission DO_SEND_SCRIPT_MESSAGE (mission_receive) speaks the same protocol.
    r.v.mission_items.append((0, NAIL_MSG_ID, 3.0, float(NailRequest.ENABLE), 1.0))
    r.step(armed=True, mode=GUIDED, switch=True)
    assert r.closed
    src = script_source()  # the shipped file reads, and it is the interlock the rig ran
    assert src.startswith("--[[\nnail_interlock.lua:") and "return protected, UPDATE_MS" in src


# --------------------------------------------------------------------------- properties
@dataclass(frozen=True)
class Step:
    armed: bool
    mode: int
    switch: bool
    gcs_age_ms: int
    msg: str  # none, enable, stale, open, test
    nail: int
    repeat: int


STEPS = st.builds(
    Step,
    armed=st.booleans(),
    mode=st.sampled_from([GUIDED, GUIDED, GUIDED, 0, 5, 6]),
    switch=st.booleans(),
    gcs_age_ms=st.sampled_from([0, 0, 0, 500, GCS_TMO_MS + 10, 5000]),
    msg=st.sampled_from(["none", "none", "enable", "enable", "stale", "open", "test"]),
    nail=st.integers(1, 3),
    repeat=st.integers(1, 40),
)


@settings(max_examples=examples(150), deadline=None)
@given(st.lists(STEPS, min_size=1, max_size=25))
def test_relay_invariants_over_random_inputs(steps: list[Step]) -> None:
    r = Rig()
    seq = 0
    max_acc = -1
    enable_at: int | None = None  # reference: time the last ENABLE was accepted
    test_at: int | None = None
    pressed_closed_ms = 0
    fires_before = 0.0
    fired_nails: set[int] = set()
    for s in steps:
        for k in range(s.repeat):
            delivered: tuple[int, int] | None = None
            if k == 0 and s.msg != "none":
                if s.msg == "stale":
                    r.send(max(seq - 1, 0), NailRequest.ENABLE, s.nail)
                    delivered = (max(seq - 1, 0), NailRequest.ENABLE)
                else:
                    seq += 1
                    req = {"enable": NailRequest.ENABLE, "open": NailRequest.OPEN,
                           "test": NailRequest.TEST}[s.msg]  # fmt: skip
                    r.send(seq, req, s.nail if req is NailRequest.ENABLE else 0)
                    delivered = (seq, req)
            now = r.step(armed=s.armed, mode=s.mode, switch=s.switch, gcs_age_ms=s.gcs_age_ms)
            if delivered is not None and delivered[0] > max_acc:
                max_acc = delivered[0]
                if delivered[1] == NailRequest.ENABLE:
                    enable_at = now
                elif delivered[1] == NailRequest.OPEN:
                    enable_at = test_at = None
                elif delivered[1] == NailRequest.TEST and not s.armed:
                    test_at = now
            in_test = test_at is not None and not s.armed and now - test_at < TEST_MS
            allowed = (
                s.armed
                and s.mode == GUIDED
                and s.switch
                and enable_at is not None
                and now - enable_at < EN_TMO_MS
                and s.gcs_age_ms <= GCS_TMO_MS
            )
            if r.closed:
                assert allowed or in_test, (s, now, enable_at, test_at)
            if r.closed and s.switch:  # summed over the press, reset only on release
                pressed_closed_ms += UPDATE_MS
            assert pressed_closed_ms <= HOLD_MS + UPDATE_MS
            fires = r.floats.get("NAILFIRE", 0.0)
            if fires > fires_before:
                nail = int(r.floats["NAILNAIL"])
                assert nail not in fired_nails
                fired_nails.add(nail)
                fires_before = fires
            if not s.switch:
                pressed_closed_ms = 0
            if not s.armed:  # a disarm ends the flight: nail numbers may fire again
                fired_nails.clear()


PRESS_TMO_MS = 1000
PRESS_GAP_MS = 1000
RTL = 6
LOITER = 5


def _watchdog_rig(accept: bool = True) -> tuple[Rig, list[tuple[int, int]]]:
    """A rig whose vehicle:set_mode is recorded (and taken when ``accept``)."""
    rig = Rig()
    calls: list[tuple[int, int]] = []

    def set_mode(mode: int) -> bool:
        calls.append((rig.v.now_ms, mode))
        return accept

    rig.v.on_set_mode = set_mode
    return rig, calls


def _press(rig: Rig, ms: int, mode_after_rtl: int = RTL, calls=None, supervise_every=None):
    """Hold the switch ``ms``; the mode reads RTL once the script asked for it (if accepted);
    the ground sends an OPEN every ``supervise_every`` updates (None: never). Returns the
    time of the first pressed update."""
    t0 = None
    seq = [int(rig.floats.get("NAILSEQ", 0)) + 1000]
    for k in range(ms // UPDATE_MS):
        if supervise_every is not None and k % supervise_every == 0:
            seq[0] += 1
            rig.send(seq[0], NailRequest.OPEN.value, 0)
        mode = mode_after_rtl if calls else GUIDED
        t = rig.step(armed=True, mode=mode, switch=True)
        t0 = t if t0 is None else t0
    return t0


def test_press_watchdog_rtl_when_a_press_goes_unsupervised() -> None:
    """No message from the ground for NAIL_PRESS_TMO of a press in GUIDED: one RTL request at
    the first update at or after it, none while the vehicle is in RTL."""
    rig, calls = _watchdog_rig()
    for _ in range(5):
        rig.step(armed=True, mode=GUIDED, switch=False)
    t0 = _press(rig, 3 * PRESS_TMO_MS, calls=calls)
    assert [m for _, m in calls] == [RTL] and calls[0][0] - t0 == PRESS_TMO_MS
    assert any("press unsupervised 1.0 s: RTL" in s for s in rig.texts)


def test_press_watchdog_leaves_a_supervised_press_alone_and_acts_when_the_ground_stops() -> None:
    rig, calls = _watchdog_rig()
    rig.step(armed=True, mode=GUIDED, switch=False)
    # the ground re-sends every 100 ms: a long press it steers is its own business
    _press(rig, 4 * PRESS_TMO_MS, calls=calls, supervise_every=10)
    assert calls == []
    # ... then the ground goes silent mid-press: RTL NAIL_PRESS_TMO after its last message
    seq = 10_000
    rig.send(seq, NailRequest.OPEN.value, 0)
    t_last = rig.step(armed=True, mode=GUIDED, switch=True)
    _press(rig, 2 * PRESS_TMO_MS, calls=calls)
    assert [m for _, m in calls] == [RTL] and calls[0][0] - t_last == PRESS_TMO_MS


def test_press_watchdog_asks_again_each_second_while_refused() -> None:
    rig, calls = _watchdog_rig(accept=False)
    t0 = _press(rig, 3500, mode_after_rtl=GUIDED, calls=calls)
    assert [t - t0 for t, _ in calls] == [1000, 2000, 3000]
    assert sum("RTL refused" in s for s in rig.texts) == 3


def test_press_watchdog_counts_a_chattering_press_as_one() -> None:
    """A tip chattering or rocking on the deck (released for less than the 1 s gap) is one
    press: RTL at NAIL_PRESS_TMO after its first touch, at the first pressed update."""
    rig, calls = _watchdog_rig()
    rig.step(armed=True, mode=GUIDED, switch=False)
    t0 = rig.step(armed=True, mode=GUIDED, switch=True)
    pattern = [(30, False), (20, True), (90, False), (40, True), (50, False), (100, True)]
    for n, pressed in pattern:  # 300 ms pressed, 1.4 s released (in gaps of 0.3-0.9 s)
        for _ in range(n):
            mode = RTL if calls else GUIDED
            rig.step(armed=True, mode=mode, switch=pressed)
    assert len(calls) == 1 and calls[0][1] == RTL
    assert calls[0][0] - t0 >= PRESS_TMO_MS


def test_press_watchdog_ignores_other_modes_a_switch_held_from_disarmed_and_tmo_zero() -> None:
    rig, calls = _watchdog_rig()
    # a long press in LOITER (the pilot's): not ours to end
    for _ in range(3 * PRESS_TMO_MS // UPDATE_MS):
        rig.step(armed=True, mode=LOITER, switch=True)
    for _ in range(PRESS_GAP_MS // UPDATE_MS + 1):
        rig.step(armed=False, mode=GUIDED, switch=False)
    # a switch pressed while disarmed (stuck) and held through arming: not a press
    for _ in range(10):
        rig.step(armed=False, mode=GUIDED, switch=True)
    for _ in range(3 * PRESS_TMO_MS // UPDATE_MS):
        rig.step(armed=True, mode=GUIDED, switch=True)
    assert calls == []
    # NAIL_PRESS_TMO 0 turns the watchdog off (a fresh, watched press)
    for _ in range(PRESS_GAP_MS // UPDATE_MS + 1):
        rig.step(armed=True, mode=GUIDED, switch=False)
    rig.v.params.set("NAIL_PRESS_TMO", 0.0)
    _press(rig, 3 * PRESS_TMO_MS, calls=calls)
    assert calls == []
    rig.v.params.set("NAIL_PRESS_TMO", 1.0)  # and on again: the same press is now acted on
    rig.step(armed=True, mode=GUIDED, switch=True)
    assert [m for _, m in calls] == [RTL]
