"""Reading typed values out of composed YAML nodes, with a diagnostic at the node for each problem.

The knowledge-base files are composed, not constructed (see :mod:`stratgraph_cli.files`),
so every value still has its line and column: a :class:`NodeReader` turns mappings,
numbers (SI, finite), names and poses into Python values, or reports why not (K003
unknown key, K005 wrong kind of value, K006 bad name, K007 duplicate key, K016 not finite).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from yaml.constructor import SafeConstructor
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from stratgraph_cli.diagnostics import Diagnostic, Span, error
from stratgraph_cli.pose import Pose

POSE_KEYS = ("xyz", "rpy")

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


class NodeReader:
    """Reads the composed YAML of one file (``path``), collecting diagnostics."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.diagnostics: list[Diagnostic] = []
        self._constructor = SafeConstructor()

    def span(self, node: Node) -> Span:
        start, end = node.start_mark, node.end_mark
        return Span(self.path, start.line + 1, start.column + 1, end.line + 1, end.column + 1)

    def fail(self, code: str, message: str, node: Node) -> None:
        self.diagnostics.append(error(code, message, self.span(node)))

    def mapping(self, node: Node, what: str, allowed: Iterable[str] | None = None) -> dict[str, tuple[Node, Node]] | None:
        """Keys → (key node, value node); reports non-mappings, duplicates and unknown keys."""
        if not isinstance(node, MappingNode):
            self.fail("K005", f"{what} must be a mapping", node)
            return None
        allowed = tuple(allowed) if allowed is not None else None
        out: dict[str, tuple[Node, Node]] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, ScalarNode):
                self.fail("K005", f"keys of {what} must be names", key_node)
                continue
            key = str(key_node.value)
            if key in out:
                self.fail("K007", f"duplicate key {key!r} in {what}", key_node)
                continue
            if allowed is not None and key not in allowed:
                self.fail("K003", f"unknown key {key!r} in {what} (expected one of: {', '.join(allowed)})", key_node)
                continue
            out[key] = (key_node, value_node)
        return out

    def number(self, node: Node, what: str) -> float | None:
        """A finite number; plain scalars such as ``1e-3`` count as numbers too."""
        if isinstance(node, ScalarNode) and node.tag in _NUMBER_TAGS:
            value = float(self._constructor.construct_object(node))
        elif isinstance(node, ScalarNode) and node.tag == "tag:yaml.org,2002:str" and node.style is None:
            try:
                value = float(node.value)
            except ValueError:
                self.fail("K005", f"{what} must be a number, got {node.value!r}", node)
                return None
        else:
            shown = f" {node.value!r}" if isinstance(node, ScalarNode) else ""
            self.fail("K005", f"{what} must be a number, got{shown or ' a ' + kind_of(node)}", node)
            return None
        if not math.isfinite(value):
            self.fail("K016", f"{what} must be finite, got {node.value}", node)
            return None
        return value

    def numbers(self, node: Node, what: str, count: int | None = None) -> tuple[float, ...] | None:
        if not isinstance(node, SequenceNode):
            self.fail("K005", f"{what} must be a list of numbers", node)
            return None
        values = [self.number(item, f"{what}[{i}]") for i, item in enumerate(node.value)]
        if any(v is None for v in values):
            return None
        if count is not None and len(values) != count:
            self.fail("K005", f"{what} must have {count} numbers, got {len(values)}", node)
            return None
        return tuple(values)  # type: ignore[arg-type]

    def name(self, node: Node, what: str) -> str | None:
        if not isinstance(node, ScalarNode) or node.tag != "tag:yaml.org,2002:str":
            self.fail("K005", f"{what} must be a name", node)
            return None
        if not _NAME.match(node.value):
            self.fail("K006", f"{what} {node.value!r} is not a valid name (letters, digits, _; not starting with a digit)", node)
            return None
        return node.value

    def pose(self, node: Node, what: str) -> Pose | None:
        if isinstance(node, ScalarNode) and node.tag == "tag:yaml.org,2002:null":
            return Pose()
        keys = self.mapping(node, what, POSE_KEYS)
        if keys is None:
            return None
        xyz = self.numbers(keys["xyz"][1], f"{what}.xyz", 3) if "xyz" in keys else (0.0, 0.0, 0.0)
        rpy = self.numbers(keys["rpy"][1], f"{what}.rpy", 3) if "rpy" in keys else (0.0, 0.0, 0.0)
        if xyz is None or rpy is None:
            return None
        return Pose(xyz, rpy)  # type: ignore[arg-type]


def kind_of(node: Node) -> str:
    """'mapping', 'list' or 'scalar': what a node is, for messages."""
    if isinstance(node, MappingNode):
        return "mapping"
    if isinstance(node, SequenceNode):
        return "list"
    return "scalar"
