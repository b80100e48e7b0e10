"""Domain constraints (o, R) of §IV-B: a constrained object and a constrained region.

These are declarative values produced by the compiler (and by learning) and consumed
by the planner, the verifier and the renderer. All numbers are SI: m, rad, s, N.
Geometry (membership, distance, sampling) lives in :mod:`stratgraph_cli.regions`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.pose import IDENTITY, Pose


class Quantity(str, Enum):
    """What of a subject is constrained: position, orientation, velocity, force, joints, or
    (written as the bare subject, ``cup in Clearance(d = 100 mm)``) its body."""

    POSITION = "r"
    ORIENTATION = "q"
    VELOCITY = "v"
    FORCE = "f"
    JOINTS = "theta"
    #: the whole subject (``cup``, ``G1``): its collision geometry, for a Clearance
    BODY = "body"


class RegionKind(str, Enum):
    """Region types of Table I."""

    SPHERE = "Sphere"
    CUBE = "Cube"
    CONE = "Cone"
    CYLINDER = "Cylinder"
    #: not of Table I: the poses of a subject's body that keep ``d`` (m) from every
    #: obstacle (docs/regions.md, "Clearance"); placed nowhere, the scene defines it
    CLEARANCE = "Clearance"


#: The region kinds of Table I (a knowledge base names only these).
TABLE_I_KINDS = (RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CONE, RegionKind.CYLINDER)


#: Parameters of each region kind in their canonical order (Table I; SI: m, rad).
REGION_PARAMETERS: dict[RegionKind, tuple[str, ...]] = {
    RegionKind.SPHERE: ("r0", "r1"),
    RegionKind.CUBE: ("r",),
    RegionKind.CONE: ("a0", "a1", "h"),
    RegionKind.CYLINDER: ("r0", "r1", "h"),
    RegionKind.CLEARANCE: ("d",),
}
#: Smallest dimension n of the space R^n each kind lives in (Table I).
MIN_DIMENSION: dict[RegionKind, int] = {RegionKind.SPHERE: 2, RegionKind.CUBE: 1, RegionKind.CONE: 2,
                                        RegionKind.CYLINDER: 3, RegionKind.CLEARANCE: 0}

#: Table I icons, used by the renderer.
REGION_ICONS = {RegionKind.SPHERE: "○", RegionKind.CUBE: "□", RegionKind.CONE: "▽", RegionKind.CYLINDER: "◻",
                RegionKind.CLEARANCE: "◌"}

#: Manipulator-like subjects bound by a robot.yaml: arms H1.., hands G1.., sensors F1..
MANIPULATOR_PREFIXES = ("H", "G", "F")


def is_manipulator(subject: str) -> bool:
    """True for robot-bound subjects such as ``H1``, ``G2``, ``F1``."""
    return len(subject) >= 2 and subject[0] in MANIPULATOR_PREFIXES and subject[1:].isdigit()


def is_hand(subject: str) -> bool:
    """True for hands ``G1``, ``G2``, ... (the subjects that have :data:`FINGERTIPS`)."""
    return is_manipulator(subject) and subject[0] == "G"


#: The reserved frame of a hand: ``G1.fingertips.r`` is every fingertip frame the robot
#: lists for G1 (robot.yaml ``manipulators.G1.fingertips``), each in the region.
FINGERTIPS = "fingertips"


@dataclass(frozen=True)
class ConstrainedObject:
    """``subject[.frame].quantity[indices]``, e.g. ``bottle.opening.r``, ``H1.theta[0]``.

    ``subject`` is a strategy parameter (an object of the scene) or a manipulator
    (``H1``, ``G1``, ``F1``); ``frame`` a named frame of the subject's knowledge-base
    type; ``indices`` select joint values of a manipulator (0-based), ``None`` = all.
    """

    subject: str
    quantity: Quantity
    frame: str | None = None
    indices: tuple[int, ...] | None = None

    def __str__(self) -> str:
        if self.quantity is Quantity.BODY:
            return self.subject
        parts = [self.subject] + ([self.frame] if self.frame else []) + [self.quantity.value]
        text = ".".join(parts)
        if self.indices is not None:
            text += "[" + ", ".join(str(i) for i in self.indices) + "]"
        return text


@dataclass(frozen=True)
class FrameRef:
    """Where a region is placed: ``world`` or a frame of a subject, then an offset.

    ``subject=None`` is the world frame. ``frame=None`` with a subject is the
    subject's own origin frame. ``offset`` is the region pose in that frame.
    """

    subject: str | None = None
    frame: str | None = None
    offset: Pose = IDENTITY
    #: the subject's frame where it was at the start of the run (the scene's start
    #: configuration, also inside a sub-strategy): a fixed frame, ``start(bottle)``
    start: bool = False

    @property
    def is_world(self) -> bool:
        return self.subject is None

    @property
    def name(self) -> str:
        """``world``, ``cup.opening`` or ``start(bottle)``: the frame without its offset."""
        base = "world" if self.subject is None else ".".join(p for p in (self.subject, self.frame) if p)
        return f"start({base})" if self.start else base

    def __str__(self) -> str:
        base = self.name
        return base if self.offset.is_identity else f"{base} * {self.offset}"


WORLD = FrameRef()


@dataclass(frozen=True)
class RegionSpec:
    """A constrained region of Table I with its parameters (SI) and its frame.

    Parameters by kind: Sphere ``r0``, ``r1``; Cube ``r`` (half-extents, a tuple);
    Cone ``a0``, ``a1`` (rad), ``h``; Cylinder ``r0``, ``r1``, ``h``.
    ``named`` is the knowledge-base name when the region came from one
    (``cup.opening``), for rendering and formatting.
    """

    kind: RegionKind
    params: tuple[tuple[str, float | tuple[float, ...]], ...]
    frame: FrameRef = WORLD
    named: str | None = None

    def param(self, name: str):
        """The value (SI number or tuple) of parameter ``name``; KeyError if the region has none."""
        for key, value in self.params:
            if key == name:
                return value
        raise KeyError(f"{self.kind.value} has no parameter {name!r}")

    @property
    def param_dict(self) -> dict:
        return dict(self.params)

    @property
    def dimension(self) -> int | None:
        """Dimension n of the region's space if fixed by its parameters (Cube), else None."""
        if self.kind is RegionKind.CUBE:
            return len(self.param("r"))
        return None

    @property
    def icon(self) -> str:
        return REGION_ICONS[self.kind]


@dataclass(frozen=True)
class DomainConstraint:
    """``obj in region``: valid at a node (C_g^d) or all along an arc (C_r^d)."""

    obj: ConstrainedObject
    region: RegionSpec
    span: Span | None = field(default=None, compare=False)

    def __str__(self) -> str:
        if self.region.kind is RegionKind.CLEARANCE:
            return f"{self.obj} in Clearance(d = {self.region.param('d') * 1000:g} mm)"
        where = self.region.named or f"{self.region.kind.value} at {self.region.frame}"
        return f"{self.obj} in {where}"
