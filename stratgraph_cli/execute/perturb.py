"""Perturbations: how the simulated world differs from the modelled one, drawn per trial.

``--perturb object=box,sigma=20mm,yaw=5deg,mass=20%,friction=30%`` reads as: the real
``box`` lies away from its modelled pose by a Gaussian offset of σ = 20 mm along each of
``axes`` (default ``xy``: along the table), turned about the world z axis by a Gaussian
angle of σ = 5°, its mass and friction coefficient scaled by a factor drawn uniformly in
[1 − 20 %, 1 + 20 %] and [1 − 30 %, 1 + 30 %]. ``range=20mm`` instead of ``sigma`` draws
the offset uniformly in ±20 mm. Lengths take ``mm``, ``cm`` or ``m``; angles ``deg`` or
``rad``. Every trial draws from its own seed, so a trial is reproducible on its own.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.execute.mjcf import ObjectOverride
from stratgraph_cli.pose import Pose

_LENGTH = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_ANGLE = {"deg": np.pi / 180.0, "rad": 1.0}
_KEYS = ("object", "sigma", "range", "axes", "yaw", "mass", "friction")
#: Largest offset (m), angle (rad) and relative change accepted (hostile input stays bounded).
MAX_OFFSET, MAX_ANGLE, MAX_RELATIVE = 1.0, np.pi, 0.95


@dataclass(frozen=True)
class Perturbation:
    """One object's perturbation (SI: m, rad, fractions)."""

    object: str
    sigma: float = 0.0  #: m, Gaussian σ of the offset along each axis
    range: float = 0.0  #: m, half-width of a uniform offset along each axis
    axes: str = "xy"
    yaw: float = 0.0  #: rad, Gaussian σ about world z
    mass: float = 0.0  #: relative half-width of the mass factor
    friction: float = 0.0  #: relative half-width of the friction factor

    def describe(self) -> str:
        parts = [f"object={self.object}"]
        if self.sigma:
            parts.append(f"sigma={self.sigma * 1e3:g}mm")
        if self.range:
            parts.append(f"range={self.range * 1e3:g}mm")
        if self.sigma or self.range:
            parts.append(f"axes={self.axes}")
        if self.yaw:
            parts.append(f"yaw={np.degrees(self.yaw):g}deg")
        if self.mass:
            parts.append(f"mass={self.mass * 100:g}%")
        if self.friction:
            parts.append(f"friction={self.friction * 100:g}%")
        return ",".join(parts)


def _quantity(text: str, units: dict[str, float], what: str, limit: float) -> float:
    match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*([a-z%]*)\s*", text)
    if match is None or match.group(2) not in units:
        raise InputError(f"--perturb: {what} {text!r}: expected a non-negative number with a unit "
                         f"({', '.join(u for u in units)})")
    value = float(match.group(1)) * units[match.group(2)]
    if not value <= limit:
        raise InputError(f"--perturb: {what} {text!r} is larger than the limit")
    return value


def parse_perturbation(text: str) -> Perturbation:
    """A perturbation from its ``key=value,...`` text; InputError naming the bad part."""
    fields: dict[str, str] = {}
    for part in text.split(","):
        key, sep, value = part.partition("=")
        key = key.strip()
        if not sep or key not in _KEYS:
            raise InputError(f"--perturb: {part.strip()!r}: expected key=value with key one of {', '.join(_KEYS)}")
        if key in fields:
            raise InputError(f"--perturb: {key} given twice")
        fields[key] = value.strip()
    if not fields.get("object"):
        raise InputError(f"--perturb {text!r}: name the object (object=NAME)")
    axes = fields.get("axes", "xy")
    if not axes or any(a not in "xyz" for a in axes) or len(set(axes)) != len(axes):
        raise InputError(f"--perturb: axes {axes!r}: expected some of x, y, z")
    if "sigma" in fields and "range" in fields:
        raise InputError("--perturb: give sigma or range, not both")
    relative = {"%": 0.01, "": 1.0}
    return Perturbation(
        object=fields["object"],
        sigma=_quantity(fields["sigma"], _LENGTH, "sigma", MAX_OFFSET) if "sigma" in fields else 0.0,
        range=_quantity(fields["range"], _LENGTH, "range", MAX_OFFSET) if "range" in fields else 0.0,
        axes=axes,
        yaw=_quantity(fields["yaw"], _ANGLE, "yaw", MAX_ANGLE) if "yaw" in fields else 0.0,
        mass=_quantity(fields["mass"], relative, "mass", MAX_RELATIVE) if "mass" in fields else 0.0,
        friction=_quantity(fields["friction"], relative, "friction", MAX_RELATIVE) if "friction" in fields else 0.0,
    )


def draw(perturbations: list[Perturbation], scene, seed: int) -> dict[str, ObjectOverride]:
    """The real objects of one trial (seeded): each perturbed object's pose, mass, friction."""
    rng = np.random.default_rng(seed)
    out: dict[str, ObjectOverride] = {}
    for p in perturbations:
        if p.object not in scene.objects:
            raise InputError(f"--perturb: no object {p.object!r} in {scene.path} (has {', '.join(scene.objects)})")
        obj = scene.objects[p.object]
        if obj.pose is None:
            raise InputError(f"--perturb: {p.object} is held in the scene, not lying in it")
        offset = np.zeros(3)
        for axis in p.axes:
            k = "xyz".index(axis)
            offset[k] = rng.normal(0.0, p.sigma) if p.sigma else rng.uniform(-p.range, p.range) if p.range else 0.0
        yaw = rng.normal(0.0, p.yaw) if p.yaw else 0.0
        pose = Pose(tuple(np.asarray(obj.pose.xyz) + offset), (obj.pose.rpy[0], obj.pose.rpy[1], obj.pose.rpy[2] + yaw))
        props = obj.type.properties
        mass = props.get("mass")
        friction = props.get("friction", 1.0)
        out[p.object] = ObjectOverride(
            pose=pose,
            mass=float(mass) * rng.uniform(1 - p.mass, 1 + p.mass) if p.mass and mass is not None else None,
            friction=float(friction) * rng.uniform(1 - p.friction, 1 + p.friction) if p.friction else None)
    return out
