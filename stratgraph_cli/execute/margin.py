"""A strategy's regions drawn in by a margin, to plan what an arm can execute.

The planner's paths run along the edges of the strategy's regions (a projection lands on
the boundary), and no physical arm tracks a path to the micrometre: a planned tip 9.99 mm
from an axis it must keep within 10 mm of is, executed, 10.2 mm from it, and the judge
refutes the run. :func:`inset` returns the TDCSP with every position and orientation
region of its arcs and nodes drawn in by ``margin`` (m) and ``angle`` (rad) — spheres and
cylinders narrowed (a cylinder's base raised and its top lowered too), cubes shrunk, cones
narrowed — so that the plan keeps that much room, while the execution is monitored and
judged on the strategy as written. A region the margin would empty is kept as it is.
Force conditions (sensed, never planned) and joint, velocity regions are unchanged.

A manipulator's tip held in a sphere or cylinder *about an object* (the hand over the box
it grasps) is drawn in further: its radius by :data:`OBJECT_SHARE` of itself when that is
more than ``margin``. Such a region moves with the object, and the object moves under the
hand when the fingers close on it (a first finger meets it before the others and pushes
it by a few millimetres): a plan whose hand wanders to the region's edge while the
fingers close is a grasp the shove takes out of it.
"""

from __future__ import annotations

import dataclasses
import math

from stratgraph_cli.model.constraints import DomainConstraint, Quantity, RegionKind, is_manipulator
from stratgraph_cli.pose import Pose

MARGIN = 0.003  #: m, the default margin of a planned position
ANGLE = math.radians(8.0)  #: rad, of a planned orientation (a grip tilts a box by ~5° as it closes)
OBJECT_SHARE = 0.5  #: of its radius, how far a tip's region about an object is drawn in, at least


def _inset_params(kind: RegionKind, params: dict, margin: float, angle: float, orientation: bool,
                  radial_share: float = 0.0):
    """The drawn-in parameters and the offset (m, along the region's z) of its base; None
    when the margin would leave nothing. ``radial_share``: the outer radius is drawn in by
    that share of itself when it is more than ``margin``."""
    out, lift = dict(params), 0.0
    if kind is RegionKind.SPHERE or kind is RegionKind.CYLINDER:
        if params["r0"] > 0:
            out["r0"] = params["r0"] + margin
        out["r1"] = params["r1"] - max(margin, radial_share * params["r1"])
        if out["r1"] <= out["r0"]:
            return None
        if kind is RegionKind.CYLINDER:
            out["h"], lift = params["h"] - 2 * margin, margin
            if out["h"] <= 0:
                return None
    elif kind is RegionKind.CUBE:
        step = angle if orientation else margin
        out["r"] = tuple(r - step for r in params["r"])
        if min(out["r"]) <= 0:
            return None
    elif kind is RegionKind.CONE and orientation:
        if params["a0"] > 0:
            out["a0"] = params["a0"] + angle
        if params["a1"] < math.pi - 1e-9:
            out["a1"] = params["a1"] - angle
        if out["a1"] <= out["a0"]:
            return None
    else:
        return None
    return out, lift


def about_object(c: DomainConstraint) -> bool:
    """Whether ``c`` holds a manipulator's tip (``H1.r``) in a region placed on an object."""
    subject = c.region.frame.subject
    return (c.obj.quantity is Quantity.POSITION and is_manipulator(c.obj.subject) and c.obj.frame is None
            and subject is not None and not is_manipulator(subject))


def inset_constraint(c: DomainConstraint, margin: float = MARGIN, angle: float = ANGLE,
                     share: float = OBJECT_SHARE) -> DomainConstraint:
    """``c`` with its region drawn in (position and orientation regions only; a tip's
    region about an object by ``share`` of its radius at least)."""
    if c.obj.quantity not in (Quantity.POSITION, Quantity.ORIENTATION):
        return c
    region = c.region
    drawn = _inset_params(region.kind, region.param_dict, margin, angle, c.obj.quantity is Quantity.ORIENTATION,
                          share if about_object(c) else 0.0)
    if drawn is None:
        return c
    params, lift = drawn
    frame = region.frame
    if lift:
        frame = dataclasses.replace(frame, offset=frame.offset.compose(Pose((0.0, 0.0, lift), (0.0, 0.0, 0.0))))
    spec = dataclasses.replace(region, params=tuple((k, params[k]) for k, _ in region.params), frame=frame, named=None)
    return dataclasses.replace(c, region=spec)


def inset(tdcsp, margin: float = MARGIN, angle: float = ANGLE, share: float = OBJECT_SHARE):
    """The TDCSP with every arc's and node's position and orientation regions drawn in."""
    arcs = tuple(dataclasses.replace(a, constraints=tuple(inset_constraint(c, margin, angle, share)
                                                          for c in a.constraints))
                 for a in tdcsp.arcs)
    return dataclasses.replace(tdcsp, arcs=arcs)
