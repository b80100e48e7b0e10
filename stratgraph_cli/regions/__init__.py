"""Constrained regions of Table I (Sphere, Cube, Cone, Cylinder) in Rⁿ.

Each region lives in its local frame; :mod:`stratgraph_cli.regions.frames` moves
world values into it. See ``docs/readme/regions.md`` for the semantics on positions,
orientations and directions.
"""

from stratgraph_cli.regions.base import CONTAINS_TOL, Region
from stratgraph_cli.regions.cone import Cone, DirectionCone
from stratgraph_cli.regions.cube import Cube
from stratgraph_cli.regions.cylinder import Cylinder
from stratgraph_cli.regions.fit import InfeasibleFit, fit, fit_volume
from stratgraph_cli.regions.frames import (
    axis_direction,
    from_region_frame,
    orientation_from_direction,
    orientation_from_region_frame,
    orientation_to_region_frame,
    orientation_to_rotvec,
    orientation_to_rotvec_one,
    rotvec_to_orientation,
    to_region_frame,
    vector_from_region_frame,
    vector_to_region_frame,
)
from stratgraph_cli.regions.spec import MIN_DIMENSION, PARAMETERS, region_from_spec, validate_params
from stratgraph_cli.regions.sphere import Sphere

__all__ = [
    "CONTAINS_TOL",
    "MIN_DIMENSION",
    "PARAMETERS",
    "Cone",
    "Cube",
    "Cylinder",
    "DirectionCone",
    "InfeasibleFit",
    "Region",
    "Sphere",
    "axis_direction",
    "fit",
    "fit_volume",
    "from_region_frame",
    "orientation_from_direction",
    "orientation_from_region_frame",
    "orientation_to_region_frame",
    "orientation_to_rotvec",
    "orientation_to_rotvec_one",
    "region_from_spec",
    "rotvec_to_orientation",
    "to_region_frame",
    "validate_params",
    "vector_from_region_frame",
    "vector_to_region_frame",
]
