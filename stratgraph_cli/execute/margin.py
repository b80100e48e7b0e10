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
"""

from __future__ import annotations

import dataclasses
import math

from stratgraph_cli.model.constraints import DomainConstraint, Quantity, RegionKind
from stratgraph_cli.pose import Pose

MARGIN = 0.003  #: m, the default margin of a planned position
ANGLE = math.radians(8.0)  #: rad, of a planned orientation (a grip tilts a box by ~5° as it closes)


def _inset_params(kind: RegionKind, params: dict, margin: float, angle: float, orientation: bool):
    """The drawn-in parameters and the offset (m, along the region's z) of its base; None
    when the margin would leave nothing."""
    out, lift = dict(params), 0.0
    if kind is RegionKind.SPHERE or kind is RegionKind.CYLINDER:
        if params["r0"] > 0:
            out["r0"] = params["r0"] + margin
        out["r1"] = params["r1"] - margin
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


def inset_constraint(c: DomainConstraint, margin: float = MARGIN, angle: float = ANGLE) -> DomainConstraint:
    """``c`` with its region drawn in (position and orientation regions only)."""
    if c.obj.quantity not in (Quantity.POSITION, Quantity.ORIENTATION):
        return c
    region = c.region
    drawn = _inset_params(region.kind, region.param_dict, margin, angle, c.obj.quantity is Quantity.ORIENTATION)
    if drawn is None:
        return c
    params, lift = drawn
    frame = region.frame
    if lift:
        frame = dataclasses.replace(frame, offset=frame.offset.compose(Pose((0.0, 0.0, lift), (0.0, 0.0, 0.0))))
    spec = dataclasses.replace(region, params=tuple((k, params[k]) for k, _ in region.params), frame=frame, named=None)
    return dataclasses.replace(c, region=spec)


def inset(tdcsp, margin: float = MARGIN, angle: float = ANGLE):
    """The TDCSP with every arc's and node's position and orientation regions drawn in."""
    arcs = tuple(dataclasses.replace(a, constraints=tuple(inset_constraint(c, margin, angle) for c in a.constraints))
                 for a in tdcsp.arcs)
    return dataclasses.replace(tdcsp, arcs=arcs)
