# Mission of the bundled `reliability` campaign: one short nailing flight (take-off, one nail,
# land; ~15 s planned) so that 10,000 fault-injected flights fit in minutes of CPU. Only the
# fields that differ from the bundled paper mission (paper_default.yaml) are given.
name: reliability-short
shingle:
  nail_pattern: explicit
  # the second nail of the four-nail pattern (x_R on the nail line 5/8 in above the cutouts,
  # y_R left of the first cutout's middle): a nail on the shingle, 15 cm inside the deck edge
  nail_points_R_m: [[0.2429, 0.4572]]
guidance:
  d_s_m: 0.25               # safety point 25 cm above the nail (paper: 1 m): shorter approach;
                            # v_f is reached after v_f^2 / (2 a_max) = 3.75 cm
  a_max_m_s2: 0.30          # approach acceleration (paper 0.10 m/s^2): ArduPilot's WPNAV_ACCEL
                            # default is 2.5 m/s^2, the vehicle follows 0.3 m/s^2 easily
  hold_s: 0.5               # settle at the safety point (paper 2 s)
  waypoint_hold_s: 0.0      # no hover at the hold waypoint
  transfer_v_max_m_s: 1.0   # ArduPilot's WPNAV_SPEED default is 10 m/s; 1 m/s indoors
  transfer_a_max_m_s2: 1.0   # ArduPilot WPNAV_ACCEL default 2.5 m/s^2; 1 m/s^2 tilts ~6 deg (the executive aborts at 15 deg)
  land_v_max_m_s: 0.8       # peak take-off / landing speed of the quintic (it ends at rest); ArduPilot PILOT_SPEED_UP default 2.5 m/s
  min_segment_s: 0.5
  # take off 0.8 m north of the origin (1.2 m short of the deck's eave, 0.5 m of air between
  # the propeller tips and the eave) and climb straight up to 1.3 m: the transfer to the
  # safety point is then ~1 m
  takeoff_G_m: [0.8, -0.15, 0.0]
  hold_waypoint_G_m: [0.8, -0.15, -1.3]
