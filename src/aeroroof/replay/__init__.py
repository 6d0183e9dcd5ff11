"""Replay of recorded flights: video (MuJoCo offscreen), Foxglove (MCAP), rerun (RRD).

Modules, in the order data flows: :mod:`~aeroroof.replay.track` (a run directory read into a
frozen track), :mod:`~aeroroof.replay.scene` (the simulator's model dressed and posed),
:mod:`~aeroroof.replay.cameras`, :mod:`~aeroroof.replay.gl` (the headless GL context),
:mod:`~aeroroof.replay.frames` (drawing), :mod:`~aeroroof.replay.overlay` (text),
:mod:`~aeroroof.replay.video` and :mod:`~aeroroof.replay.poster` (MP4, GIF),
:mod:`~aeroroof.replay.mcap_writer`, :mod:`~aeroroof.replay.rrd_writer`,
:mod:`~aeroroof.replay.cli`; the file names in a run directory are
:mod:`~aeroroof.replay.files`. Nothing here imports the renderer until it draws.
"""
