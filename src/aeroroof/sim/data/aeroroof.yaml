# aeroroof: one configuration for every roof slope (issue 13 item 2): set2's gains, unchanged,
# with the thrust press (issue 13 item 5) instead of a per-slope gain swap (steep at 45 deg).
# ArduPilot 4.x legacy names and units, like set1/set2/steep; `press` is not a parameter
# (aeroroof.executive.press_config.PressConfig; the executive reads it with the gains).
#
# Why no gain change: steep's PSC_VELXY_D 1.5 (the term that leaned its press into a 45 deg
# deck) meets the lab/outdoor compliant tool mount's ~6.8 Hz rocking mode and gives a
# saturating roll limit cycle even in calm hover (lab, scripts/hover_limit_cycle.py: roll
# output std 0.43 at 0 deg and 0.66 at 45 deg, a rotor at zero thrust in 69 % / 38 % of the
# ticks, peak 6.8-7.4 Hz); set2 (and so this set) 0.020, no rotor at zero. The press does not
# need the position loop to lean: from the first touch to the fire the ground sends
# SET_ATTITUDE_TARGET (GUIDED, GUID_OPTIONS bit 3 = 8: thrust as thrust; stock ArduCopter
# 4.5+) with the attitude and throttle of the static force balance for a push inside the
# friction cone (aeroroof.guidance.contact_balance, aeroroof.executive.press), after a slow
# final approach (3 cm/s over the last 1.5 cm). The position controller does not run meanwhile,
# so its integrators cannot wind up against the deck, and the push is a thrust, not a growing
# position error. Set GUID_OPTIONS 8 on the vehicle; the gains are pushed before flight
# (`aeroroof params push --gains aeroroof`), the same at every slope.
# Limits (measured, lab): the thrust press is used up to 20 deg (press.max_slope_deg); on
# steeper roofs the tip force's moment pitched the vehicle before the rate loop took it and the
# tip slid (30 deg: 0/12 in the band), so they keep set2's press along the plan. At 45 deg in
# the lab world no bundled set nails (set2 0/8, steep 0/8, seeds 20000-20001).
# Measured on fresh seeds (scripts/press_survey.py, first flights, 4 nails each; aeroroof vs
# set2; at 30 and 45 deg aeroroof flies set2's press, identical flights):
#   lab 31000-31002, 0 deg: in band 11/12 vs 10/12, re-presses 1 vs 11, tip force from the
#     first touch to the fire 17.5-84.6 N vs 12.3-48.5 N, 15.0 vs 15.6 s per nail;
#     15 deg: 11/12 vs 11/12, re-presses 0 vs 11, 22.7-100.2 N vs 11.8-45.8 N, 15.1 vs 15.6 s.
#   outdoor 31000-31005, 0 deg: 16/24 vs 17/24, re-presses 3 of 12 vs 10 (31003-31005);
#     15 deg: 18/24 vs 16/24. (The force maxima are touches at the plan's speed where the deck
#     was nearer than believed and the slow approach had not begun.)
#   45 deg reliability slice (scripts/tune_flights.py --slope 45 --fault
#     motor_lost,gust,low_battery --count 3000 --start 20000, 99 flights): steep 5 strikes,
#     5 crashes, landed safe 0.838; aeroroof 0 strikes, 0 crashes, 1.000.
# 45 deg in lab/outdoor (s45, issue 13 item 2): NOT reached; this file's values unchanged.
#   Fresh seeds 33000-33005 (scripts/press_survey.py, 4 nails each, in band / planned):
#     lab      0: 21/24, 15: 20/24, 30: 13/24 (23 bounces), 45: 0/24 (1 fired); 0 strikes;
#     outdoor  0: 19/24, 15: 17/24, 30: 18/24 (22 bounces), 45: 0/24 (2 fired); 0 strikes;
#     15.05 s per nail at 0/15 deg, 15.6 at 30 deg.
#   steep's integrator balance with set2's D (PSC_ACCZ_I 0.2, PSC_VELXY_I 2.0, PSC_VELXY_D 0.5;
#   hover limit cycle lab 0/45 deg: roll output std 0.0196/0.0204, no rotor at zero, the same
#   as this set) on the same seeds: lab 30: 16/24, 45: 0/24 (8 fired, e_v +1.9 to +4.3 cm,
#   all down the slope); outdoor 30: 18/24, 45: 1/24 (9 fired, e_v -0.2 to +4.3 cm);
#   0 strikes; 16.2 s per nail at 30 deg. Not adopted (no slope schedule exists to confine it to
#   >= 30 deg, and 45 deg is still out of band).
#   Why 45 deg fails (true tip force, lab seed 20000): with that balance the press itself
#   holds (pitch -10 deg, |F_t| / F_n 0.54, true disc clearance 7.2 cm), but the first touch
#   at the plan's 0.15 m/s comes before the lean: the spring's rebound drops F_n while the
#   near-vertical push keeps F_t (|F_t| / F_n 0.8 > mu 0.7) and the tip slides 2.3 cm down
#   the slope before it sticks; the fire then lands 2-4 cm low. With set2 it slides again
#   during the press (0.77-0.8). The thrust press at 45 deg slid within 0.1 s (TIP_SLIP)
#   and then tripped the prop-clearance abort (balance pitch -13.9 deg at 33 N and share 0.5;
#   -8.5 deg at 25 N and 0.6, still TIP_SLIP). A slow final approach continued past the
#   touch on position targets (5 cm at 4 cm/s) touched gently but the soft position P
#   (~35 N per m of error at PSC_POSXY_P 1.5 x PSC_VELXY_P 2.5 x 9.2 kg) did not close the
#   switch before the window, and the lab deck-pose error let the tip touch before the slow
#   zone began (APPROACH_SLIP). The consistent down-slope bias (+2 to +4 cm) points to item
#   3/4 (aim up the slope by the predicted first-touch slide, or learn it in the flight).
#   What does reach 45 deg (s45, measured, not built in: it needs the planner, item 3/6):
#   that integrator balance plus a slower touch and an up-slope aim. Approach speed
#   guidance.v_f 0.08 m/s (0.05: lab 20000-20001 8/8 fired, 0 bounces, e_v +1.2 to +3.1 cm;
#   0.08: 8/8 fired, 0 bounces, e_v +2.0 to +3.7 cm; set2's gains at 0.05: 1/8 fired) and
#   the nail points aimed 2.5 cm up the slope (the mean first-touch slide on 20000-20001);
#   fresh seeds 34000-34005, 45 deg: lab 12/24 in band, 24/24 fired, 0 strikes; outdoor
#   11/24, 24/24 fired, 0 strikes; ~22.8 s per nail. The rest is per-flight deck-pose error
#   (e_v from -7.8 to +0.4 cm, growing along the shingle on seed 34001: a rotation), for
#   item 4's in-flight correction, not a fixed aim.
#   45 deg reliability slice with this file as it is (scripts/tune_flights.py --gains
#   aeroroof --slope 45 --fault motor_lost,gust,low_battery --start 36000 --count 3000):
#   133 flights, 0 unsafe fires, 0 air shots, 0 strikes, 0 crashes, landed safe 1.0000.
# What was tuned, on which seeds (aeroroof.sim.gains.tuned_on): the press values
# (aeroroof.executive.press_config: normal force, tangential share, slow final approach,
# engagement, lean ramp) were chosen flying first nails and whole missions at 0/15/30/45 deg
# in the lab world, seeds 20000-20003, and acceptance seed 2 at 0 deg (its bounce chose
# reading the hover throttle before the touch and 33 N); the gains are set2's, so set2's
# seeds count too.
tuned_on:
  seeds: [0, 1, 2, 3, 5, 7, 20000, 20001, 20002, 20003]
  slopes_deg: [0.0, 15.0, 30.0, 45.0]
  winds: [calm, "gust 12 m/s from the west (G (0, 12, 0) m/s) at 40 s for 3 s, seed 7"]
  note: >-
    set2's seeds (its header) and the lab-world press choice on seeds 20000-20003 and 2
    (this file's header).
press:
  mode: thrust
  max_slope_deg: 20.0
PSC_POSXY_P: 1.5  # set1: 1.0
PSC_VELXY_P: 2.5  # set1: 2.0
PSC_VELXY_I: 1.0
PSC_VELXY_D: 0.5
PSC_VELXY_IMAX: 1000.0
PSC_VELXY_FLTE: 5.0
PSC_VELXY_FLTD: 5.0
PSC_POSZ_P: 1.5  # set1: 1.0
PSC_VELZ_P: 3.5  # set1: 5.0
PSC_ACCZ_P: 0.5
PSC_ACCZ_I: 1.0
PSC_ACCZ_D: 0.0
PSC_ACCZ_IMAX: 800.0
PSC_ACCZ_FLTE: 20.0
WPNAV_ACCEL: 250.0
WPNAV_ACCEL_Z: 100.0
WPNAV_SPEED: 500.0
WPNAV_SPEED_UP: 250.0
WPNAV_SPEED_DN: 150.0
LAND_SPEED: 50.0
ATC_ANG_RLL_P: 8.0  # set1: 4.5
ATC_ANG_PIT_P: 8.0  # set1: 4.5
ATC_ANG_YAW_P: 4.5
ATC_RAT_RLL_P: 0.55  # set1: 0.135
ATC_RAT_RLL_I: 1.0  # set1: 0.135
ATC_RAT_RLL_D: 0.018  # set1: 0.0036
ATC_RAT_RLL_IMAX: 0.5
ATC_RAT_RLL_FLTD: 20.0
ATC_RAT_PIT_P: 0.55  # set1: 0.135
ATC_RAT_PIT_I: 1.0  # set1: 0.135
ATC_RAT_PIT_D: 0.018  # set1: 0.0036
ATC_RAT_PIT_IMAX: 0.5
ATC_RAT_PIT_FLTD: 20.0
ATC_RAT_YAW_P: 0.6  # set1: 0.18
ATC_RAT_YAW_I: 0.06  # set1: 0.018
ATC_RAT_YAW_D: 0.0
ATC_RAT_YAW_IMAX: 0.5
ATC_RAT_YAW_FLTE: 2.5
ATC_ACCEL_R_MAX: 110000.0
ATC_ACCEL_P_MAX: 110000.0
ATC_ACCEL_Y_MAX: 27000.0
ATC_SLEW_YAW: 6000.0
ATC_INPUT_TC: 0.15
ANGLE_MAX: 3000.0
INS_GYRO_FILTER: 20.0
MOT_THST_EXPO: 0.65
MOT_SPIN_ARM: 0.10
MOT_SPIN_MIN: 0.15
MOT_SPIN_MAX: 0.95
MOT_THST_HOVER: 0.35
MOT_HOVER_LEARN: 2
