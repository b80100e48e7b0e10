"""The schema of a knowledge-base object file: geometry, frames, regions, axis, properties.

:class:`ObjectFileChecker` walks the composed YAML of one object file and builds its
:class:`~stratgraph_cli.kb.types.ObjectType`, reporting every problem with its span
(codes K002-K014; see :mod:`stratgraph_cli.kb.loader`). Lengths are m, angles rad.
"""

from __future__ import annotations

import math
from pathlib import Path

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from stratgraph_cli.diagnostics import error
from stratgraph_cli.kb.types import PRIMITIVE_SIZES, KBRegion, ObjectType, Primitive
from stratgraph_cli.kb.yaml_nodes import NodeReader, kind_of
from stratgraph_cli.model.constraints import REGION_PARAMETERS, TABLE_I_KINDS, Quantity, RegionKind
from stratgraph_cli.pose import Pose

TOP_LEVEL_KEYS = ("name", "geometry", "frames", "regions", "axis", "properties")
REQUIRED_KEYS = ("name", "geometry")
PRIMITIVE_KEYS = ("shape", "size", "pose")
REGION_KEYS = ("type", "frame", "offset")
#: Frame names that would read as a quantity in ``X.frame.quantity``.
RESERVED_FRAME_NAMES = frozenset(q.value for q in Quantity)


class ObjectFileChecker(NodeReader):
    """Builds the object type of one file's composed YAML, collecting diagnostics."""

    def primitive(self, node: Node, index: int) -> Primitive | None:
        what = f"geometry[{index}]"
        keys = self.mapping(node, what, PRIMITIVE_KEYS)
        if keys is None:
            return None
        missing = [k for k in ("shape", "size") if k not in keys]
        for key in missing:
            self.fail("K004", f"{what} is missing {key!r}", node)
        if missing:
            return None
        shape_node = keys["shape"][1]
        shape = shape_node.value if isinstance(shape_node, ScalarNode) else None
        if shape not in PRIMITIVE_SIZES:
            self.fail("K008", f"unknown shape {shape!r} in {what} (expected one of: {', '.join(PRIMITIVE_SIZES)})", shape_node)
            return None
        size_node = keys["size"][1]
        meaning = PRIMITIVE_SIZES[shape]
        size = self.numbers(size_node, f"{what}.size")
        if size is None:
            return None
        if len(size) != len(meaning):
            self.fail("K009", f"a {shape} size is [{', '.join(meaning)}]: {len(meaning)} number(s), got {len(size)}", size_node)
            return None
        if any(v <= 0.0 for v in size):
            self.fail("K009", f"{what}.size must be positive, got {list(size)}", size_node)
            return None
        pose = self.pose(keys["pose"][1], f"{what}.pose") if "pose" in keys else Pose()
        return None if pose is None else Primitive(shape, size, pose)

    def geometry(self, node: Node) -> tuple[Primitive, ...] | None:
        if not isinstance(node, SequenceNode) or not node.value:
            self.fail("K005", "geometry must be a non-empty list of primitives", node)
            return None
        prims = [self.primitive(item, i) for i, item in enumerate(node.value)]
        return None if any(p is None for p in prims) else tuple(prims)  # type: ignore[arg-type]

    def frames(self, node: Node) -> dict[str, Pose] | None:
        keys = self.mapping(node, "frames")
        if keys is None:
            return None
        out: dict[str, Pose] = {}
        ok = True
        for key, (key_node, value_node) in keys.items():
            name = self.name(key_node, "frame name")
            if name is not None and name in RESERVED_FRAME_NAMES:
                self.fail("K006", f"frame name {name!r} is reserved (it reads as a quantity in X.frame.{name})", key_node)
                name = None
            pose = self.pose(value_node, f"frame {key!r}")
            if name is None or pose is None:
                ok = False
                continue
            out[name] = pose
        return out if ok else None

    def region(self, name: str, node: Node, frames: dict[str, Pose] | None) -> KBRegion | None:
        what = f"region {name!r}"
        keys = self.mapping(node, what)
        if keys is None:
            return None
        if "type" not in keys:
            self.fail("K004", f"{what} is missing 'type' (Sphere, Cube, Cone or Cylinder)", node)
            return None
        type_node = keys["type"][1]
        kinds = {k.value: k for k in TABLE_I_KINDS}
        kind = kinds.get(type_node.value) if isinstance(type_node, ScalarNode) else None
        if kind is None:
            shown = type_node.value if isinstance(type_node, ScalarNode) else kind_of(type_node)
            self.fail("K010", f"unknown region type {shown!r} in {what} (expected one of: {', '.join(kinds)})", type_node)
            return None
        ok = True
        frame = None
        if "frame" in keys:
            frame_node = keys["frame"][1]
            frame = self.name(frame_node, f"{what}.frame")
            if frame is None:
                ok = False
            elif frames is not None and frame not in frames:
                known = ", ".join(frames) or "none"
                self.fail("K013", f"{what} is placed at unknown frame {frame!r} (frames: {known})", frame_node)
                ok = False
        offset = self.pose(keys["offset"][1], f"{what}.offset") if "offset" in keys else Pose()
        ok = ok and offset is not None
        names = REGION_PARAMETERS[kind]
        values: dict[str, float | tuple[float, ...]] = {}
        for key, (key_node, value_node) in keys.items():
            if key in REGION_KEYS:
                continue
            if key not in names:
                self.fail("K011", f"{kind.value} has no parameter {key!r} (parameters: {', '.join(names)})", key_node)
                ok = False
                continue
            value = self.numbers(value_node, f"{what}.{key}") if kind is RegionKind.CUBE else self.number(value_node, f"{what}.{key}")
            if value is None:
                ok = False
            else:
                values[key] = value
        for key in names:
            if key not in values and key not in keys:
                self.fail("K011", f"{what} ({kind.value}) is missing parameter {key!r}", node)
                ok = False
        if not ok or len(values) != len(names):
            return None
        if not self.region_ranges(kind, values, keys, what):
            return None
        params = tuple((key, values[key]) for key in names)
        return KBRegion(name, kind, params, frame, offset)  # type: ignore[arg-type]

    def region_ranges(self, kind: RegionKind, values: dict, keys: dict[str, tuple[Node, Node]], what: str) -> bool:
        """Table I: non-negative extents, r1 > r0, angles in [0, 2π] with a1 > a0."""
        ok = True

        def bad(key: str, message: str) -> None:
            nonlocal ok
            self.fail("K012", f"{what}: {message}", keys[key][1])
            ok = False

        if kind is RegionKind.CUBE:
            if not values["r"]:
                bad("r", "a Cube needs at least one half-extent")
            elif any(v < 0.0 for v in values["r"]):
                bad("r", f"half-extents must be non-negative, got {list(values['r'])}")
            return ok
        for key in ("r0", "r1", "h"):
            if key in values and values[key] < 0.0:
                bad(key, f"{key} must be non-negative, got {values[key]}")
        for key in ("a0", "a1"):
            if key in values and not 0.0 <= values[key] <= 2.0 * math.pi:
                bad(key, f"{key} must be an angle in [0, 2π] rad, got {values[key]}")
        if ok and "r1" in values and not values["r1"] > values["r0"]:
            bad("r1", f"r1 must be greater than r0 (r0 = {values['r0']}, r1 = {values['r1']})")
        if ok and "a1" in values and not values["a1"] > values["a0"]:
            bad("a1", f"a1 must be greater than a0 (a0 = {values['a0']}, a1 = {values['a1']})")
        return ok

    def regions(self, node: Node, frames: dict[str, Pose] | None) -> dict[str, KBRegion] | None:
        keys = self.mapping(node, "regions")
        if keys is None:
            return None
        out: dict[str, KBRegion] = {}
        ok = True
        for key, (key_node, value_node) in keys.items():
            name = self.name(key_node, "region name")
            region = self.region(key, value_node, frames)
            if name is None or region is None:
                ok = False
                continue
            out[name] = region
        return out if ok else None

    def axis(self, node: Node) -> tuple[float, float, float] | None:
        values = self.numbers(node, "axis", 3)
        if values is None:
            return None
        norm = math.sqrt(sum(v * v for v in values))
        if norm == 0.0:
            self.fail("K014", "axis must not be the zero vector", node)
            return None
        return tuple(v / norm for v in values)  # type: ignore[return-value]

    def properties(self, node: Node) -> dict | None:
        if self.mapping(node, "properties") is None:
            return None
        try:
            return self._constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, TypeError) as exc:
            self.fail("K005", f"properties cannot be read: {exc}".splitlines()[0], node)
            return None

    def object_type(self, root: Node, path: Path) -> ObjectType | None:
        other = _other_kind_of_file(root)
        if other is not None:
            kind, command = other
            self.diagnostics.append(error("K003", f"not an object file: its keys are those of a {kind}",
                                          self.span(root), f"check it with `{command}`"))
            return None
        keys = self.mapping(root, "the object file", TOP_LEVEL_KEYS)
        if keys is None:
            return None
        for key in REQUIRED_KEYS:
            if key not in keys:
                self.fail("K004", f"missing required key {key!r}", root)
        name = self.name(keys["name"][1], "name") if "name" in keys else None
        geometry = self.geometry(keys["geometry"][1]) if "geometry" in keys else None
        frames = self.frames(keys["frames"][1]) if "frames" in keys else {}
        regions = self.regions(keys["regions"][1], frames) if "regions" in keys else {}
        axis = self.axis(keys["axis"][1]) if "axis" in keys else (0.0, 0.0, 1.0)
        properties = self.properties(keys["properties"][1]) if "properties" in keys else {}
        if self.diagnostics or None in (name, geometry, frames, regions, axis, properties):
            return None
        return ObjectType(name, geometry, frames, regions, axis, properties, path)  # type: ignore[arg-type]


#: Top-level keys of the other YAML files of stratgraph → (what the file is, the command checking it).
_OTHER_FILE_KEYS = {"urdf": ("robot description (robot.yaml)", "stratgraph robot check FILE"),
                    "objects": ("scene", "stratgraph scene check FILE"),
                    "obstacles": ("scene", "stratgraph scene check FILE")}


def _other_kind_of_file(root: Node) -> tuple[str, str] | None:
    """(kind, command) if ``root`` is a robot.yaml or scene rather than an object file, else None."""
    if not isinstance(root, MappingNode):
        return None
    keys = {k.value for k, _ in root.value if isinstance(k, ScalarNode)}
    if "geometry" in keys:
        return None
    return next((_OTHER_FILE_KEYS[k] for k in _OTHER_FILE_KEYS if k in keys), None)
