--[[
nail_interlock.lua: aeroroof's vehicle-side nailgun interlock for stock ArduPilot 4.5+.

Copy to the SD card's APM/scripts (see INSTALL.md). The script owns the nailgun's trigger
relay (relay instance NAIL_RELAY, 0 = RELAY1 as relay:on/off number them). It closes the relay
ONLY while all hold:
  armed (arming:is_armed()), GUIDED (vehicle:get_mode() == 4), tooltip switch pressed
  (gpio:read(NAIL_SW_PIN)), a fresh ENABLE from the ground station (accepted less than
  NAIL_EN_TMO ago, for a nail number that has not fired yet in this flight: the fired set is
  cleared when the vehicle disarms), the GCS seen within NAIL_GCS_TMO
  (gcs:last_seen(): heartbeats from SYSID_MYGCS) and the relay closed for less than NAIL_HOLD
  in this press (summed over every closure of the press, reset only when the switch releases).
It opens the relay at the first update after any of them stops holding, and on a ground OPEN.

Press watchdog: a press is supervised by the ground, which re-sends its current request (ENABLE
or OPEN) every 100 ms while it sees the switch pressed. A press (the switch closing while armed,
then held; releases shorter than PRESS_GAP_MS do not end it, so a tip chattering or rocking on
the deck is one press) that goes NAIL_PRESS_TMO in GUIDED without any message accepted from the
ground means the ground is dead or cut off while the tool is on the deck. Its last GUIDED target
then lies beyond the deck (a press is commanded into it): the position controller's integrator
winds the throttle down, the vehicle sits on its tool, the land detector calls it landed, and
the GCS failsafe then disarms it on the roof (ArduCopter keeps land_complete in the auto modes
until a take-off, so RTL after that no longer lifts it). So the script asks for RTL
(vehicle:set_mode) first, at most once a second until the vehicle takes it; RTL's target moves
off the deck (its climb first: set RTL_CLIMB_MIN). A live ground never lets a press go
unsupervised, so a long press the ground is still steering (a gated relay, a retry) is left to
the ground.

Vehicle -> ground: NAMED_VALUE_FLOAT NAILSW, NAILRLY, NAILFIRE, NAILSEQ, NAILNAIL on change
and at REPORT_HZ; STATUSTEXT for every refusal and every reason the relay opens.
]]

local PARAM_TABLE_KEY = 87
local PARAM_PREFIX = "NAIL_"
local MODE_GUIDED = 4
local MODE_RTL = 6
local REQ_OPEN = 0
local REQ_ENABLE = 1
local REQ_TEST = 2
local MAV_CMD_DO_SEND_SCRIPT_MESSAGE = 217
local COMMAND_LONG_ID = 76
local UPDATE_MS = 10
local REPORT_MS = 200
local TEST_PULSE_MS = 150
local PRESS_GAP_MS = 1000 -- a release shorter than this does not end a press (the watchdog)
local RTL_RETRY_MS = 1000 -- a refused RTL is asked again after this long
local TEST_GAP_MS = 1000 -- at most one TEST pulse per second (a TEST flood cannot hold it closed)
local MAX_MSGS_PER_UPDATE = 20
local SEV_CRITICAL = 2
local SEV_WARNING = 4
local SEV_INFO = 6

assert(param:add_table(PARAM_TABLE_KEY, PARAM_PREFIX, 9), "NAIL: cannot add param table")
local function add_param(index, name, default)
  assert(param:add_param(PARAM_TABLE_KEY, index, name, default), "NAIL: cannot add " .. name)
end
add_param(1, "ENABLE", 1)      -- 0: relay always open
add_param(2, "RELAY", 0)       -- relay instance (0 = RELAY1)
add_param(3, "SW_PIN", 50)     -- gpio pin of the tooltip switch (50 = AUX1 on a Pixhawk)
add_param(4, "EN_TMO", 0.3)    -- s, an ENABLE lets the relay close this long
add_param(5, "HOLD", 0.7)      -- s, most the relay stays closed in one press
add_param(6, "GCS_TMO", 2.0)   -- s, GCS heartbeat age that counts as link loss (1 Hz beats)
add_param(7, "MSG_ID", 20033)  -- param1 of our DO_SEND_SCRIPT_MESSAGE
add_param(8, "FIRE_T", 0.5)    -- s, relay and switch together before the tool fires
add_param(9, "PRESS_TMO", 1.0) -- s, a press unsupervised this long in GUIDED: RTL (0: off)

local function p(name)
  return param:get(PARAM_PREFIX .. name)
end

local have_mavlink = mavlink ~= nil
if have_mavlink then
  -- (queue_size, num_msgs) as lua_bindings.cpp's lua_mavlink_init reads them: a receive queue
  -- of 10 messages (ENABLEs at 10 Hz, read at 100 Hz) and one registered msgid (COMMAND_LONG).
  mavlink:init(10, 1)
  mavlink:register_rx_msgid(COMMAND_LONG_ID)
  mavlink:block_command(MAV_CMD_DO_SEND_SCRIPT_MESSAGE)
end

local last_seq = -1
local enable_until_ms = -1
local enable_nail = 0
local fired = {}
local fires = 0
local last_fire_nail = 0
local test_until_ms = -1
local last_test_ms = -1
local relay_closed = false
local sw_was = false
local armed_was = false
local close_start_ms = -1
local press_closed_ms = 0 -- closed time of this press before the current closure (NAIL_HOLD)
local together_ms = -1
local held_out = false
local force_open = nil -- why the next update must open the relay (an OPEN, a change of nail)
local fire_this_press = false
local press_start_ms = -1 -- when the current press began (the press watchdog)
local last_pressed_ms = -1 -- when the switch last read pressed
local press_watched = false
local rtl_asked_ms = -1 -- when the watchdog last asked for RTL in this press (-1: not yet)
local last_msg_ms = -1 -- when the last message from the ground was accepted
local refused_told = 0
local next_report_ms = 0
local last_sent = {}
local refused_sender_told = -1

local function text(severity, msg)
  gcs:send_text(severity, "NAIL: " .. msg)
end

local function handle(now, msg_id, seq, req, nail)
  if msg_id ~= p("MSG_ID") then
    return
  end
  if seq <= last_seq then
    text(SEV_WARNING, string.format("stale seq %.0f <= %.0f ignored", seq, last_seq))
    return
  end
  last_seq = seq
  last_msg_ms = now
  if req == REQ_OPEN then
    enable_until_ms = -1
    test_until_ms = -1
    force_open = "ground OPEN"
  elseif req == REQ_ENABLE then
    if nail < 1 then
      text(SEV_WARNING, "enable refused: nail number < 1")
    elseif fired[nail] then
      -- Not renewed (the enable it had runs out); said once per nail, not at the resend rate.
      if refused_told ~= nail then
        refused_told = nail
        text(SEV_WARNING, string.format("enable refused: nail %.0f already fired", nail))
      end
    else
      if nail ~= enable_nail and relay_closed then
        force_open = "new nail" -- the fire timer of one nail never counts for the next
      end
      enable_nail = nail
      enable_until_ms = now + p("EN_TMO") * 1000
    end
  elseif req == REQ_TEST then
    if p("ENABLE") < 1 then
      text(SEV_WARNING, "test refused: NAIL_ENABLE 0")
    elseif arming:is_armed() then
      text(SEV_CRITICAL, "test refused: armed")
    elseif gpio:read(math.floor(p("SW_PIN"))) then
      -- The tip pressed: a loaded nailer would fire. The test runs with the tip clear.
      text(SEV_CRITICAL, "test refused: switch pressed")
    elseif test_until_ms >= 0 or (last_test_ms >= 0 and now - last_test_ms < TEST_GAP_MS) then
      text(SEV_WARNING, "test refused: one pulse per second")
    else
      last_test_ms = now
      test_until_ms = now + TEST_PULSE_MS
      text(SEV_INFO, "test pulse")
    end
  else
    text(SEV_WARNING, string.format("unknown request %.0f", req))
  end
end

local function receive(now)
  for _ = 1, MAX_MSGS_PER_UPDATE do
    local t_ms, id, seq, req, nail = mission_receive()
    if t_ms == nil then
      break
    end
    handle(now, id, seq, req, nail)
  end
  if not have_mavlink then
    return
  end
  for _ = 1, MAX_MSGS_PER_UPDATE do
    local raw = mavlink:receive_chan()
    if raw == nil then
      break
    end
    -- mavlink_message_t: checksum (2), magic, len, flags x2, seq, sysid, compid (7), msgid (3),
    -- then COMMAND_LONG's payload: param1..param7 (float), command (uint16), ...
    local p1, p2, p3, p4, _, _, _, command, target = string.unpack("<fffffffI2B", raw, 13)
    local sender = string.byte(raw, 8)
    if command == MAV_CMD_DO_SEND_SCRIPT_MESSAGE then
      -- Only for this vehicle (or broadcast), only from our GCS (SYSID_MYGCS).
      local ours = target == 0 or target == param:get("SYSID_THISMAV")
      if ours and sender == param:get("SYSID_MYGCS") then
        handle(now, math.floor(p1 + 0.5), p2, p3, p4)
      elseif ours and refused_sender_told ~= sender then
        refused_sender_told = sender
        text(SEV_WARNING, string.format("message from sysid %d ignored (not SYSID_MYGCS)", sender))
      end
    end
  end
end

local function set_relay(closed, why)
  local instance = math.floor(p("RELAY"))
  if closed then
    relay:on(instance)
  else
    relay:off(instance)
  end
  if closed ~= relay_closed and not closed and why ~= nil then
    text(SEV_INFO, "relay open: " .. why)
  end
  relay_closed = closed
end

local function report(now)
  local values = {
    NAILSW = sw_was and 1 or 0,
    NAILRLY = relay:get(math.floor(p("RELAY"))),
    NAILFIRE = fires,
    NAILSEQ = math.max(last_seq, 0),
    NAILNAIL = last_fire_nail,
  }
  local periodic = now >= next_report_ms
  if periodic then
    next_report_ms = now + REPORT_MS
  end
  -- NAILNAIL before NAILFIRE: a ground station that sees the count rise knows the nail.
  for _, name in ipairs({ "NAILSW", "NAILRLY", "NAILNAIL", "NAILSEQ", "NAILFIRE" }) do
    local v = values[name]
    if periodic or last_sent[name] ~= v then
      gcs:send_named_float(name, v)
      last_sent[name] = v
    end
  end
end

-- Why the relay must be open now (nil: it may close).
local function open_reason(now, armed, sw)
  if p("ENABLE") < 1 then
    return "NAIL_ENABLE 0"
  elseif not armed then
    return "disarmed"
  end
  local seen = gcs:last_seen():tofloat()
  if seen == 0 or now - seen > p("GCS_TMO") * 1000 then
    -- ArduPilot seeds last_seen at boot (not 0), so with no GCS ever the age test opens the
    -- relay NAIL_GCS_TMO after boot; 0 (a build that does not seed it) reads as lost too.
    return "GCS link lost"
  elseif vehicle:get_mode() ~= MODE_GUIDED then
    return "not GUIDED"
  elseif not sw then
    return "switch released"
  elseif now >= enable_until_ms then
    return "enable timed out"
  elseif fired[enable_nail] and not fire_this_press then
    return "nail already fired"
  elseif held_out then
    return "hold time"
  end
  return nil
end

-- The press watchdog (see the header): RTL when a press goes NAIL_PRESS_TMO unsupervised.
local function watch_press(now, armed, sw)
  local limit = p("PRESS_TMO")
  if not press_watched or limit <= 0 or not armed or not sw then
    return
  elseif now - math.max(press_start_ms, last_msg_ms) < limit * 1000 then
    return
  elseif vehicle:get_mode() ~= MODE_GUIDED then
    return
  elseif rtl_asked_ms >= 0 and now - rtl_asked_ms < RTL_RETRY_MS then
    return
  end
  rtl_asked_ms = now
  local ok = vehicle:set_mode(MODE_RTL)
  text(SEV_CRITICAL, string.format("press unsupervised %.1f s: RTL%s", limit,
    ok and "" or " refused"))
end

local function update()
  local now = millis():tofloat()
  receive(now)
  local armed = arming:is_armed()
  if armed_was and not armed then
    -- A disarm ends the flight: the ground numbers nails from 1 again in its next session, so
    -- the fired set is per flight (NAILFIRE still counts since boot).
    fired = {}
    refused_told = 0
    enable_until_ms = -1
  end
  armed_was = armed
  local sw = gpio:read(math.floor(p("SW_PIN")))
  if not sw then
    held_out = false
    fire_this_press = false
    together_ms = -1
    press_closed_ms = 0
  else
    if last_pressed_ms < 0 or now - last_pressed_ms > PRESS_GAP_MS then
      -- a new press for the watchdog (a bouncing or chattering switch, released for less
      -- than PRESS_GAP_MS, goes on with the same one); one that began disarmed (a stuck
      -- switch, which the ground refuses to nail with) is not watched
      press_start_ms = now
      press_watched = armed
      rtl_asked_ms = -1
    end
    last_pressed_ms = now
  end
  sw_was = sw
  watch_press(now, armed, sw)
  -- NAIL_HOLD bounds the closed time of the whole press (summed over closures: a GUIDED or
  -- link flicker that opens and recloses the relay does not restart it); reset on release.
  local closing_ms = (relay_closed and close_start_ms >= 0) and (now - close_start_ms) or 0
  if press_closed_ms + closing_ms >= p("HOLD") * 1000 then
    held_out = true
  end
  if test_until_ms >= 0 then
    if armed or sw or p("ENABLE") < 1 or now >= test_until_ms then
      test_until_ms = -1
      set_relay(false, armed and "armed during test" or (sw and "switch pressed during test")
        or "test done")
    else
      set_relay(true, nil)
    end
  else
    -- An OPEN or a change of nail in this update's messages opens the relay for at least this
    -- update even when a later message re-enables, and restarts the fire timer.
    local why = force_open or open_reason(now, armed, sw)
    if force_open ~= nil then
      force_open = nil
      together_ms = -1
    end
    if why == nil then
      if not relay_closed then
        close_start_ms = now
      end
      set_relay(true, nil)
      if together_ms < 0 then
        together_ms = now
      end
      if now - together_ms >= p("FIRE_T") * 1000 and not fired[enable_nail] then
        fired[enable_nail] = true
        fire_this_press = true
        fires = fires + 1
        last_fire_nail = enable_nail
      end
    else
      if relay_closed then
        if sw and close_start_ms >= 0 then
          press_closed_ms = press_closed_ms + (now - close_start_ms)
        end
        close_start_ms = -1
        together_ms = -1
      end
      set_relay(false, why)
    end
  end
  report(now)
  return update, UPDATE_MS
end

-- A Lua error would stop the script with the relay where it was: catch it, open the relay, say
-- so, and keep running (the error repeats at 1 Hz in STATUSTEXT until fixed).
local function protected()
  local ok, err = pcall(update)
  if ok then
    return protected, UPDATE_MS
  end
  relay:off(math.floor(p("RELAY")))
  relay_closed = false
  text(SEV_CRITICAL, "error, relay open: " .. tostring(err))
  return protected, 1000
end

gpio:pinMode(math.floor(p("SW_PIN")), 0)
relay:off(math.floor(p("RELAY")))
text(SEV_INFO, string.format("interlock loaded, relay %d, switch pin %d", math.floor(p("RELAY")), math.floor(p("SW_PIN"))))
return protected, UPDATE_MS
