"""The vehicle-side nailgun interlock (a Lua script for stock ArduPilot 4.5+) and its stand-in.

``nail_interlock.lua`` runs on the autopilot (SD card ``APM/scripts``; ``INSTALL.md``) and owns
the trigger relay; :mod:`~aeroroof.vehicle_script.bindings` and
:mod:`~aeroroof.vehicle_script.runtime` run the same file in ``lupa`` for the tests and the
simulated vehicles; :mod:`~aeroroof.vehicle_script.protocol` is the ground/vehicle protocol.
"""
