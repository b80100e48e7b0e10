"""Loading and validating knowledge-base object files (``library/objects/*.yaml``).

The YAML is composed into nodes (safe loader, nothing is constructed but plain data)
so every diagnostic carries the line and column of the offending text. Numbers are SI
(m, rad, kg). Diagnostic codes:

- K001 unreadable file, not UTF-8, or YAML syntax error
- K002 the document is not a mapping (or is empty)
- K003 unknown key
- K004 missing required key
- K005 wrong kind of value (a number, list, mapping or name was expected)
- K006 invalid or reserved name
- K007 duplicate key in a mapping
- K008 unknown primitive shape
- K009 wrong primitive size (count or sign)
- K010 unknown region type
- K011 missing or unknown region parameter
- K012 region parameter out of the range of Table I
- K013 unknown frame
- K014 zero-length axis
- K015 duplicate object type name across files
- K016 number not finite (nan, inf)
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from yaml.nodes import Node

from stratgraph_cli import resources
from stratgraph_cli.diagnostics import Diagnostic, Span, error
from stratgraph_cli.errors import InputError, KnowledgeBaseError
from stratgraph_cli.files import YamlError, compose_yaml, read_text
from stratgraph_cli.kb.object_schema import ObjectFileChecker
from stratgraph_cli.kb.types import KnowledgeBase, ObjectType
from stratgraph_cli.kb.yaml_nodes import NodeReader

OBJECT_FILE_SUFFIXES = (".yaml", ".yml")


def _compose(text: str, checker: NodeReader) -> Node | None:
    """The node tree of an object file (the bounded loader of ``files``); K001 if it does not compose.

    Duplicate keys are left to the checker, which reports each as K007.
    """
    try:
        return compose_yaml(text, checker.path, duplicate_keys=True)
    except YamlError as exc:
        checker.diagnostics.append(error("K001", _k001_cause(exc.cause), Span(checker.path, exc.line, exc.col)))
    return None


def _k001_cause(cause: str) -> str:
    """The K001 message for a loader error ("YAML syntax error: ..." for a syntax error)."""
    if cause.startswith("not valid YAML (") and cause.endswith(")"):
        return "YAML syntax error: " + cause[len("not valid YAML ("):-1]
    return cause


def parse_object_text(text: str, path: str | os.PathLike = "<string>") -> tuple[ObjectType | None, list[Diagnostic]]:
    """Parse one object file's text; the type (None on any error) and every diagnostic."""
    checker = ObjectFileChecker(str(path))
    root = _compose(text, checker)
    if root is None:
        if not checker.diagnostics:
            checker.diagnostics.append(error("K002", "empty file: expected a mapping with 'name' and 'geometry'", Span(str(path), 1, 1)))
        return None, checker.diagnostics
    obj = checker.object_type(root, Path(path))
    return obj, checker.diagnostics


def _check_file(path: Path) -> tuple[str | None, ObjectType | None, list[Diagnostic]]:
    """(text or None if unreadable, the type or None, diagnostics) of one object file."""
    try:
        text = read_text(path)
    except InputError as exc:
        return None, None, [error("K001", str(exc).removeprefix(f"{path}: "), Span(str(path), 1, 1))]
    obj, diagnostics = parse_object_text(text, path)
    return text, obj, diagnostics


def validate_object_file(path: str | os.PathLike) -> list[Diagnostic]:
    """Every diagnostic of one object file (K001..K016 except K015), with YAML spans."""
    return _check_file(Path(path))[2]


def find_object_files(paths: Iterable[str | os.PathLike]) -> list[Path]:
    """Object files among ``paths``: files as given, folders searched (sorted, recursively)."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(f for f in p.rglob("*") if f.suffix in OBJECT_FILE_SUFFIXES and f.is_file()))
        else:
            out.append(p)
    return out


def validate_object_files(paths: Iterable[str | os.PathLike]) -> list[Diagnostic]:
    """Diagnostics of several object files, including duplicate type names (K015)."""
    diagnostics: list[Diagnostic] = []
    seen: dict[str, Path] = {}
    for path in find_object_files(paths):
        text, obj, diags = _check_file(path)
        diagnostics.extend(diags)
        if obj is None:
            continue
        if obj.name in seen:
            diagnostics.append(error("K015", f"object type {obj.name!r} is already defined in {seen[obj.name]}",
                                     _name_span(text, path)))
        else:
            seen[obj.name] = path
    return diagnostics


def _name_span(text: str, path: Path) -> Span:
    root = compose_yaml(text, str(path), duplicate_keys=True)
    for key_node, value_node in root.value:
        if key_node.value == "name":
            return NodeReader(str(path)).span(value_node)
    return Span(str(path), 1, 1)


def load_object_file(path: str | os.PathLike) -> ObjectType:
    """Load one object file; KnowledgeBaseError (``path:line:col: cause``) if it does not validate."""
    _text, obj, diagnostics = _check_file(Path(path))
    if obj is None:
        raise KnowledgeBaseError(_one_line(diagnostics))
    return obj


def _one_line(diagnostics: list[Diagnostic]) -> str:
    first = diagnostics[0]
    more = f" (and {len(diagnostics) - 1} more error(s))" if len(diagnostics) > 1 else ""
    return f"{first.span}: {first.message} [{first.code}]{more}"


def load_knowledge_base(paths: list[Path] | None = None) -> KnowledgeBase:
    """Load object types from files or folders (default: the shipped ``library/objects``).

    Raises KnowledgeBaseError for a file that does not validate or a type name defined twice.
    """
    files = find_object_files(paths if paths is not None else [resources.objects_dir()])
    kb = KnowledgeBase()
    for path in files:
        obj = load_object_file(path)
        if obj.name in kb.types:
            raise KnowledgeBaseError(f"{path}: object type {obj.name!r} is already defined in {kb.types[obj.name].path} [K015]")
        kb.types[obj.name] = obj
    return kb
