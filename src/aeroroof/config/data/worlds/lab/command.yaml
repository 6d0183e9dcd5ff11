# World `lab`, error source `command`: the GUIDED command path of an indoor motion-capture lab.
# `aeroroof fly` on the ground-station laptop streams SET_POSITION_TARGET_LOCAL_NED over the
# lab's 5 GHz Wi-Fi (a few metres, few other stations) to the companion computer, which
# forwards it over its UART (921600 baud) to ArduCopter in GUIDED; LOCAL_POSITION_NED and
# ATTITUDE come back the same way. Model: aeroroof.config.sim_command (shifted-gamma latency
# per message, FIFO link, exponential send lateness, Bernoulli loss); section numbers refer to
# shared/reference/realism.md.
sim:
  command:
    enabled: true            # setpoints and state travel over the modelled link
    vehicle_script: true     # the relay belongs to nail_interlock.lua (lupa), as on the
                             # real vehicle: every flight exercises the shipped script
    stream_hz: 20.0          # aeroroof fly's default setpoint_hz; 10-50 Hz is typical and a
                             # 10 Hz companion loop is a public example (sec. 2)
    send_jitter_s: 0.001     # mean lateness of a send after its slot: a Python loop on a
                             # desktop Linux wakes ~0.1-1 ms late (engineering assumption, no
                             # public figure for this loop)
    latency_min_s: 0.0015    # floor: Wi-Fi air time of a short frame (~0.3 ms), router
                             # forwarding on the companion (~0.5 ms) and the 65-byte MAVLink2
                             # frame on the 921600-baud UART (0.7 ms) (derived)
    latency_mean_s: 0.005    # one-way mean: wired UDP to a client costs ~1-2 ms of the 6-7 ms
                             # Qualisys end-to-end figure (sec. 1), one Wi-Fi hop with its
                             # retries adds a few ms (engineering assumption, unsure)
    latency_std_s: 0.003     # gives a median of 4.2 ms, 99th percentile 15 ms, 99.9th 22 ms:
                             # an uncongested hop with occasional 802.11 retries (assumption;
                             # the 25 ms average over a general-purpose network, sec. 1, is the
                             # congested bound this lab stays under)
    loss_probability: 0.002  # 0.2 % of datagrams lost on a quiet Wi-Fi hop (assumption: no
                             # public figure for this link)
    guid_timeout_s: 0.5      # GUID_TIMEOUT as aeroroof's INSTALL.md sets it (ArduCopter's 3 s default
                             # carries a dead ground's last target 45 cm into the deck)
    target_time: arrival     # ArduCopter refers a target to its arrival (mode_guided.cpp,
                             # update_time_ms = millis()) and ignores time_boot_ms
    telemetry: true          # the executive reads the state over the same link
    telemetry_hz: 50.0       # the LOCAL_POSITION_NED / ATTITUDE rate aeroroof fly requests
