"""How the OMPL peer states a problem's constraints: OMPL's tutorial formulation.

OMPL's constrained planning (ProjectedStateSpace, AtlasStateSpace) plans on the zero
set of an *equality* constraint F(q) = 0 of co-dimension k. Following its tutorials
(and the MoveIt constrained-planning tutorial built on them), a region is stated as:

* **thin** (an equality): a ``Cube`` with a half-extent ≤ :data:`THIN_POSITION` along
  an axis is its centre plane along that axis, one row nᵀ(x − c) = 0 per thin axis
  (a slab: its centre plane; a line: two rows); a direction ``Cone`` of opening ≤
  :data:`THIN_ANGLE` is its axis, two rows (the hand's axis has no component across
  the cone's axis); an orientation ``Cube`` with every half-extent ≤ THIN_ANGLE is its
  centre rotation, three rows log3(Fᵀ R) = 0;
* **with volume** (a box, a wide cone): in the projected variant a dead-zone row
  max(d + tol, 0) (zero from ``tol`` inside on, the signed distance plus ``tol``
  outside), so that a state OMPL projects to within its tolerance (1e-4) is within the
  judge's (``tol``: 0.1 mm or 1 mrad; with max(d − tol, 0), as until 2026-12-24, states
  up to 0.2 mm outside a box were refused by the check below);
  in the atlas variant a condition of the state validity checker, since an atlas
  needs a manifold of dimension n − k everywhere, which a row that is zero inside a
  volume does not give;
* the bounded extent of a thin region (a slab's 1.2 m width) is checked by the
  validity checker in both variants.

Only regions fixed in the world are stated as equalities (the generated families'
regions all are); a region on a moving frame is treated as having volume. Rows and
their gradients come from the same pinocchio kinematics as the planner's
(:mod:`stratgraph_cli.planning.evaluation`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.planning.evaluation import (ConstraintEvaluator, DirectionConeEvaluator, PositionEvaluator,
                                                RotationCubeEvaluator, _point_row)
from stratgraph_cli.planning.kinematics import Kinematics

#: A Cube axis with a half-extent up to this is a plane (m); a cone or rotation this narrow, its centre (rad).
THIN_POSITION = 0.0025
THIN_ANGLE = math.radians(5.0)


class EqualityRows:
    """Rows of an equality constraint of one region (values and gradients over the active joints)."""

    count = 0

    def values(self, kin: Kinematics) -> list[float]:
        raise NotImplementedError

    def gradients(self, kin: Kinematics) -> np.ndarray:
        """count × dof (needs ``kin.update(q, jacobians=True)``)."""
        raise NotImplementedError


class PlaneRows(EqualityRows):
    """A point on the centre plane(s) of a thin Cube: nₖᵀ(x − c) = 0 per thin axis k."""

    def __init__(self, evaluator: PositionEvaluator, axes: list[int]) -> None:
        placement = evaluator.region_frame.local
        self.evaluator = evaluator
        self.normals = [placement.rotation[:, k].copy() for k in axes]
        self.centre = placement.translation.copy()
        self.count = len(axes)

    def _point(self, kin: Kinematics) -> np.ndarray:
        e = self.evaluator
        return kin.data.oMf[e.obj.frame].act(e._offset) if e.obj.frame is not None else e._offset

    def values(self, kin: Kinematics) -> list[float]:
        x = self._point(kin) - self.centre
        return [float(n @ x) for n in self.normals]

    def gradients(self, kin: Kinematics) -> np.ndarray:
        x = self._point(kin)
        return np.array([_point_row(kin, self.evaluator.obj.frame, x, n) for n in self.normals])


class AxisRows(EqualityRows):
    """The object's axis a along the cone's axis: (F eₓ)ᵀa = (F e_y)ᵀa = 0."""

    count = 2

    def __init__(self, evaluator: DirectionConeEvaluator) -> None:
        self.evaluator = evaluator
        self.across = [evaluator._frame[:, 0].copy(), evaluator._frame[:, 1].copy()]

    def _axis(self, kin: Kinematics) -> np.ndarray:
        return kin.data.oMf[self.evaluator.obj.frame].rotation @ np.array(self.evaluator._axis)

    def values(self, kin: Kinematics) -> list[float]:
        a = self._axis(kin)
        return [float(f @ a) for f in self.across]

    def gradients(self, kin: Kinematics) -> np.ndarray:
        a = self._axis(kin)
        jw = kin.jacobian(self.evaluator.obj.frame)[3:]
        return np.array([np.cross(a, f) @ jw for f in self.across])  # d(fᵀa) = fᵀ(ω × a) = (a × f)ᵀω


class RotationRows(EqualityRows):
    """The object's rotation equal to the region frame's: log3(Fᵀ R) = 0."""

    count = 3

    def __init__(self, evaluator: RotationCubeEvaluator) -> None:
        self.evaluator = evaluator
        self.frame = evaluator.region_frame.local.rotation.copy()

    def _relative(self, kin: Kinematics):
        r_obj = kin.placement(self.evaluator.obj).rotation
        return r_obj, self.frame.T @ r_obj

    def values(self, kin: Kinematics) -> list[float]:
        return [float(v) for v in pin.log3(self._relative(kin)[1])]

    def gradients(self, kin: Kinematics) -> np.ndarray:
        r_obj, r_rel = self._relative(kin)
        return pin.Jlog3(r_rel) @ r_obj.T @ kin.jacobian(self.evaluator.obj.frame)[3:]


def equality_rows(evaluator: ConstraintEvaluator) -> EqualityRows | None:
    """The equality a thin region of a fixed frame stands for, else None (a region with volume)."""
    spec = evaluator.constraint.region
    params = spec.param_dict
    if isinstance(evaluator, PositionEvaluator) and spec.kind is RegionKind.CUBE and not evaluator.region_frame.moves \
            and evaluator.obj.moves:
        axes = [k for k, r in enumerate(params["r"]) if r <= THIN_POSITION]
        return PlaneRows(evaluator, axes) if axes else None
    if isinstance(evaluator, DirectionConeEvaluator) and evaluator.obj.moves and not evaluator.region_frame.moves:
        a0, a1 = params["a0"], min(params["a1"], math.pi)
        if a0 <= 0.0 and a1 <= THIN_ANGLE:
            return AxisRows(evaluator)
        return None
    if isinstance(evaluator, RotationCubeEvaluator) and evaluator.obj.moves and not evaluator.region_frame.moves:
        return RotationRows(evaluator) if max(params["r"]) <= THIN_ANGLE else None
    return None


@dataclass(frozen=True)
class Formulation:
    """A constraint set as OMPL is given it: equality rows, dead-zone evaluators (regions
    with volume, as rows in the projected variant) and the evaluators its validity
    checker tests (see the module documentation)."""

    equalities: tuple[EqualityRows, ...]
    volumes: tuple[ConstraintEvaluator, ...]
    thin: tuple[ConstraintEvaluator, ...]

    @property
    def codimension(self) -> int:
        return sum(r.count for r in self.equalities)

    def checked(self, variant: str) -> tuple[ConstraintEvaluator, ...]:
        """Evaluators the validity checker tests: the thin regions' bounded extents, and in
        the atlas variant the regions with volume too."""
        return self.thin + (self.volumes if variant == "atlas" else ())


def formulate(evaluators: tuple[ConstraintEvaluator, ...]) -> Formulation:
    """Split compiled path constraints into equalities and regions with volume."""
    equalities, volumes, thin = [], [], []
    for e in evaluators:
        rows = equality_rows(e)
        if rows is None:
            volumes.append(e)
        else:
            equalities.append(rows)
            thin.append(e)
    return Formulation(tuple(equalities), tuple(volumes), tuple(thin))


def ompl_constraint(ob, kin: Kinematics, equalities: tuple[EqualityRows, ...],
                    dead_zone: tuple[ConstraintEvaluator, ...]):
    """An ``ompl.base.Constraint`` on its own ``kin`` (it skips an update at the x of the
    last one): the equality rows, then per dead-zone evaluator
    f = max(d + tol, 0) with gradient ∇d where it is positive and 0 elsewhere (tol: the
    evaluator's own tolerance, 0.1 mm or 1 mrad, within which planner and verifier count
    it met: OMPL's own tolerance on f then lands within it)."""
    rows = sum(r.count for r in equalities) + len(dead_zone)

    class _Rows(ob.Constraint):
        def __init__(self) -> None:
            super().__init__(kin.dof, rows)
            self._key, self._jacobians = b"", False

        def _at(self, x, jacobians: bool) -> None:
            # OMPL asks for F and then J at the same x: one kinematics update serves both
            q = np.array(x, dtype=float)
            key = q.tobytes()
            if key != self._key or (jacobians and not self._jacobians):
                kin.update(q, jacobians=jacobians)
                self._key, self._jacobians = key, jacobians

        def function(self, x, out) -> None:
            self._at(x, False)
            k = 0
            for r in equalities:
                for v in r.values(kin):
                    out[k] = v
                    k += 1
            for e in dead_zone:
                out[k] = max(e.distance(kin) + e.tolerance, 0.0)
                k += 1

        def jacobian(self, x, out) -> None:
            self._at(x, True)
            k = 0
            for r in equalities:
                out[k:k + r.count, :] = r.gradients(kin)
                k += r.count
            for e in dead_zone:
                d, row = e.distance_and_row(kin)
                out[k, :] = row if d > -e.tolerance else 0.0
                k += 1

    return _Rows()


def onto_equalities(kin: Kinematics, form: Formulation, q: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                    tolerance: float = 1e-6, iterations: int = 30) -> np.ndarray | None:
    """``q`` moved onto the equalities of ``form`` (|F| ≤ ``tolerance``) while its regions
    with volume still hold (a row max(d + margin, 0) each: aimed inside by the evaluator's
    margin); Gauss-Newton within the joint limits, None when it does not converge."""
    q = np.array(q, dtype=float)
    for _ in range(iterations):
        kin.update(q, jacobians=True)
        rows, values = [r.gradients(kin) for r in form.equalities], [v for r in form.equalities for v in r.values(kin)]
        inside = True
        for e in form.volumes:
            d, row = e.distance_and_row(kin)
            inside = inside and d <= e.tolerance
            values.append(max(d + e.margin, 0.0))
            rows.append(row[None, :] if d + e.margin > 0 else np.zeros((1, kin.dof)))
        f = np.array(values)
        if inside and np.abs(f[:form.codimension]).max() <= tolerance:
            return q if np.all(q >= lower) and np.all(q <= upper) else None
        q = q - np.linalg.lstsq(np.vstack(rows), f, rcond=None)[0]
    return None
