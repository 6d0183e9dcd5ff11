"""Onboard camera localisation of the shingle (issue 16, items 1, 2, 5 and the per-frame part of 4).

- :mod:`~aeroroof.vision.camera`: an OV9281-class global-shutter camera (intrinsics,
  Brown-Conrady distortion, exposure, shot and read noise) and its mount on the vehicle;
- :mod:`~aeroroof.vision.scene` and :mod:`~aeroroof.vision.render`: the simulator's MJCF
  dressed with asphalt, OSB, the glossy sealant strip and (optionally) AprilTags, rendered
  offscreen on the CPU with distortion, motion blur and noise, in three lighting cases;
- :mod:`~aeroroof.vision.detect` and :mod:`~aeroroof.vision.pose`: the classical detector
  (butt and side edges, cutouts, sealant strip) and the AprilTag mode, PnP with refinement
  and a covariance, or "no fix" with the reason;
- :mod:`~aeroroof.vision.dataset` and :mod:`~aeroroof.vision.cli`: ``aeroroof dataset`` and
  ``aeroroof detect``.

- :mod:`~aeroroof.vision.in_flight` and :mod:`~aeroroof.vision.fusion`: the camera in the
  simulated flight (frames from the true pose, fixes with latency) and the nail points
  relative to the vehicle with their covariance, fused into the executive's aim by
  :mod:`aeroroof.executive.reaim` (issue 16, item 3: ``--localisation vision|both``).

Not here: the vehicle is not drawn in the camera's view, and the shingle lies alone on the
deck (no neighbouring courses).
"""
