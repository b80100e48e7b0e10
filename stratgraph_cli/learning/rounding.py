"""Written values of learned regions: rounded outward to the emitter's units (0.1 mm,
0.1°, 0.01 N, 1 ms, 1 mm/s) so that the region read back still encloses every sample."""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.learning.fitting import FittedRegion
from stratgraph_cli.model.constraints import Quantity
from stratgraph_cli.pose import Pose
from stratgraph_cli.regions import DirectionCone, Region

#: Rounding of written values (SI): lengths 0.1 mm, angles 0.1°, forces 0.01 N, times 10 ms.
_DEG = math.pi / 180.0
#: Rounding (decimals in the written unit, the unit's SI factor): the emitter's units.
LENGTH_STEP, ANGLE_STEP, FORCE_STEP, TIME_STEP, SPEED_STEP = (1, 1e-3), (1, _DEG), (2, 1.0), (0, 1e-3), (0, 1e-3)

def round_outward(value: float, step: tuple[int, float], up: bool) -> float:
    """``value`` (SI) rounded up or down to ``decimals`` in the written unit, computed as
    the parser reads it back (the decimal times the unit's factor)."""
    decimals, unit = step
    scaled = value / unit * 10**decimals
    n = math.ceil(scaled - 1e-9) if up else math.floor(scaled + 1e-9)
    return float(f"{n / 10**decimals:.{decimals}f}") * unit


def _steps(quantity: Quantity) -> tuple[tuple, tuple]:
    """(length-like step, angle step) of a quantity's region parameters."""
    if quantity is Quantity.FORCE:
        return FORCE_STEP, ANGLE_STEP
    if quantity is Quantity.VELOCITY:
        return SPEED_STEP, ANGLE_STEP
    if quantity is Quantity.JOINTS:
        return ANGLE_STEP, ANGLE_STEP
    return LENGTH_STEP, ANGLE_STEP


def rounded_params(region: Region, quantity: Quantity) -> tuple:
    """Region parameters rounded outward (lower bounds down, upper bounds up)."""
    length, angle = _steps(quantity)
    out = []
    for name, value in region.spec_params():
        if name == "r":
            out.append((name, tuple(round_outward(v, length, True) for v in value)))
        elif name in ("a0", "a1"):
            v = round_outward(value, angle, name == "a1")
            out.append((name, min(v, math.pi) if name == "a1" else max(v, 0.0)))
        elif name == "h" and quantity is Quantity.ORIENTATION:
            out.append((name, 1.0))
        else:
            out.append((name, max(round_outward(value, length, name != "r0"), 0.0)))
    params = dict(out)
    # Table I needs r1 > r0 and a1 > a0
    if "r1" in params and params["r1"] <= params["r0"]:
        params["r1"] = round_outward(params["r0"] * (1 + 1e-6) + length[1] * 10**-length[0], length, True)
    if "a1" in params and params["a1"] <= params["a0"]:
        params["a1"] = round_outward(params["a0"] * (1 + 1e-6) + angle[1] * 10**-angle[0], angle, True)
    return tuple((k, params[k]) for k, _ in out)


def rounded_pose(pose: Pose, finer: int = 0) -> Pose:
    """``pose`` rounded to the emitter's 0.1 mm and 0.1° (``finer`` more decimals of each)."""
    length = (LENGTH_STEP[0] + finer, LENGTH_STEP[1])
    return Pose(tuple(round_outward(v, length, v > 0) if abs(v) > 1e-12 else 0.0 for v in pose.xyz),
                tuple(float(f"{math.degrees(v):.{1 + finer}f}") * _DEG for v in pose.rpy))


def canonical_cone(fitted: FittedRegion) -> FittedRegion:
    """A direction cone about −axis with angles [π − a1, π − a0] is the same set; use the
    reading whose lower angle is smaller (a cap about the mean direction, not a hole)."""
    region = fitted.region
    if not isinstance(region, DirectionCone) or region.a0 <= math.pi - region.a1:
        return fitted
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    offset = Pose.from_matrix(fitted.offset.matrix() @ flip)
    cone = DirectionCone(max(math.pi - region.a1, 0.0), math.pi - region.a0, region.dim)
    return FittedRegion(cone, offset, cone.volume(), fitted.evaluations)
