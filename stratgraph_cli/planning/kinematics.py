"""Forward kinematics and Jacobians over the planner's active joints, one pass per q.

The planner moves a subset of the robot's joints (the *active* joints: the arms and
hands a strategy constrains); the others stay at the start configuration. A
:class:`Kinematics` owns its own pinocchio ``Data``; :meth:`Kinematics.update` computes
every frame placement at a configuration (and the joint Jacobians when asked), after
which :meth:`Kinematics.placement` and :meth:`Kinematics.jacobian` read the results.
Jacobians are 6×n_active, rows (linear; angular), world-aligned at the frame origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class Attachment:
    """A rigid frame: pinocchio frame ``frame`` (None = the world) composed with ``local``."""

    frame: int | None
    local: pin.SE3

    @property
    def moves(self) -> bool:
        return self.frame is not None


def _as_slice(indices: np.ndarray) -> slice | np.ndarray:
    """``indices`` as a slice when they are contiguous (reading through it gives a view,
    writing through it is cheaper than through an index array), else as they are."""
    if len(indices) and np.array_equal(indices, np.arange(indices[0], indices[0] + len(indices))):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    return indices


class Kinematics:
    """FK and Jacobians of a pinocchio model restricted to the active joints.

    ``active_q`` indexes the robot configuration vector; ``active_v`` the matching
    velocity columns; ``base_q`` holds the values of the inactive joints.
    """

    def __init__(self, model: pin.Model, active_q: np.ndarray, active_v: np.ndarray, base_q: np.ndarray) -> None:
        self.model = model
        self.data = model.createData()
        self.active_q = np.asarray(active_q, dtype=int)
        self.active_v = np.asarray(active_v, dtype=int)
        self._columns = _as_slice(self.active_v)  # the active joints' Jacobian columns
        self._entries = _as_slice(self.active_q)  # ... and entries of q
        self.q_full = np.array(base_q, dtype=float)
        self._placements = self.data.oMf  # the frames' world placements, updated in place
        self._jac_cache: dict[int, np.ndarray] = {}
        self._rows_cache: dict[int, list[list[float]]] = {}

    @property
    def dof(self) -> int:
        return len(self.active_q)

    def full(self, q: np.ndarray) -> np.ndarray:
        """The robot configuration vector for active joint values ``q`` (a new array)."""
        out = self.q_full.copy()
        out[self._entries] = q
        return out

    def update(self, q: np.ndarray, jacobians: bool = False) -> None:
        """Compute all frame placements at active values ``q`` (and joint Jacobians)."""
        self.q_full[self._entries] = q
        if jacobians:
            pin.computeJointJacobians(self.model, self.data, self.q_full)
        else:
            pin.forwardKinematics(self.model, self.data, self.q_full)
        pin.updateFramePlacements(self.model, self.data)
        self._jac_cache.clear()
        self._rows_cache.clear()

    def frame_rows(self, frame: int) -> list[list[float]]:
        """The top three rows of pinocchio frame ``frame``'s world placement at the last
        :meth:`update`, as Python floats ([R | t], m): read once per update, however many
        constraints look at the frame."""
        rows = self._rows_cache.get(frame)
        if rows is None:
            rows = self._rows_cache[frame] = self._placements[frame].homogeneous[:3].tolist()
        return rows

    def placement(self, att: Attachment) -> pin.SE3:
        """World placement of an attachment at the last :meth:`update`."""
        if att.frame is None:
            return att.local
        return self.data.oMf[att.frame] * att.local

    def jacobian(self, frame: int) -> np.ndarray:
        """6×n_active world-aligned Jacobian of pinocchio frame ``frame`` (needs jacobians=True)."""
        cached = self._jac_cache.get(frame)
        if cached is None:
            full = pin.getFrameJacobian(self.model, self.data, frame, WORLD_ALIGNED)
            cached = self._jac_cache[frame] = full[:, self._columns]
        return cached
