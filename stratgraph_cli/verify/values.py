"""Constraint values along a grid, from placements of frames, and their signed distances.

The judge's own evaluation of a domain constraint (o, R) (§IV-B), on the region
definitions of :mod:`stratgraph_cli.regions` and nothing of the planner. A *placement
track* is a (n, 4, 4) array of world poses of one frame along the grid (a pinocchio
frame of the robot, or a recorded subject); an :class:`Attachment` is a rigid frame on
such a track (``key``; None = the world) composed with a local 4×4 offset. Values:

* position ``X.r`` / ``X.frame.r``: the attached point in the region frame (m);
* fingertips ``G1.fingertips.r``: the worst fingertip's position distance (m);
* orientation ``X.q`` in a Cone: the object's axis (unit, object frame) in the region
  frame, the distance an angle (rad); in a Cube: the rotation vector of the object frame
  in the region frame (rad);
* joints ``H1.theta[..]``: joint values (rad or m);
* velocity ``X.v``: the point's world velocity differentiated along the grid, rotated
  into the region frame (m/s); force ``F1.f``: a recorded force (N).

Distances are < 0 inside a region; a constraint holds at a sample when its distance is
at most :data:`TOLERANCES` of its quantity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.constraints import DomainConstraint, Quantity
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.regions import region_from_spec

#: Distance up to which a constraint holds, per quantity (absorbs zero-thickness regions
#: and rounding of the trajectory file: positions are written to 1e-12).
TOLERANCES = {
    Quantity.POSITION: 1e-4,       # m
    Quantity.ORIENTATION: 1e-3,    # rad
    Quantity.JOINTS: 1e-3,         # rad (m for prismatic joints)
    Quantity.VELOCITY: 1e-3,       # m/s
    Quantity.FORCE: 1e-3,          # N
    Quantity.BODY: 1e-4,           # m: a Clearance's distance to the obstacles
}
UNITS = {Quantity.POSITION: "m", Quantity.ORIENTATION: "rad", Quantity.JOINTS: "rad",
         Quantity.VELOCITY: "m/s", Quantity.FORCE: "N", Quantity.BODY: "m"}


@dataclass(frozen=True)
class Attachment:
    """A rigid frame: the placement track ``key`` (None = the world) composed with ``local``
    (4×4, in the track's frame)."""

    key: object
    local: np.ndarray

    def placements(self, tracks: dict, n: int) -> np.ndarray:
        """World placements (n, 4, 4) along the grid."""
        if self.key is None:
            return np.broadcast_to(self.local, (n, 4, 4))
        return tracks[self.key] @ self.local

    def then(self, offset: np.ndarray) -> "Attachment":
        return Attachment(self.key, self.local @ offset)


@dataclass
class ConstraintTrace:
    """One domain constraint along the grid; ``arc`` is its key (see :func:`keyed_constraints`:
    the TemporalArc.index, or −1 − k for conditional arc k).

    ``distance`` is None when the constraint cannot be evaluated from the data (``note``
    says why): it does not restrict the node times, and the verdict is at best
    ``unverified``.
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
        """Per sample: does the constraint hold (True everywhere if not evaluated)?"""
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
    """Per arc index: the samples at which all of its evaluated constraints hold."""
    out = {a.index: np.ones(n, dtype=bool) for a in tdcsp.arcs}
    for trace in traces:
        if trace.arc in out:
            out[trace.arc] &= trace.holds(n)
    return out


def region_of(c: DomainConstraint, dim: int | None = None):
    """The region of ``c`` in its local frame (InputError naming the constraint if invalid)."""
    try:
        return region_from_spec(c.region, c.obj.quantity, dim=dim)
    except ValueError as exc:
        raise InputError(f"{c.span or c}: {exc}") from None


def signed_distance(c: DomainConstraint, values: np.ndarray) -> np.ndarray:
    """Signed distances (n,) of ``values`` (n, k) to the region of ``c``."""
    dim = values.shape[1] if c.obj.quantity is Quantity.JOINTS else None
    return np.asarray(region_of(c, dim).distance(values), dtype=float).reshape(len(values))


# ---- values from placement tracks -----------------------------------------------------
def in_frame(vectors: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """Free vectors (n, 3) expressed in the rotating frames ``frame`` (n, 4, 4): Rᵀ v."""
    return np.einsum("nji,nj->ni", frame[:, :3, :3], vectors)


def point_values(point: Attachment, frame: Attachment, tracks: dict, n: int) -> np.ndarray:
    """The attached point in the region frame, (n, 3) m."""
    x = point.placements(tracks, n)[:, :3, 3]
    f = frame.placements(tracks, n)
    return in_frame(x - f[:, :3, 3], f)


def axis_values(obj: Attachment, axis, frame: Attachment, tracks: dict, n: int) -> np.ndarray:
    """The object's axis (unit, in its own frame) in the region frame, (n, 3)."""
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    world = obj.placements(tracks, n)[:, :3, :3] @ axis
    return in_frame(world, frame.placements(tracks, n))


def rotation_values(obj: Attachment, frame: Attachment, tracks: dict, n: int) -> np.ndarray:
    """The rotation vector of the object frame in the region frame, (n, 3) rad."""
    r_obj = obj.placements(tracks, n)[:, :3, :3]
    r_frame = frame.placements(tracks, n)[:, :3, :3]
    return Rotation.from_matrix(np.einsum("nji,njk->nik", r_frame, r_obj)).as_rotvec()


def velocity_values(point: Attachment, frame: Attachment, tracks: dict, grid: np.ndarray,
                    smoothing: float = 0.0) -> np.ndarray:
    """The point's world velocity along ``grid`` (s) in the region frame, (n, 3) m/s;
    ``smoothing`` (s, Gaussian σ) is applied to the positions first (recorded data)."""
    n = len(grid)
    x = point.placements(tracks, n)[:, :3, 3]
    if n < 2:
        return np.zeros((n, 3))
    if smoothing > 0:
        from scipy.ndimage import gaussian_filter1d

        sigma = smoothing / float(np.median(np.diff(grid)))
        x = gaussian_filter1d(x, sigma, axis=0, mode="nearest")
    return in_frame(np.gradient(x, grid, axis=0), frame.placements(tracks, n))
