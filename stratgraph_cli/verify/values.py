"""Signed distances of every domain constraint of a TDCSP at every sample of a grid.

Two sources of values:

* a robot moving along joint configurations (a trajectory, or a recorded run with
  joint states): kinematics, held objects and region frames come from
  :class:`~stratgraph_cli.planning.space.PlanningSpace` and the constraint evaluators of
  :mod:`stratgraph_cli.planning.evaluation` (the planner's own definitions, evaluated
  here at configurations the planner never saw). Velocities ``X.v`` are differentiated
  from the kinematics along the grid; forces ``F1.f`` come from recorded wrenches when
  there are any and are otherwise not checkable;
* recorded subject poses, joint values and wrenches without a robot (a human
  demonstration): values from the learning part's
  :class:`~stratgraph_cli.learning.signals.Observer`, the same evaluation learning fits
  regions with.

Distances are < 0 inside a region (m for positions, rad for orientations and joint
values, m/s for velocities, N for forces); a constraint holds at a sample when its
distance is at most its tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.errors import InputError, PlanningFailed
from stratgraph_cli.model.constraints import DomainConstraint, FrameRef, Quantity, RegionKind
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.planning.evaluation import ANGLE_TOLERANCE, POSITION_TOLERANCE, region_attachment
from stratgraph_cli.planning.kinematics import Attachment
from stratgraph_cli.regions import region_from_spec
from stratgraph_cli.verify.batched import (attachment_frames, attachment_placements, batched_distances,
                                            frame_placements)

#: Tolerances (distance up to which a constraint holds) per quantity.
TOLERANCES = {
    Quantity.POSITION: POSITION_TOLERANCE,       # m
    Quantity.ORIENTATION: ANGLE_TOLERANCE,       # rad
    Quantity.JOINTS: ANGLE_TOLERANCE,            # rad (m for prismatic joints)
    Quantity.VELOCITY: 1e-3,                     # m/s
    Quantity.FORCE: 1e-3,                        # N
}
UNITS = {Quantity.POSITION: "m", Quantity.ORIENTATION: "rad", Quantity.JOINTS: "rad",
         Quantity.VELOCITY: "m/s", Quantity.FORCE: "N"}


@dataclass
class ConstraintTrace:
    """One domain constraint along the grid; ``arc`` is its key (see :func:`keyed_constraints`:
    the TemporalArc.index, or −1 − k for conditional arc k).

    ``distance`` is None when the constraint cannot be checked from the data (``note``
    says why); such a constraint does not restrict the node times.
    """

    arc: int
    constraint: DomainConstraint
    distance: np.ndarray | None
    note: str = ""

    @property
    def tolerance(self) -> float:
        return TOLERANCES[self.constraint.obj.quantity]

    @property
    def unit(self) -> str:
        return UNITS[self.constraint.obj.quantity]

    def holds(self, n: int) -> np.ndarray:
        """Per sample: does the constraint hold (True everywhere if not checkable)?"""
        if self.distance is None:
            return np.ones(n, dtype=bool)
        return self.distance <= self.tolerance


def keyed_constraints(tdcsp: TDCSP) -> list[tuple[int, DomainConstraint]]:
    """Every domain constraint of the TDCSP with its key: the arc index (≥ 0) for an arc's
    constraints, −1 − k for the condition of conditional arc k."""
    out = [(arc.index, c) for arc in tdcsp.arcs for c in arc.constraints]
    out += [(-1 - k, c) for k, cond in enumerate(tdcsp.conditions) for c in cond.condition]
    return out


def arc_masks(tdcsp: TDCSP, traces: list[ConstraintTrace], n: int) -> dict[int, np.ndarray]:
    """Per arc index: the samples at which all of its checkable constraints hold."""
    out = {a.index: np.ones(n, dtype=bool) for a in tdcsp.arcs}
    for trace in traces:
        if trace.arc in out:
            out[trace.arc] &= trace.holds(n)
    return out


def _region(c: DomainConstraint, dim: int | None = None):
    try:
        return region_from_spec(c.region, c.obj.quantity, dim=dim)
    except ValueError as exc:
        raise InputError(f"{c.span or c}: {exc}") from None


# ---- robot: kinematics along joint configurations ------------------------------------
@dataclass
class _Measured:
    """A velocity or force constraint: the attachment of its point (None for a force),
    of its region frame (the PlanningFailed if that frame does not exist) and its region
    (built on first use)."""

    point: Attachment | None
    frame: Attachment | PlanningFailed
    region: object = None


class RobotConstraints:
    """Every domain constraint of ``tdcsp`` (arcs and conditions) compiled once in a planning
    ``space`` (robot + scene), evaluated along joint configurations by :meth:`traces`.

    Raises InputError for a configuration or velocity constraint the robot and scene
    cannot evaluate (for a force constraint: only when there are forces to evaluate).
    """

    def __init__(self, tdcsp: TDCSP, space) -> None:
        self.space = space
        forces: list[tuple[int, DomainConstraint, _Measured]] = []
        others: list[tuple[int, DomainConstraint, object]] = []
        for key, c in keyed_constraints(tdcsp):
            q = c.obj.quantity
            try:
                if q is Quantity.FORCE:
                    try:
                        frame = region_attachment(space, c.region.frame, str(c))
                    except PlanningFailed as exc:
                        frame = exc
                    forces.append((key, c, _Measured(None, frame)))
                elif q is Quantity.VELOCITY:
                    point = space.attachment(c.obj.subject, c.obj.frame, str(c))
                    others.append((key, c, _Measured(point, region_attachment(space, c.region.frame, str(c)))))
                else:
                    others.append((key, c, space.compile(c)))
            except PlanningFailed as exc:
                raise InputError(f"{c.span or c}: {exc}") from None
        #: (key, constraint, evaluator or _Measured), force constraints first (the order
        #: of the traces)
        self.entries = forces + others
        #: the pinocchio frames whose placements the constraints read
        self.frames: set[int] = set()
        for _, _, e in self.entries:
            if isinstance(e, _Measured):
                self.frames |= {a.frame for a in (e.point, e.frame) if isinstance(a, Attachment) and a.moves}
            else:
                self.frames |= attachment_frames(e)

    def traces(self, grid: np.ndarray, configs: np.ndarray, forces: dict[str, np.ndarray] | None = None,
               placements: dict[int, np.ndarray] | None = None) -> list[ConstraintTrace]:
        """The traces for full robot configurations ``configs`` (one row per grid time, s);
        ``forces`` maps a sensor (``F1``) to recorded forces (len(grid), 3) in its frame;
        ``placements`` are the world placements of :attr:`frames` at ``configs`` when the
        caller has them (:func:`~stratgraph_cli.verify.batched.frame_placements`)."""
        space = self.space
        if placements is None:
            placements = frame_placements(space.robot.model, space.kin.data, configs, self.frames)
        active = configs[:, space.active_q]
        traces: list[ConstraintTrace] = []
        for key, c, e in self.entries:
            if isinstance(e, _Measured):
                traces.append(self._measured(key, c, e, grid, placements, forces or {}))
            elif not e.plannable:
                traces.append(ConstraintTrace(key, c, None, "not a configuration constraint"))
            else:
                distance = batched_distances(e, placements, active)
                traces.append(ConstraintTrace(key, c, distance if distance is not None else self._one_by_one(e, configs)))
        return traces

    @staticmethod
    def _measured(key: int, c: DomainConstraint, e: _Measured, grid: np.ndarray, placements,
                  forces: dict[str, np.ndarray]) -> ConstraintTrace:
        """A velocity trace (differentiated along the grid) or a force trace (recorded), in
        the region frame."""
        n = len(grid)
        if e.point is None:
            if c.obj.subject not in forces:
                return ConstraintTrace(key, c, None, "forces are not part of a trajectory (verify a recorded run "
                                                     "with wrenches)")
            values = forces[c.obj.subject]
            rotate = not c.region.frame.is_world
        else:
            points = attachment_placements(e.point, placements, n)[:, :3, 3]
            values = np.gradient(points, grid, axis=0) if n > 1 else np.zeros((n, 3))
            rotate = True
        if rotate:
            if isinstance(e.frame, PlanningFailed):
                raise InputError(f"{c.span or c}: {e.frame}")
            values = np.einsum("ni,nij->nj", values, attachment_placements(e.frame, placements, n)[:, :3, :3])
        if e.region is None:
            e.region = _region(c)
        return ConstraintTrace(key, c, np.asarray(e.region.distance(values), dtype=float))

    def _one_by_one(self, evaluator, configs: np.ndarray) -> np.ndarray:
        """Distances of an evaluator without a batched form, sample by sample."""
        kin = self.space.kin
        out = np.empty(len(configs))
        for i, row in enumerate(configs):
            kin.q_full[:] = row
            kin.update(row[kin.active_q])
            out[i] = evaluator.distance(kin)
        return out


def robot_traces(tdcsp: TDCSP, space, grid: np.ndarray, configs: np.ndarray,
                 forces: dict[str, np.ndarray] | None = None) -> list[ConstraintTrace]:
    """Traces of every domain constraint of ``tdcsp`` (arcs and conditions) for full robot configurations
    ``configs`` (one row per grid time) in the planning ``space`` (robot + scene).

    ``forces`` maps a sensor (``F1``) to recorded forces (len(grid), 3) in its frame.
    """
    return RobotConstraints(tdcsp, space).traces(grid, configs, forces)


# ---- recorded subjects without a robot ------------------------------------------------
def _bound(c: DomainConstraint, bindings: dict[str, str]) -> tuple:
    obj = replace(c.obj, subject=bindings.get(c.obj.subject, c.obj.subject))
    frame = c.region.frame
    if frame.subject is not None:
        frame = replace(frame, subject=bindings.get(frame.subject, frame.subject))
    return obj, frame


def recording_traces(tdcsp: TDCSP, observer, bindings: dict[str, str]) -> list[ConstraintTrace]:
    """Traces of every domain constraint of ``tdcsp`` (arcs and conditions) from a recording's ``observer``
    (learning.signals.Observer), strategy parameters bound to subjects by ``bindings``.

    A constraint whose subject's data is not in the recording (no wrench of ``F1``, no
    joint states of ``G1``) is not checkable.
    """
    traces = []
    for key, c in keyed_constraints(tdcsp):
        obj, frame = _bound(c, bindings)
        try:
            if obj.quantity is Quantity.ORIENTATION and c.region.kind is RegionKind.CUBE:
                world_obj = observer.frame_matrices(FrameRef(obj.subject, obj.frame))[:, :3, :3]
                world_region = observer.frame_matrices(frame)[:, :3, :3]
                relative = np.einsum("nji,njk->nik", world_region, world_obj)
                values = Rotation.from_matrix(relative).as_rotvec()
            else:
                values = observer.values(obj, frame)
        except InputError as exc:
            traces.append(ConstraintTrace(key, c, None, str(exc).split(": ", 1)[-1]))
            continue
        region = _region(c, dim=values.shape[1] if obj.quantity is Quantity.JOINTS else None)
        traces.append(ConstraintTrace(key, c, np.asarray(region.distance(values), dtype=float)))
    return traces
