"""The ground side: the MAVLink autopilot client, the MAVLink nailer and ``aeroroof fly``."""
