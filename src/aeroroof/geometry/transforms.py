"""Rigid transforms named by their frames (pytransform3d's ``A2B`` style).

``T_R2G @ p_R`` gives ``p_G``; ``T_A2B.then(T_B2C)`` gives ``T_A2C`` so that a wrong chain
reads wrong. This is the paper's ``r^a = R_b^a r^b + t_b^a``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Transform"]


@dataclass(frozen=True)
class Transform:
    """Rigid transform from a frame A to a frame B.

    Attributes
    ----------
    R : ndarray, shape (3, 3)
        Rotation ``R_A2B`` (maps vectors in A to B).
    t : ndarray, shape (3,)
        Origin of A expressed in B (m).
    """

    R: np.ndarray
    t: np.ndarray

    def __post_init__(self) -> None:
        """Copy ``R`` and ``t`` into read-only float arrays; ValueError unless R is (3, 3)."""
        R = np.array(self.R, dtype=float)
        t = np.array(self.t, dtype=float).reshape(3)
        if R.shape != (3, 3):
            raise ValueError(f"Transform.R must have shape (3, 3), got {R.shape}")
        R.setflags(write=False)
        t.setflags(write=False)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "t", t)

    @classmethod
    def identity(cls) -> Transform:
        """Return the identity transform (A and B coincide)."""
        return cls(np.eye(3), np.zeros(3))

    def __matmul__(self, p: np.ndarray) -> np.ndarray:
        """Apply to points, shape (3,) or (n, 3) in A; returns the same shape in B."""
        p = np.asarray(p, dtype=float)
        return p @ self.R.T + self.t

    def rotate(self, v: np.ndarray) -> np.ndarray:
        """Apply only the rotation (for free vectors), shape (3,) or (n, 3)."""
        return np.asarray(v, dtype=float) @ self.R.T

    def then(self, other: Transform) -> Transform:
        """Compose: ``T_A2B.then(T_B2C)`` is ``T_A2C``."""
        return Transform(other.R @ self.R, other.R @ self.t + other.t)

    def inverse(self) -> Transform:
        """``T_A2B.inverse()`` is ``T_B2A``."""
        return Transform(self.R.T, -self.R.T @ self.t)

    def as_matrix(self) -> np.ndarray:
        """Homogeneous matrix, shape (4, 4)."""
        M = np.eye(4)
        M[:3, :3] = self.R
        M[:3, 3] = self.t
        return M
