"""Constrained regions of Table I (Sphere, Cube, Cone, Cylinder) in Rⁿ.

Each region lives in its local frame; :mod:`stratgraph_cli.regions.frames` moves
world values into it. See ``docs/regions.md`` for the semantics on positions,
orientations and directions.

The names below load on first use (PEP 562): the geometry needs numpy, the parameter
rules (:mod:`stratgraph_cli.regions.rules`, which the compiler uses) do not.
"""

from importlib import import_module

#: Where each public name lives.
_HOME = {
    "CONTAINS_TOL": "base", "Region": "base",
    "Cone": "cone", "DirectionCone": "cone",
    "Cube": "cube", "Cylinder": "cylinder", "Sphere": "sphere",
    "InfeasibleFit": "enclosing", "fit": "enclosing", "fit_volume": "enclosing",
    "axis_direction": "frames", "from_region_frame": "frames", "orientation_from_direction": "frames",
    "orientation_from_region_frame": "frames", "orientation_to_region_frame": "frames",
    "orientation_to_rotvec": "frames", "orientation_to_rotvec_one": "frames",
    "rotvec_to_orientation": "frames", "to_region_frame": "frames",
    "vector_from_region_frame": "frames", "vector_to_region_frame": "frames",
    "region_from_spec": "spec", "validate_params": "rules",
}

__all__ = sorted(_HOME)


def __getattr__(name: str):
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(f"{__name__}.{_HOME[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
