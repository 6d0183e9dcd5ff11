"""The ground <-> vehicle-script protocol of the nailgun interlock (fixed for every side).

Ground -> vehicle: COMMAND_LONG ``MAV_CMD_DO_SEND_SCRIPT_MESSAGE`` (217), param1 =
:data:`NAIL_MSG_ID`, param2 = sequence number (strictly increasing per ground session, below
:data:`SEQ_LIMIT`), param3 = :class:`NailRequest`, param4 = nail number (>= 1 for ENABLE, 0
otherwise). Vehicle -> ground: NAMED_VALUE_FLOAT named by :class:`NailReport`.
"""

from __future__ import annotations

from enum import Enum, IntEnum

__all__ = ["ENABLE_RESEND_S", "NAIL_MSG_ID", "NailReport", "NailRequest", "SEQ_LIMIT"]

NAIL_MSG_ID = 20033
"""param1 of the script's DO_SEND_SCRIPT_MESSAGE (its NAIL_MSG_ID default)."""
SEQ_LIMIT = 2**24
"""Sequence numbers stay below this: a float32 param holds every integer up to 2**24 exactly."""
ENABLE_RESEND_S = 0.1
"""The ground re-sends ENABLE at 10 Hz while the relay is commanded closed (s, wall)."""


class NailRequest(IntEnum):
    """param3 of the script message."""

    OPEN = 0
    """Open the relay now."""
    ENABLE = 1
    """The relay may close for this nail until the script's enable timeout (NAIL_EN_TMO)."""
    TEST = 2
    """Disarmed-only relay function-test pulse (the script refuses it while armed)."""


class NailReport(str, Enum):
    """NAMED_VALUE_FLOAT names (at most 10 characters) the script reports."""

    SWITCH = "NAILSW"
    """Tooltip switch, 1 pressed."""
    RELAY = "NAILRLY"
    """Trigger relay, 1 closed."""
    FIRES = "NAILFIRE"
    """Fires since boot (the script's count)."""
    SEQ = "NAILSEQ"
    """Last accepted sequence number."""
    NAIL = "NAILNAIL"
    """Nail number of the last fire."""
