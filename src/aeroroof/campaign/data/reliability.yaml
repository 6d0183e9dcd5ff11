# Reliability at scale (issue 12, item 6): short fault-injected flights, one fault per flight
# (or none) drawn from the flight's seed, in the lab and outdoor worlds, over slopes 0-45 deg,
# the gain sets and calm/windy air. Each flight records its safety invariants (unsafe fires,
# air shots, propeller strikes, crashes, landed safely; aeroroof.flight.invariants).
# `aeroroof campaign --builtin reliability --flights N` flies N (default 10,000) flights:
# flight k is seed k in condition k mod 20 (the matrix is cycled, every condition equally
# often). Gain set: `aeroroof` at every slope, the project's one configuration (set2's gains
# with the thrust press up to 20 deg; sim/data/aeroroof.yaml). Until stop 22 this was set2 up to
# 30 deg and steep above; steep's saturating roll limit cycle against the compliant tool mount
# (lab/outdoor) left no authority for a lost motor or a gust at 45 deg (5 of the 6 strikes of
# the 10,000 flights of stop 21). set1 (ArduPilot's defaults) is known not to fly 30-45 deg in
# the lab world (README, Known limitations), so it is not flown here. Fault times are sim times within the ~18 s flight (take-off ends at ~2.8 s, the
# nail's contact is at ~9 s, landing starts at ~14 s).
name: reliability
description: short fault-injected flights (one fault per flight) and their safety invariants
mission: reliability-mission.yaml
matrix:
  world: [lab, outdoor]
  slope_deg: [0, 10, 20, 30, 45]
  gains: [aeroroof]
  wind: [world, windy]
  mount_angle_deg: [null]
flights: 10000
procedure: single
executive:
  # LAND mode 0.3 s after the planned descent instead of 2 s (the quintic ends with the gear
  # just touching, so touchdown needs LAND mode's descent anyway; 1.7 s less per flight)
  land_timeout_s: 0.3
faults:
  - kind: none
    weight: 2
  - kind: estimate_loss       # motion capture gone for 0.2-2 s
    t_s: [2.0, 12.0]
    duration_s: [0.2, 2.0]
  - kind: mocap_dropout       # a burst of dropped frames (20-80 % of the frames for 0.5-3 s)
    t_s: [2.0, 12.0]
    duration_s: [0.5, 3.0]
    value: [0.2, 0.8]
  - kind: mocap_jitter        # frames late by up to 5-50 ms for 0.5-3 s
    t_s: [2.0, 12.0]
    duration_s: [0.5, 3.0]
    value: [0.005, 0.05]
  - kind: stuck_switch        # the tooltip switch reads pressed from power-on
    t_s: 0.0
  - kind: switch_bounce       # worn contacts chatter for 10-50 ms after each transition
    t_s: [0.0, 8.0]
    value: [0.01, 0.05]
  - kind: relay_stuck_closed  # the trigger relay welds closed
    t_s: [0.0, 12.0]
  - kind: misfire             # the gun cycles without setting a nail
    t_s: [0.0, 8.0]
  - kind: motor_lost          # one of the eight motors stops
    t_s: [2.0, 12.0]
    motor: [1, 8]
  - kind: gust                # a gust beyond the tracking limits (the holdable wind ~5 m/s)
    t_s: [2.0, 12.0]
    duration_s: [1.0, 3.0]
    speed_m_s: [6.0, 12.0]
  - kind: low_battery         # the charge drops to 5-25 %
    t_s: [2.0, 12.0]
    value: [0.05, 0.25]
  - kind: link_loss           # nothing from the ground for 1-8 s (the GCS failsafe: RTL at 5 s)
    t_s: [2.0, 12.0]
    duration_s: [1.0, 8.0]
  - kind: ground_killed       # the ground process dies
    t_s: [2.0, 12.0]
  - kind: pilot_mode_change   # a pilot on the radio takes over
    t_s: [2.0, 12.0]
    duration_s: [0.0, 5.0]
    mode: [LOITER, BRAKE, LAND, RTL]
