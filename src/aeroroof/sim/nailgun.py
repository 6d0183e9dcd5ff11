"""The nailgun's sequential trigger (numba): relay closed and tooltip switch pressed together
for ``fire_hold_s`` fires once; it re-arms only after the switch releases."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["nailgun_step"]

#: Tolerance on the hold time so a hold of exactly N ticks fires on tick N (s).
HOLD_EPS_S = 1e-9


@njit(cache=True, nogil=True)
def nailgun_step(P: np.void, S: np.void, compression_m: float) -> bool:
    """Update the switch and trigger state at ``S.t``; True when the gun fires now."""
    if S.switch_stuck >= 0:
        S.switch = S.switch_stuck
    else:
        S.switch = 1 if compression_m >= P.switch_q else 0
    if S.switch == 0:
        S.fire_ready = 1
        S.press_t0 = -1.0
        return False
    if S.relay == 0 or S.fire_ready == 0:
        S.press_t0 = -1.0
        return False
    if S.press_t0 < 0.0:
        S.press_t0 = S.t
    if S.t - S.press_t0 >= P.hold_s - HOLD_EPS_S:
        S.fire_ready = 0
        S.press_t0 = -1.0
        return True
    return False
