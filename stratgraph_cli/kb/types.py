"""Knowledge-base object types: collision primitives, named frames, named regions.

All lengths are metres and angles radians. Every pose of an object type (a primitive,
a frame, a region offset) is expressed in the object's origin frame; the shipped
objects put their origin at the centre of their bottom face with +z up.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from stratgraph_cli.model.constraints import FrameRef, RegionKind, RegionSpec
from stratgraph_cli.pose import IDENTITY, Pose

#: Primitive shapes and the meaning of their ``size``.
PRIMITIVE_SIZES = {
    "box": ("x", "y", "z"),  # full extents
    "sphere": ("radius",),
    "cylinder": ("radius", "length"),  # along local z, centred on the pose
    "capsule": ("radius", "length"),  # length of the cylindrical part, along local z
}



@dataclass(frozen=True)
class Primitive:
    """A collision primitive placed at ``pose`` in the object frame (sizes in m)."""

    shape: str
    size: tuple[float, ...]
    pose: Pose = IDENTITY


@dataclass(frozen=True)
class KBRegion:
    """A named constrained region stored for every object of a type (e.g. ``Cup.opening``).

    ``frame`` is a frame name of the type (``None`` = the object's origin); ``offset``
    places the region in that frame. ``params`` are SI, in the order of
    :data:`~stratgraph_cli.model.constraints.REGION_PARAMETERS` (Cube ``r`` is a tuple of half-extents).
    """

    name: str
    kind: RegionKind
    params: tuple[tuple[str, float | tuple[float, ...]], ...]
    frame: str | None = None
    offset: Pose = IDENTITY

    def bind(self, subject: str) -> RegionSpec:
        """The region of the object ``subject`` (a strategy parameter) as a RegionSpec."""
        return RegionSpec(
            kind=self.kind,
            params=self.params,
            frame=FrameRef(subject, self.frame, self.offset),
            named=f"{subject}.{self.name}",
        )


@dataclass(frozen=True, eq=False)
class ObjectType:
    """One knowledge-base object type, loaded from ``path``.

    ``axis`` is the object's orientation axis in its own frame (unit vector), which a
    ``Cone`` on ``X.q`` bounds; ``properties`` holds free-form data (mass in kg, ...).
    """

    name: str
    geometry: tuple[Primitive, ...]
    frames: dict[str, Pose]
    regions: dict[str, KBRegion]
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    properties: dict = field(default_factory=dict)
    path: Path | None = None

    def frame(self, name: str | None) -> Pose:
        """Pose of frame ``name`` in the object frame (``None`` = origin); KeyError if unknown."""
        if name is None:
            return IDENTITY
        try:
            return self.frames[name]
        except KeyError:
            raise KeyError(f"object type {self.name} has no frame {name!r}") from None

    def region(self, name: str) -> KBRegion:
        """The named region ``name``; KeyError if unknown."""
        try:
            return self.regions[name]
        except KeyError:
            raise KeyError(f"object type {self.name} has no region {name!r}") from None


@dataclass
class KnowledgeBase:
    """Object types by name."""

    types: dict[str, ObjectType] = field(default_factory=dict)

    def get(self, type_name: str) -> ObjectType:
        """The object type ``type_name``; KeyError naming the known types otherwise."""
        try:
            return self.types[type_name]
        except KeyError:
            known = ", ".join(sorted(self.types)) or "none"
            raise KeyError(f"unknown object type {type_name!r} (known: {known})") from None

    def __contains__(self, type_name: object) -> bool:
        return type_name in self.types

    def __iter__(self):
        return iter(self.types.values())

    def __len__(self) -> int:
        return len(self.types)
