"""Controller tick and MuJoCo physics in one numba call, without Python in between.

MuJoCo's ``mj_step`` is called from numba as an external C function on the addresses of the world's
``MjModel`` and ``MjData`` (``_address`` of the Python bindings), so a block of ticks runs in
compiled code with the GIL released: worlds in threads then run in parallel. The sequence of
operations is exactly :meth:`aeroroof.sim.SimWorld.step`'s (tick, then ``substeps`` calls of
``mj_step``), so the results are bitwise the same. A tick that fires the nailgun returns before
its physics step, so the caller records the nail on the state the fire saw, as ``step`` does.

MuJoCo errors (``mju_error``, not warnings) raise through the Python bindings' handler; they
cannot cross compiled numba frames, so a model that can hit one must not be stepped here (the
simulator's models only produce warnings, which MuJoCo keeps in ``MjData.warning``).
"""

from __future__ import annotations

import glob
import os

import mujoco
import numpy as np
from llvmlite import binding as llvm
from numba import njit, types

from aeroroof.sim.functional import tick_record

__all__ = ["advance", "tick_and_step", "mj_step_raw"]


def _load_libmujoco() -> None:
    """Make the bindings' ``libmujoco`` symbols visible to numba's linker.

    By name, so the compiled functions can be cached.
    """
    here = os.path.dirname(mujoco.__file__)
    libs = sorted(glob.glob(os.path.join(here, "libmujoco.so*")))
    libs += sorted(glob.glob(os.path.join(here, "libmujoco*.dylib")))
    if not libs:
        raise ImportError(f"no libmujoco shared library next to {mujoco.__file__}")
    llvm.load_library_permanently(libs[0])


_load_libmujoco()
#: ``void mj_step(const mjModel* m, mjData* d)``; the pointers are passed as integers
#: (``MjModel._address``, ``MjData._address``).
mj_step_raw = types.ExternalFunction("mj_step", types.void(types.intp, types.intp))


@njit(cache=True, nogil=True)
def _physics(m_addr: int, d_addr: int, substeps: int) -> None:
    for _ in range(substeps):
        mj_step_raw(m_addr, d_addr)


@njit(cache=True, nogil=True)
def tick_and_step(
    params: np.ndarray,
    state: np.ndarray,
    qpos: np.ndarray,
    qvel: np.ndarray,
    sp: np.ndarray,
    noise: np.ndarray,
    row: int,
    gusts: np.ndarray,
    losses: np.ndarray,
    ctrl: np.ndarray,
    xfrc: np.ndarray,
    m_addr: int,
    d_addr: int,
    substeps: int,
) -> bool:
    """Run one tick then its physics; True (physics not yet stepped) when the nailgun fired.

    ``m_addr``, ``d_addr`` are the addresses of the world's ``MjModel`` and ``MjData``, and
    ``substeps`` the physics steps per tick; the other arguments are as for
    :func:`aeroroof.sim.functional.tick`.
    """
    fired = tick_record(params[0], state[0], qpos, qvel, sp, noise[row], gusts, losses, ctrl, xfrc)
    if not fired:
        _physics(m_addr, d_addr, substeps)
    return fired


@njit(cache=True, nogil=True)
def advance(
    params: np.ndarray,
    state: np.ndarray,
    qpos: np.ndarray,
    qvel: np.ndarray,
    sps: np.ndarray,
    relay: np.ndarray,
    noise: np.ndarray,
    row: int,
    gusts: np.ndarray,
    losses: np.ndarray,
    ctrl: np.ndarray,
    xfrc: np.ndarray,
    m_addr: int,
    d_addr: int,
    substeps: int,
) -> tuple[int, bool]:
    """Run up to ``sps.shape[0]`` ticks and their physics, noise rows from ``row`` on.

    Stops early at a tick that fires the nailgun, or when the noise rows run out.

    Parameters
    ----------
    params, state : ndarray, shape (1,)
        The world's records (:data:`aeroroof.sim.records.PARAMS_DTYPE`, ``STATE_DTYPE``).
    qpos, qvel : ndarray
        MuJoCo state (read; W frame).
    sps : ndarray, shape (n, 10)
        Setpoint rows: p_G (m), v_G (m/s), a_G (m/s^2) in G (NED), yaw (rad).
    relay : ndarray of int, shape (n,)
        Relay per tick: > 0 closed, 0 open, < 0 unchanged.
    noise : ndarray, shape (k, 15)
        Standard normal draws, one row per tick.
    row : int
        First noise row to use.
    gusts, losses, ctrl, xfrc
        As for :func:`aeroroof.sim.functional.tick_record`.
    m_addr, d_addr : int
        Addresses of the world's ``MjModel`` and ``MjData`` (``_address``).
    substeps : int
        Physics steps per tick.

    Returns
    -------
    tuple of (int, bool)
        ``(ticks, fired)``: ticks run; when ``fired``, the last tick fired the nailgun and its
        physics step is left to the caller.
    """
    S = state[0]
    n = min(sps.shape[0], noise.shape[0] - row)
    for k in range(n):
        if relay[k] >= 0:
            S.relay = 1 if relay[k] > 0 else 0
        if S.armed == 1:
            S.spool = 1
        fired = tick_record(
            params[0], S, qpos, qvel, sps[k], noise[row + k], gusts, losses, ctrl, xfrc
        )
        if fired:
            return k + 1, True
        _physics(m_addr, d_addr, substeps)
    return n, False
