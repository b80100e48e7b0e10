"""Checking files as ``stratgraph check`` does: every diagnostic of strategy files and
knowledge-base object files, found under the paths given.

Folders are searched recursively for ``.sg`` files and object files (YAML in a folder
named ``objects`` or with a top-level ``geometry:`` key); hidden entries are skipped.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError

if TYPE_CHECKING:
    from stratgraph_cli.diagnostics import Diagnostic

STRATEGY_SUFFIX = ".sg"
YAML_SUFFIXES = (".yaml", ".yml")
_OBJECT_KEY = re.compile(r"^geometry\s*:", re.MULTILINE)


def _looks_like_object_file(path: Path) -> bool:
    if "objects" in path.parent.parts:
        return True
    try:
        return bool(_OBJECT_KEY.search(path.read_text(encoding="utf-8", errors="replace")))
    except OSError:
        return False


def collect_files(paths: list[Path]) -> tuple[list[Path], list[Path]]:
    """(strategy files, object files) named by ``paths``; InputError for a missing path."""
    strategies: list[Path] = []
    objects: list[Path] = []
    for p in paths:
        if p.is_dir():
            for f in sorted(p.rglob("*")):
                if not f.is_file() or any(part.startswith(".") for part in f.relative_to(p).parts):
                    continue
                if f.suffix == STRATEGY_SUFFIX:
                    strategies.append(f)
                elif f.suffix in YAML_SUFFIXES and _looks_like_object_file(f):
                    objects.append(f)
        elif p.is_file():
            (objects if p.suffix in YAML_SUFFIXES else strategies).append(p)
        elif p.exists():
            raise InputError(f"{p}: not a regular file or folder")
        else:
            raise InputError(f"{p}: no such file or folder")
    return strategies, objects


def check_paths(paths: list[Path]) -> tuple[list["Diagnostic"], dict[str, str], list[Path]]:
    """Every diagnostic of the files under ``paths``, their sources (path → text), and the
    files checked (strategies first, then object files)."""
    from stratgraph_cli.kb import validate_object_files
    from stratgraph_cli.lang.compiler import Compiler

    strategy_files, object_files = collect_files(paths)
    compiler = Compiler()
    diagnostics: list[Diagnostic] = []
    sources: dict[str, str] = {}
    for path in strategy_files:
        result = compiler.compile_file(path)
        sources[str(path)] = result.source
        diagnostics.extend(result.diagnostics)
    if object_files:
        diagnostics.extend(validate_object_files(object_files))
    return diagnostics, sources, [*strategy_files, *object_files]


def declaration_line(path: Path, name: str | None) -> int:
    """The line (1-based) declaring strategy ``name`` (default: the file's last) in ``path``; 1 if none."""
    from stratgraph_cli.files import read_text
    from stratgraph_cli.lang.compiler import MAX_SOURCE_BYTES
    from stratgraph_cli.lang.parser import parse_source

    line = 1
    declared = parse_source(read_text(path, MAX_SOURCE_BYTES), str(path)).source.strategies
    for decl in declared:
        if decl.name.text == name or (name is None and decl is declared[-1]):
            line = decl.span.line
    return line


def read_source(path: Path | None) -> bytes:
    """The bytes of the strategy file ``path`` (None: standard input), at most
    :data:`~stratgraph_cli.lang.compiler.MAX_SOURCE_BYTES`; InputError otherwise."""
    from stratgraph_cli.files import read_bytes, read_stream, standard_input
    from stratgraph_cli.lang.compiler import MAX_SOURCE_BYTES

    if path is None:
        return read_stream(standard_input(), "<stdin>", MAX_SOURCE_BYTES)
    return read_bytes(path, MAX_SOURCE_BYTES)


def format_file(raw: bytes, path: str) -> tuple[str, str | None, list["Diagnostic"]]:
    """``stratgraph fmt`` of one file: (source text, formatted text or None when it does not
    decode or parse, the diagnostics saying why)."""
    from stratgraph_cli.errors import LanguageError
    from stratgraph_cli.lang.compiler import decode_source
    from stratgraph_cli.lang.formatter import format_source

    text, diagnostics = decode_source(raw, path)
    if diagnostics:
        return text, None, list(diagnostics)
    try:
        return text, format_source(text, path), []
    except LanguageError as exc:
        return text, None, list(exc.diagnostics)
