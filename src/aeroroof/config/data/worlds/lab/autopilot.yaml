# World `lab`, fragment `autopilot`: the vehicle's own RTL, as ArduCopter flies it (pilot's
# RTL, GCS failsafe RTL), and the GCS failsafe's timeout. Not an error source (no budget
# share): the vehicle parameters of INSTALL.md, kept in every run like `crash`. Model:
# aeroroof.config.sim_rtl / aeroroof.sim.rtl (ArduCopter/mode_rtl.cpp;
# shared/reference/ardupilot.md). Heights are above home, the
# position where the vehicle armed (its origin 0.7 m above the ground, landed_height_m), so
# they are roughly the height of the vehicle's lowest point (gear, nailgun) above the ground.
sim:
  rtl:
    enabled: true          # ArduCopter's RTL: climb, return, loiter, land
    rtl_alt_m: 2.0         # RTL_ALT 200 cm (INSTALL.md): the deck's top edge is at most
                           # 0.8 m + 0.61 m x sin 45 deg = 1.23 m above the ground, the
                           # sawhorses 0.8 m; 2 m leaves ~0.75 m under the gear, and the
                           # vehicle's origin at 2.7 m stays under a 4 m lab ceiling (the
                           # 15 m default cannot be flown indoors)
    rtl_climb_min_m: 0.0   # RTL_CLIMB_MIN 0 (default): RTL_ALT alone sets the height here
    rtl_cone_slope: 0.0    # RTL_CONE_SLOPE 0 (INSTALL.md): no cone, so a vehicle close to
                           # home next to the deck still climbs the whole RTL_ALT (the cone
                           # saves battery on long returns; it would cut the climb over the
                           # deck when home is within a metre or two)
    rtl_loit_time_s: 5.0   # RTL_LOIT_TIME 5000 ms (default)
    fs_gcs_timeout_s: 2.0  # FS_GCS_TIMEOUT 2 s (ArduPilot's minimum; INSTALL.md): a tip resting
                           # on the deck with its switch open (no press watchdog) and the last
                           # target in the deck pitches the vehicle onto the deck's top edge
                           # ~3 s after the ground goes silent (45 deg); the 5 s default is late
    hold_stopping_point: true  # LAND and LOITER hold the stopping point (ModeLand::init, AC_Loiter)
