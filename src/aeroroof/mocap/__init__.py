"""Motion capture: sources, frame conversion, the MAVLink bridge to the EKF, deck registration."""
