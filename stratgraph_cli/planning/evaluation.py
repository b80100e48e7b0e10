"""Domain constraints compiled against a robot and a scene: distance and its joint gradient.

A :class:`ConstraintEvaluator` is built once per domain constraint (o, R) of a TDCSP
(§IV-B) and evaluated in the planner's hot loop with no name lookups. At a
configuration (after :meth:`Kinematics.update`) it returns the signed distance of the
constrained object's value to the region (< 0 inside; m for positions, rad for
orientations and joints) and, for projection, its gradient over the active joints:
d(dist)/dq = ∇dist · J, with J the Jacobian of the value *relative to the region's
frame*, which may move with the robot (``at cup.opening`` with the cup held by H2).

Values: ``X.r`` / ``X.frame.r`` a point (m); ``X.q`` with a ``Cone`` the object's axis
direction (a DirectionCone: distance = angle to the cone, rad); ``X.q`` with a ``Cube``
the rotation vector of the object frame relative to the region frame;
``H1.theta[..]`` joint values; ``G1.fingertips.r`` every fingertip point of a hand
(:class:`FingertipsEvaluator`: the worst fingertip's distance; in a
:class:`ConstraintSet`, one row per fingertip); ``X in Clearance(d)`` the body's least coal
distance to the obstacles (:mod:`stratgraph_cli.planning.clearance`). A region placed
``at start(X)`` sits where X was at the scene's start configuration, fixed. Velocity and force constraints are not
planned (force is a condition, velocity is honoured by the time parameterisation):
their evaluators report "satisfied".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

from stratgraph_cli.model.constraints import (
    FINGERTIPS, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec, is_hand)
from stratgraph_cli.planning.kinematics import Attachment, Kinematics

#: Default projection margins (how far inside the region a projection aims).
POSITION_MARGIN = 0.003  # m
ANGLE_MARGIN = 0.02  # rad
#: Distance up to which a constraint counts as met (absorbs zero-thickness regions).
POSITION_TOLERANCE = 1e-4  # m
ANGLE_TOLERANCE = 1e-3  # rad


class SubjectFrames(Protocol):
    """What a constraint needs to know about the robot and scene (see planning.space)."""

    def attachment(self, subject: str, frame: str | None, where: str) -> Attachment:
        """The rigid frame of ``subject`` (an object or a manipulator) or of its named frame."""

    def axis(self, subject: str) -> tuple[float, float, float]:
        """The orientation axis of ``subject`` in its own frame (unit)."""

    def joint_columns(self, manipulator: str, indices: tuple[int, ...] | None, where: str) -> np.ndarray:
        """Active-vector columns of the joints of ``manipulator`` (selected by ``indices``)."""

    def fingertips(self, hand: str, where: str) -> tuple[Attachment, ...]:
        """The fingertip frames of ``hand`` (``G1``), as its robot lists them."""

    def start_placement(self, subject: str, frame: str | None, where: str) -> pin.SE3:
        """The world placement of ``subject``'s frame at the start of the run."""


def region_attachment(frames: SubjectFrames, ref: FrameRef, where: str) -> Attachment:
    """The placement of a region frame (``world`` or a subject frame, then the offset)."""
    offset = pin.SE3(ref.offset.rotation(), np.array(ref.offset.xyz, dtype=float))
    if ref.is_world:
        return Attachment(None, offset)
    if ref.start:  # where the subject's frame was at the start: fixed
        return Attachment(None, frames.start_placement(ref.subject, ref.frame, where) * offset)
    base = frames.attachment(ref.subject, ref.frame, where)
    return Attachment(base.frame, base.local * offset)


def _thickness(spec: RegionSpec) -> float:
    """Half of the thinnest extent of a region (how far inside a projection can aim)."""
    p = spec.param_dict
    if spec.kind is RegionKind.CUBE:
        return float(min(p["r"]))
    if spec.kind is RegionKind.SPHERE:
        return (p["r1"] - p["r0"]) / 2
    if spec.kind is RegionKind.CYLINDER:
        return min((p["r1"] - p["r0"]) / 2, p["h"] / 2)
    return min((p["a1"] - p["a0"]) / 2, p["h"] / 2)


def _point_row(kin: Kinematics, frame: int, x, g) -> np.ndarray:
    """gᵀ·J of the material point at ``x`` fixed to pinocchio frame ``frame`` (one product
    [g, r × g]ᵀ·J with r = x − the frame's origin; x and g are 3-sequences)."""
    rows = kin.frame_rows(frame)
    r0, r1, r2 = x[0] - rows[0][3], x[1] - rows[1][3], x[2] - rows[2][3]
    g0, g1, g2 = g
    w = np.array((g0, g1, g2, r1 * g2 - r2 * g1, r2 * g0 - r0 * g2, r0 * g1 - r1 * g0))
    return w @ kin.jacobian(frame)


class ConstraintEvaluator:
    """A compiled domain constraint; see the module documentation."""

    #: False for constraints the planner does not plan (velocity, force).
    plannable = True

    def __init__(self, constraint: DomainConstraint) -> None:
        self.constraint = constraint
        self.margin = 0.0
        self.tolerance = POSITION_TOLERANCE

    def distance(self, kin: Kinematics) -> float:
        """Signed distance to the region at the last update (< 0 inside)."""
        raise NotImplementedError

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        """Signed distance and its gradient over the active joints (needs jacobians)."""
        raise NotImplementedError

    def satisfied(self, kin: Kinematics) -> bool:
        return self.distance(kin) <= self.tolerance

    def parts(self) -> tuple[ConstraintEvaluator, ...]:
        """The evaluators that stand for this one in a projection (one Jacobian row each)."""
        return (self,)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.constraint})"


class PositionEvaluator(ConstraintEvaluator):
    """``X.r`` / ``X.frame.r`` in a region of R³ placed in a (possibly moving) frame."""

    def __init__(self, constraint: DomainConstraint, obj: Attachment, region_frame: Attachment, region) -> None:
        super().__init__(constraint)
        self.obj = obj
        self.region_frame = region_frame
        self.region = region
        self.margin = max(0.0, min(POSITION_MARGIN, 0.5 * _thickness(constraint.region)))
        self.tolerance = POSITION_TOLERANCE
        self._moves = obj.moves or region_frame.moves
        self._offset = obj.local.translation.copy()  # the point in its frame
        self._offset_floats = tuple(self._offset.tolist())
        # a region in a fixed frame: its rotation F (rows) and the inverse placement as
        # Python floats, so the hot loop does no SE3 or small-array arithmetic
        fixed = region_frame.local
        self._fixed_rows = None if region_frame.moves else tuple(tuple(r) for r in fixed.rotation.tolist())
        inverse = fixed.inverse()
        self._fixed_inverse = None if region_frame.moves else (tuple(tuple(r) for r in inverse.rotation.tolist()),
                                                               tuple(inverse.translation.tolist()))

    def _point(self, kin: Kinematics) -> tuple[float, float, float]:
        """The constrained point in the world (m), floats."""
        o0, o1, o2 = self._offset_floats
        if self.obj.frame is None:
            return o0, o1, o2
        (a00, a01, a02, a03), (a10, a11, a12, a13), (a20, a21, a22, a23) = kin.frame_rows(self.obj.frame)
        return (a00 * o0 + a01 * o1 + a02 * o2 + a03, a10 * o0 + a11 * o1 + a12 * o2 + a13,
                a20 * o0 + a21 * o1 + a22 * o2 + a23)

    def _local(self, kin: Kinematics):
        """(the point in the world, the region frame's rotation rows, the point in the region frame)."""
        x = self._point(kin)
        if self._fixed_inverse is None:
            frame = kin.placement(self.region_frame)
            return x, frame.rotation.tolist(), tuple(frame.actInv(np.array(x)).tolist())
        (i00, i01, i02), (i10, i11, i12), (i20, i21, i22) = self._fixed_inverse[0]
        t0, t1, t2 = self._fixed_inverse[1]
        x0, x1, x2 = x
        return x, self._fixed_rows, (i00 * x0 + i01 * x1 + i02 * x2 + t0, i10 * x0 + i11 * x1 + i12 * x2 + t1,
                                     i20 * x0 + i21 * x1 + i22 * x2 + t2)

    def distance(self, kin: Kinematics) -> float:
        return self.region.distance_one(self._local(kin)[2])

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        x, rows, local = self._local(kin)
        d, (l0, l1, l2) = self.region.distance_and_gradient_one(local)
        if not self._moves:
            return d, np.zeros(kin.dof)
        (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = rows
        g = (f00 * l0 + f01 * l1 + f02 * l2, f10 * l0 + f11 * l1 + f12 * l2, f20 * l0 + f21 * l1 + f22 * l2)
        if not self.region_frame.moves:
            return d, _point_row(kin, self.obj.frame, x, g)
        row = -_point_row(kin, self.region_frame.frame, x, g)
        if self.obj.moves:
            row += _point_row(kin, self.obj.frame, x, g)
        return d, row


class FingertipsEvaluator(ConstraintEvaluator):
    """``G1.fingertips.r`` in a region: every fingertip of the hand in it. The distance is
    the worst fingertip's; :meth:`parts` gives one :class:`PositionEvaluator` per
    fingertip, so a projection moves each fingertip with its own Jacobian row."""

    def __init__(self, constraint: DomainConstraint, tips: tuple[PositionEvaluator, ...]) -> None:
        super().__init__(constraint)
        self.tips = tips
        self.margin = tips[0].margin
        self.tolerance = tips[0].tolerance

    def distance(self, kin: Kinematics) -> float:
        return max(tip.distance(kin) for tip in self.tips)

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        return max((tip.distance_and_row(kin) for tip in self.tips), key=lambda pair: pair[0])

    def parts(self) -> tuple[ConstraintEvaluator, ...]:
        return self.tips


class DirectionConeEvaluator(ConstraintEvaluator):
    """``X.q`` in ``Cone(a0, a1, h)``: the object's axis direction, in the region frame,
    in a :class:`~stratgraph_cli.regions.cone.DirectionCone` (distance = angle, rad)."""

    def __init__(self, constraint: DomainConstraint, obj: Attachment, axis, region_frame: Attachment, region) -> None:
        super().__init__(constraint)
        self.obj = obj
        self.axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        self.region_frame = region_frame
        self.region = region
        p = constraint.region.param_dict
        self.margin = max(0.0, min(ANGLE_MARGIN, 0.5 * (min(p["a1"], math.pi) - p["a0"])))
        self.tolerance = ANGLE_TOLERANCE
        # the axis in the object's moving frame and the region's rotation in its frame, as
        # Python floats: the hot loop works on floats (no small NumPy arrays)
        self._axis = tuple((obj.local.rotation @ self.axis).tolist())
        self._frame = region_frame.local.rotation.copy()
        self._frame_rows = tuple(tuple(row) for row in self._frame.tolist())

    def _direction(self, kin: Kinematics):
        """(a, F, Fᵀa): the object's axis a in the world, the region frame's rotation F
        (rows) and the axis in the region frame."""
        x, y, z = self._axis
        if self.obj.frame is None:
            a = self._axis
        else:
            (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _) = kin.frame_rows(self.obj.frame)
            a = (r00 * x + r01 * y + r02 * z, r10 * x + r11 * y + r12 * z, r20 * x + r21 * y + r22 * z)
        if self.region_frame.frame is None:
            f = self._frame_rows
        else:
            f = (kin.data.oMf[self.region_frame.frame].rotation @ self._frame).tolist()
        a0, a1, a2 = a
        local = (f[0][0] * a0 + f[1][0] * a1 + f[2][0] * a2,
                 f[0][1] * a0 + f[1][1] * a1 + f[2][1] * a2,
                 f[0][2] * a0 + f[1][2] * a1 + f[2][2] * a2)
        return a, f, local

    def distance(self, kin: Kinematics) -> float:
        return self.region.distance_one(self._direction(kin)[2])

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        a, f, local = self._direction(kin)
        d, (l0, l1, l2) = self.region.distance_and_gradient_one(local)
        if not (self.obj.moves or self.region_frame.moves):
            return d, np.zeros(kin.dof)
        # d(a)/dt = (ω_obj − ω_frame) × a, so d(dist)/dt = (a × g)·(ω_obj − ω_frame)
        g0, g1, g2 = (f[0][0] * l0 + f[0][1] * l1 + f[0][2] * l2, f[1][0] * l0 + f[1][1] * l1 + f[1][2] * l2,
                      f[2][0] * l0 + f[2][1] * l1 + f[2][2] * l2)
        a0, a1, a2 = a
        w = np.array((a1 * g2 - a2 * g1, a2 * g0 - a0 * g2, a0 * g1 - a1 * g0))
        if not self.region_frame.moves:
            return d, w @ kin.jacobian(self.obj.frame)[3:]
        row = -(w @ kin.jacobian(self.region_frame.frame)[3:])
        if self.obj.moves:
            row += w @ kin.jacobian(self.obj.frame)[3:]
        return d, row


class RotationCubeEvaluator(ConstraintEvaluator):
    """``X.q`` in a ``Cube``: the rotation vector of the object frame in the region frame."""

    def __init__(self, constraint: DomainConstraint, obj: Attachment, region_frame: Attachment, region) -> None:
        super().__init__(constraint)
        self.obj = obj
        self.region_frame = region_frame
        self.region = region
        self.margin = max(0.0, min(ANGLE_MARGIN, 0.5 * _thickness(constraint.region)))
        self.tolerance = ANGLE_TOLERANCE

    def _relative(self, kin: Kinematics):
        r_obj = kin.placement(self.obj).rotation
        r_rel = kin.placement(self.region_frame).rotation.T @ r_obj
        return r_obj, r_rel, pin.log3(r_rel)

    def distance(self, kin: Kinematics) -> float:
        _, _, v = self._relative(kin)
        return self.region.distance_one((v[0], v[1], v[2]))

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        r_obj, r_rel, v = self._relative(kin)
        d, g = self.region.distance_and_gradient_one((v[0], v[1], v[2]))
        row = np.zeros(kin.dof)
        if not (self.obj.moves or self.region_frame.moves):
            return d, row
        # d log(R_rel) = Jlog3(R_rel) · R_objᵀ (ω_obj − ω_frame)
        w = (np.asarray(g) @ pin.Jlog3(r_rel)) @ r_obj.T
        if self.obj.moves:
            row += w @ kin.jacobian(self.obj.frame)[3:]
        if self.region_frame.moves:
            row -= w @ kin.jacobian(self.region_frame.frame)[3:]
        return d, row


class JointEvaluator(ConstraintEvaluator):
    """``H1.theta[..]`` / ``G1.theta``: joint values (rad or m) in a region of Rᵏ."""

    def __init__(self, constraint: DomainConstraint, columns: np.ndarray, region) -> None:
        super().__init__(constraint)
        self.columns = np.asarray(columns, dtype=int)
        self._columns = tuple(int(c) for c in self.columns)
        self.region = region
        self.margin = max(0.0, min(ANGLE_MARGIN, 0.5 * _thickness(constraint.region)))
        self.tolerance = ANGLE_TOLERANCE

    def _values(self, kin: Kinematics) -> tuple[float, ...]:
        q = kin.q_full
        idx = kin.active_q
        return tuple(float(q[idx[c]]) for c in self._columns)

    def distance(self, kin: Kinematics) -> float:
        return self.region.distance_one(self._values(kin))

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        d, g = self.region.distance_and_gradient_one(self._values(kin))
        row = np.zeros(kin.dof)
        row[self.columns] = g
        return d, row


class UnplannedEvaluator(ConstraintEvaluator):
    """A velocity or force constraint: not a configuration constraint, always 'satisfied'."""

    plannable = False

    def distance(self, kin: Kinematics) -> float:
        return -math.inf

    def distance_and_row(self, kin: Kinematics) -> tuple[float, np.ndarray]:
        return -math.inf, np.zeros(kin.dof)


def compile_constraint(constraint: DomainConstraint, frames: SubjectFrames) -> ConstraintEvaluator:
    """The evaluator of one domain constraint for the robot and scene behind ``frames``."""
    from stratgraph_cli.regions import region_from_spec

    obj = constraint.obj
    where = str(constraint)
    kind = constraint.region.kind
    if kind is RegionKind.CLEARANCE:
        raise ValueError("a Clearance is compiled by planning.clearance.ClearanceEvaluator (PlanningSpace.compile)")
    if obj.quantity in (Quantity.VELOCITY, Quantity.FORCE):
        return UnplannedEvaluator(constraint)
    if obj.quantity is Quantity.JOINTS:
        columns = frames.joint_columns(obj.subject, obj.indices, where)
        return JointEvaluator(constraint, columns, region_from_spec(constraint.region, Quantity.JOINTS, dim=len(columns)))
    region_frame = region_attachment(frames, constraint.region.frame, where)
    if obj.frame == FINGERTIPS and is_hand(obj.subject) and obj.quantity is Quantity.POSITION:
        region = region_from_spec(constraint.region, Quantity.POSITION)
        return FingertipsEvaluator(constraint, tuple(PositionEvaluator(constraint, tip, region_frame, region)
                                                     for tip in frames.fingertips(obj.subject, where)))
    attachment = frames.attachment(obj.subject, obj.frame, where)
    if obj.quantity is Quantity.POSITION:
        return PositionEvaluator(constraint, attachment, region_frame, region_from_spec(constraint.region, Quantity.POSITION))
    if kind is RegionKind.CONE:
        region = region_from_spec(constraint.region, Quantity.ORIENTATION)
        return DirectionConeEvaluator(constraint, attachment, frames.axis(obj.subject), region_frame, region)
    if kind is RegionKind.CUBE:
        region = region_from_spec(constraint.region, Quantity.ORIENTATION)
        return RotationCubeEvaluator(constraint, attachment, region_frame, region)
    from stratgraph_cli.errors import InputError

    raise InputError(f"{where}: an orientation can only be constrained by a Cone (axis angle) or a Cube (rotation vector), not a {kind.value}")


@dataclass
class ConstraintSet:
    """The compiled constraints of one TDCSP arc (C_r^d), evaluated together; an evaluator
    with several :meth:`~ConstraintEvaluator.parts` (the fingertips) is held as its parts."""

    arc: int
    evaluators: tuple[ConstraintEvaluator, ...]

    def __post_init__(self) -> None:
        self.evaluators = tuple(part for e in self.evaluators for part in e.parts())

    def satisfied(self, kin: Kinematics) -> bool:
        """All constraints of the arc hold at the last update."""
        for e in self.evaluators:
            if e.distance(kin) > e.tolerance:
                return False
        return True
