"""The planner's compiled constraints evaluated at many configurations at once.

A :class:`~stratgraph_cli.planning.evaluation.ConstraintEvaluator` computes the signed
distance at one configuration (the planner's hot loop). The verifier needs it at every
sample of a fine grid: :func:`frame_placements` runs the forward kinematics once per
sample and keeps only the world placements of the pinocchio frames the constraints
read; :func:`batched_distances` then computes, per constraint, the constrained value
at every sample from the evaluator's own definition (its attachments, axis, joint
columns and region) and calls the region's vectorised ``distance`` once.

The values are the evaluators' (:mod:`stratgraph_cli.planning.evaluation`):

* position (``X.r``, ``X.frame.r``): the attached point in the region frame (m);
* fingertips (``G1.fingertips.r``): the worst fingertip's position distance;
* direction cone (``X.q`` in a Cone): the object's axis in the region frame;
* rotation cube (``X.q`` in a Cube): the rotation vector of the object frame in the
  region frame (rad);
* joints (``H1.theta``): the joint values.

An evaluator of another type has no batched form: :func:`batched_distances` returns
None for it and the caller evaluates it sample by sample.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from stratgraph_cli.planning.evaluation import (ConstraintEvaluator, DirectionConeEvaluator, FingertipsEvaluator,
                                                JointEvaluator, PositionEvaluator, RotationCubeEvaluator)
from stratgraph_cli.planning.kinematics import Attachment


def attachment_frames(evaluator: ConstraintEvaluator) -> set[int]:
    """The pinocchio frames whose placements ``evaluator``'s value depends on."""
    if type(evaluator) is FingertipsEvaluator:
        return set().union(*(attachment_frames(tip) for tip in evaluator.tips))
    if type(evaluator) in (PositionEvaluator, DirectionConeEvaluator, RotationCubeEvaluator):
        return {a.frame for a in (evaluator.obj, evaluator.region_frame) if a.frame is not None}
    return set()


def frame_placements(model: pin.Model, data: pin.Data, configs: np.ndarray, frames) -> dict[int, np.ndarray]:
    """World placements (len(configs), 4, 4) of each pinocchio frame of ``frames`` at every
    full robot configuration of ``configs`` (one forward-kinematics pass per row)."""
    frames = sorted(frames)
    out = {f: np.empty((len(configs), 4, 4)) for f in frames}
    if not frames:
        return out
    columns = [out[f] for f in frames]
    for i, q in enumerate(configs):
        pin.forwardKinematics(model, data, q)
        for f, column in zip(frames, columns):
            column[i] = pin.updateFramePlacement(model, data, f).homogeneous
    return out


def attachment_placements(attachment: Attachment, placements: dict[int, np.ndarray], n: int) -> np.ndarray:
    """World placements (n, 4, 4) of a rigid attachment (a pinocchio frame composed with
    its local offset, or a fixed placement in the world)."""
    local = attachment.local.homogeneous
    if attachment.frame is None:
        return np.broadcast_to(local, (n, 4, 4))
    return placements[attachment.frame] @ local


def position_values(evaluator: PositionEvaluator, placements: dict[int, np.ndarray], n: int) -> np.ndarray:
    """The constrained point in the region frame at every sample, (n, 3) m."""
    point = attachment_placements(evaluator.obj, placements, n)[:, :3, 3]
    frame = attachment_placements(evaluator.region_frame, placements, n)
    return np.einsum("nji,nj->ni", frame[:, :3, :3], point - frame[:, :3, 3])


def direction_values(evaluator: DirectionConeEvaluator, placements: dict[int, np.ndarray], n: int) -> np.ndarray:
    """The object's axis direction in the region frame at every sample, (n, 3) unit."""
    obj = attachment_placements(evaluator.obj, placements, n)[:, :3, :3]
    axis = obj @ evaluator.axis
    frame = attachment_placements(evaluator.region_frame, placements, n)[:, :3, :3]
    return np.einsum("nji,nj->ni", frame, axis)


def rotation_values(evaluator: RotationCubeEvaluator, placements: dict[int, np.ndarray], n: int) -> np.ndarray:
    """The rotation vector of the object frame in the region frame at every sample, (n, 3) rad."""
    obj = attachment_placements(evaluator.obj, placements, n)[:, :3, :3]
    frame = attachment_placements(evaluator.region_frame, placements, n)[:, :3, :3]
    relative = np.einsum("nji,njk->nik", frame, obj)
    return Rotation.from_matrix(relative).as_rotvec()


def joint_values(evaluator: JointEvaluator, active_configs: np.ndarray) -> np.ndarray:
    """The constrained joint values at every sample, (n, k) rad or m; ``active_configs``
    has one column per active joint of the planning space."""
    return active_configs[:, evaluator.columns]


def batched_distances(evaluator: ConstraintEvaluator, placements: dict[int, np.ndarray],
                      active_configs: np.ndarray) -> np.ndarray | None:
    """Signed distances (n,) of ``evaluator``'s value to its region at every sample (the
    frame placements of :func:`frame_placements`, the active joint values), or None for
    an evaluator without a batched form."""
    n = len(active_configs)
    kind = type(evaluator)
    if kind is PositionEvaluator:
        values = position_values(evaluator, placements, n)
    elif kind is FingertipsEvaluator:
        tips = [batched_distances(tip, placements, active_configs) for tip in evaluator.tips]
        return None if any(tip is None for tip in tips) else np.max(tips, axis=0)
    elif kind is DirectionConeEvaluator:
        values = direction_values(evaluator, placements, n)
    elif kind is RotationCubeEvaluator:
        values = rotation_values(evaluator, placements, n)
    elif kind is JointEvaluator:
        values = joint_values(evaluator, active_configs)
    else:
        return None
    return np.asarray(evaluator.region.distance(values), dtype=float).reshape(n)
