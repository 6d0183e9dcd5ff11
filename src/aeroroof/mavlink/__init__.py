"""MAVLink: the link, the ground side (autopilot client, nailer, fly) and the served vehicle."""
