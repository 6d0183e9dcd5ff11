"""The link both MAVLink ends share: transports, URLs, channel, signing, .tlog, ArduPilot ids."""
