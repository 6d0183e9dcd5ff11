"""The served vehicle: an ArduPilot-Copter-like MAVLink endpoint around any Autopilot and Nailer."""
