# World `outdoor`, error source `command`: the GUIDED command path at an outdoor netted flight
# facility. The ground-station laptop stands outside the net, tens of metres from the vehicle,
# on 2.4 GHz Wi-Fi shared with other users; the companion computer forwards over its UART to
# ArduCopter in GUIDED; telemetry comes back the same way. Model: aeroroof.config.sim_command;
# section numbers refer to shared/reference/realism.md.
sim:
  command:
    enabled: true            # setpoints and state travel over the modelled link
    vehicle_script: true     # the relay belongs to nail_interlock.lua (lupa), as on the
                             # real vehicle: every flight exercises the shipped script
    stream_hz: 10.0          # the low end of the typical 10-50 Hz, as the public 10 Hz
                             # companion offboard loop (sec. 2): a world meant to be hard
    send_jitter_s: 0.001     # the same laptop and loop as the lab (assumption, ~1 ms)
    latency_min_s: 0.002     # floor: longer air time at a lower 2.4 GHz rate, forwarding and
                             # the UART frame (derived, as the lab)
    latency_mean_s: 0.012    # one-way mean on a shared hop at range, between the lab's few ms
                             # and the ~25 ms average over a general-purpose network (sec. 1)
                             # (engineering assumption, unsure)
    latency_std_s: 0.010     # exponential above the floor: median 8.9 ms, 99th percentile 48 ms,
                             # 99.9th 71 ms; home Wi-Fi measurements put the 1 % worst RTT near
                             # 90 ms with a mesh and beyond 500 ms with one AP
                             # (sarodeoverwireless.com, 2022, unsure: a loaded home network)
    loss_probability: 0.01   # 1 % of datagrams lost at range with interference (assumption: no
                             # public figure for this link)
    guid_timeout_s: 0.5      # GUID_TIMEOUT as aeroroof's INSTALL.md sets it (ArduCopter's 3 s default
                             # carries a dead ground's last target 45 cm into the deck)
    target_time: arrival     # ArduCopter refers a target to its arrival, not time_boot_ms
    telemetry: true          # the executive reads the state over the same link
    telemetry_hz: 50.0       # the LOCAL_POSITION_NED / ATTITUDE rate aeroroof fly requests
