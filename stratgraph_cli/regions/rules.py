"""Table I's parameter rules for a region, stated once and without geometry.

The compiler (lang), the knowledge base and :func:`stratgraph_cli.regions.spec.region_from_spec`
all ask :func:`validate_params`; it needs no numpy, so checking a strategy file loads none.
"""

from __future__ import annotations

import math

from stratgraph_cli.model.constraints import MIN_DIMENSION, REGION_PARAMETERS, Quantity, RegionKind

_TWO_PI = 2 * math.pi
_ANGLE_SLACK = 1e-9  # rad: 360 deg converted to rad may land a hair above 2π


def _number(value) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def validate_params(kind: RegionKind, params, dim: int | None = None, quantity: Quantity | None = None) -> list[str]:
    """Problems of ``params`` (a mapping or the contract's tuple of pairs) for ``kind``
    under Table I; empty if valid. ``dim``, if given, is the dimension n of the
    constrained value's space; ``quantity``, if given, adds the rules of its reading
    (a Cone on anything but an orientation is a solid cone and needs a0 < 90°; an
    orientation lives in 3 dimensions). Messages are single lines in SI units."""
    kind = RegionKind(kind)
    given = dict(params)
    names = REGION_PARAMETERS[kind]
    problems = [f"{kind.value} has no parameter {k!r} (expected {', '.join(names)})" for k in given if k not in names]
    problems += [f"{kind.value} needs parameter {k!r}" for k in names if k not in given]
    values: dict[str, float] = {}
    for key in names:
        if key not in given or key == "r":
            continue
        v = _number(given[key])
        if v is None:
            problems.append(f"{kind.value} parameter {key} must be a number, got {given[key]!r}")
        elif not math.isfinite(v):
            problems.append(f"{kind.value} parameter {key} must be finite, got {v}")
        elif v < 0.0:
            problems.append(f"{kind.value} parameter {key} must be ≥ 0, got {v:g}")
        else:
            values[key] = v
    if kind is RegionKind.CUBE and "r" in given:
        r = given["r"]
        if not isinstance(r, (tuple, list)) or not r:
            problems.append(f"Cube parameter r must be a non-empty list of half-extents, got {r!r}")
        else:
            for i, item in enumerate(r):
                v = _number(item)
                if v is None or not math.isfinite(v) or v < 0.0:
                    problems.append(f"Cube half-extent r[{i}] must be a finite number ≥ 0, got {item!r}")
            if dim is not None and len(r) != dim:
                problems.append(f"Cube has {len(r)} half-extents but the constrained value has {dim} dimensions")
    if "r0" in values and "r1" in values and not values["r1"] > values["r0"]:
        problems.append(f"{kind.value} needs r1 > r0, got r0={values['r0']:g} m, r1={values['r1']:g} m")
    if kind is RegionKind.CONE and "a0" in values and "a1" in values:
        a0, a1 = values["a0"], values["a1"]
        if not a1 > a0:
            problems.append(f"Cone needs a1 > a0, got a0={math.degrees(a0):g}°, a1={math.degrees(a1):g}°")
        if a1 > _TWO_PI + _ANGLE_SLACK:
            problems.append(f"Cone angle a1 must be ≤ 360°, got {math.degrees(a1):g}°")
        if a0 >= math.pi:
            problems.append(
                f"Cone angle a0 must be < 180° (an angle from the axis is at most 180°), got {math.degrees(a0):g}°"
            )
    if kind is RegionKind.CLEARANCE:  # a distance to the scene's obstacles, in no space of values
        return problems
    if dim is not None and dim < MIN_DIMENSION[kind]:
        problems.append(f"{kind.value} needs a space of n ≥ {MIN_DIMENSION[kind]} dimensions, got {dim}")
    if quantity is Quantity.ORIENTATION and dim is not None and dim != 3:
        problems.append(f"a region on an orientation lives in 3 dimensions, got {dim}")
    solid_cone = kind is RegionKind.CONE and quantity is not None and quantity is not Quantity.ORIENTATION
    if solid_cone and "a0" in values and math.pi / 2 <= values["a0"] < math.pi:
        problems.append(
            f"a Cone on {quantity.name.lower()} is a solid cone above z = 0 and needs a0 < 90°, "
            f"got {math.degrees(values['a0']):g}°"
        )
    return problems
