"""From the :class:`RegionSpec` contract to geometry, with Table I's parameter rules.

:func:`region_from_spec` applies the rules of :mod:`stratgraph_cli.regions.rules` and
builds the region in its local frame (placing the frame is the caller's job).
"""

from __future__ import annotations

from stratgraph_cli.model.constraints import Quantity, RegionKind, RegionSpec
from stratgraph_cli.regions.base import Region
from stratgraph_cli.regions.cone import Cone, DirectionCone
from stratgraph_cli.regions.cube import Cube
from stratgraph_cli.regions.cylinder import Cylinder
from stratgraph_cli.regions.rules import validate_params
from stratgraph_cli.regions.sphere import Sphere


def region_from_spec(spec: RegionSpec, quantity: Quantity = Quantity.POSITION, dim: int | None = None) -> Region:
    """The geometry of ``spec`` in its local frame, for a constrained ``quantity``.

    ``quantity`` picks the reading of a Cone: ORIENTATION gives a
    :class:`DirectionCone` (on the object's axis direction), anything else a solid
    :class:`Cone`; a Cube on ORIENTATION bounds a rotation vector (3 half-extents).
    ``dim`` is the space's dimension (default 3; a Cube's is its number of
    half-extents). ValueError with every Table I problem in one message otherwise.
    """
    kind = RegionKind(spec.kind)
    if kind is RegionKind.CLEARANCE:
        raise ValueError("a Clearance is no region of values: it is a distance to the scene's obstacles, "
                         "evaluated on the subject's collision geometry")
    params = spec.param_dict
    if kind is RegionKind.CUBE:
        cube_dim = len(params["r"]) if isinstance(params.get("r"), (tuple, list)) else None
        n = dim if dim is not None else (3 if quantity is Quantity.ORIENTATION else cube_dim)
    else:
        n = 3 if dim is None else dim
    problems = validate_params(kind, params, n, quantity)
    if problems:
        where = f" ({spec.named})" if spec.named else ""
        raise ValueError(f"invalid {kind.value}{where}: " + "; ".join(problems))
    try:
        return _build(kind, params, quantity, n)
    except ValueError as exc:
        where = f" ({spec.named})" if spec.named else ""
        raise ValueError(f"invalid {kind.value}{where}: {exc}") from None


def _build(kind: RegionKind, params: dict, quantity: Quantity, n: int) -> Region:
    if kind is RegionKind.SPHERE:
        return Sphere(params["r0"], params["r1"], n)
    if kind is RegionKind.CUBE:
        return Cube(params["r"])
    if kind is RegionKind.CYLINDER:
        return Cylinder(params["r0"], params["r1"], params["h"], n)
    if quantity is Quantity.ORIENTATION:
        return DirectionCone(params["a0"], params["a1"], n, params["h"])
    return Cone(params["a0"], params["a1"], params["h"], n)
