"""The strategy compiler: ``.sg`` file → StrategyGraphs (checked) → TDCSP.

``compile_file`` reports every diagnostic of a file and never raises on bad content;
``load_strategy`` and ``load_tdcsp`` raise :class:`LanguageError` when a file has
errors. ``use ... from "objects"`` imports knowledge-base types (the ``kb`` given, or
the shipped ``library/objects``); ``use ... from "other.sg"`` imports strategies,
looked up beside the importing file and then in the shipped ``library/strategies``;
any other source is a YAML file or folder of object types, relative to the file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from stratgraph_cli.diagnostics import Diagnostic, Span, error, warning
from stratgraph_cli.errors import InputError, KnowledgeBaseError, LanguageError
from stratgraph_cli.files import read_bytes
from stratgraph_cli.kb import KnowledgeBase, load_knowledge_base
from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.lang.parser import normalise_line_ends, parse_source
from stratgraph_cli.lang.resolve import FileScope, Signature, StrategyResolver, check_recursion
from stratgraph_cli.model.expand import (MAX_CALL_DEPTH, MAX_EXPANDED_SIZE, ExpansionLimit, check_expansion_limits,
                                          expand)
from stratgraph_cli.model.graph import StrategyGraph
from stratgraph_cli.model.lower import lower
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.resources import strategies_dir
from stratgraph_cli.collector import collector_paused
from stratgraph_cli.temporal.solver import check_tdcsp

KB_SOURCE = "objects"
#: Most bytes a strategy file may have (the library's largest is a few kB, a learned one
#: tens of kB): a larger file, or a device without end, is refused before it is parsed.
MAX_SOURCE_BYTES = 16 * 1024 * 1024
#: Wall time (s) the temporal consistency check of one strategy may take before it
#: reports "undecided" (W310) instead.
TEMPORAL_TIMEOUT = 5.0


@dataclass
class CompileResult:
    """Strategies of one file (declaration order), every diagnostic, and the source text.

    ``available`` holds every strategy a call in this file may reach: the file's own
    and the ones used from other files (transitively), by name, for expansion.
    """

    strategies: dict[str, StrategyGraph]
    diagnostics: list[Diagnostic]
    source: str
    path: str = ""
    available: dict[str, StrategyGraph] = field(default_factory=dict)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def ok(self) -> bool:
        return not self.errors


@lru_cache(maxsize=1)
def _shipped_kb() -> KnowledgeBase:
    return load_knowledge_base()


def decode_source(raw: bytes, path: str) -> tuple[str, list[Diagnostic]]:
    """UTF-8 text of ``raw``; an E004 diagnostic at the first bad byte if it is not UTF-8.

    A byte-order mark becomes a space so columns stay right.
    """
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        good = raw[: exc.start].decode("utf-8", errors="replace")
        line = good.count("\n") + 1
        col = len(good) - (good.rfind("\n") + 1) + 1
        return "", [error(codes.NOT_UTF8, f"not UTF-8 text: invalid byte 0x{raw[exc.start]:02x}",
                          Span(path, line, col, line, col + 1), "save the file as UTF-8")]
    if text.startswith("\ufeff"):
        text = " " + text[1:]
    return text, []


class Compiler:
    """Compiles files against one knowledge base, sharing used files between them."""

    def __init__(self, kb: KnowledgeBase | None = None, check_time: bool = True) -> None:
        self._kb = kb
        self.check_time = check_time
        self._done: dict[Path, CompileResult] = {}
        self._active: list[Path] = []

    @property
    def kb(self) -> KnowledgeBase:
        if self._kb is None:
            self._kb = _shipped_kb()
        return self._kb

    def compile_file(self, path: str | os.PathLike) -> CompileResult:
        """Compile the file at ``path``; InputError if it cannot be read at all."""
        p = Path(path)
        key = p.resolve()
        if key in self._done:
            return self._done[key]
        raw = read_bytes(p, MAX_SOURCE_BYTES)
        text, diagnostics = decode_source(raw, str(p))
        if diagnostics:
            result = CompileResult({}, diagnostics, text, str(p))
        else:
            self._active.append(key)
            try:
                result = self.compile_source(text, str(p))
            finally:
                self._active.pop()
        self._done[key] = result
        return result

    def compile_source(self, text: str, path: str) -> CompileResult:
        """Compile ``text`` as the contents of ``path`` (used files are relative to it)."""
        with collector_paused():
            return self._compile_source(text, path)

    def _compile_source(self, text: str, path: str) -> CompileResult:
        text = normalise_line_ends(text)
        parsed = parse_source(text, path)
        diagnostics = list(parsed.diagnostics)
        source = parsed.source
        scope = FileScope(path, broken=set(parsed.broken_strategies))
        available: dict[str, StrategyGraph] = {}
        self._imports(source, scope, available, diagnostics)

        decls: list[syntax.StrategyDecl] = []
        for decl in source.strategies:
            name = decl.name.text
            if name in scope.signatures or name in scope.broken:
                diagnostics.append(error(codes.DUPLICATE_STRATEGY, f"strategy '{name}' is defined twice "
                                         "(or also used from another file)", decl.name.span))
                continue
            calls = [s.call.name.text for s in decl.statements if isinstance(s, syntax.ArcDecl) and s.call]
            scope.signatures[name] = Signature(name, {p.name.text: p.type.text for p in decl.params}, calls)
            decls.append(decl)
        check_recursion(scope.signatures, decls, diagnostics)

        strategies: dict[str, StrategyGraph] = {}
        for decl in decls:
            strategies[decl.name.text] = StrategyResolver(decl, scope, diagnostics).resolve()
        available.update(strategies)
        if not source.strategies and not parsed.diagnostics:
            diagnostics.append(warning(codes.NO_STRATEGY, "the file defines no strategy", Span(path, 1, 1)))
        if not any(d.is_error for d in diagnostics):
            diagnostics.extend(expansion_diagnostics(strategies, available))
        if self.check_time and not any(d.is_error for d in diagnostics):
            for graph in strategies.values():
                diagnostics.extend(temporal_diagnostics(graph, available))
        diagnostics.sort(key=_position)
        return CompileResult(strategies, diagnostics, text, path, available)

    # -- use declarations
    def _imports(self, source: syntax.SourceFile, scope: FileScope, available: dict[str, StrategyGraph],
                 diagnostics: list[Diagnostic]) -> None:
        imported_at: dict[str, Span] = {}

        def claim(name: syntax.Name) -> bool:
            if name.text in imported_at:
                diagnostics.append(error(codes.DUPLICATE_IMPORT, f"'{name.text}' is imported twice", name.span,
                                         f"first imported at {imported_at[name.text]}"))
                return False
            imported_at[name.text] = name.span
            return True

        for use in source.uses:
            where = use.source.text
            if where.endswith(".sg"):
                result = self._used_file(use, scope.path, diagnostics)
                if result is None:
                    scope.broken.update(n.text for n in use.names)
                    continue
                for name in use.names:
                    graph = result.strategies.get(name.text)
                    if graph is None:
                        scope.broken.add(name.text)
                        diagnostics.append(error(codes.UNKNOWN_IMPORTED_STRATEGY,
                                                 f"{where} defines no strategy '{name.text}'", name.span,
                                                 f"it defines: {', '.join(result.strategies) or 'nothing'}"))
                        continue
                    if claim(name):
                        scope.signatures[name.text] = Signature(
                            name.text, {p.name: p.type_name for p in graph.parameters})
                        available.update({k: v for k, v in result.available.items() if k not in available})
                        available[name.text] = graph
                continue
            kb = self._used_kb(use, scope.path, diagnostics)
            if kb is None:
                scope.failed_types.update(n.text for n in use.names)
                continue
            for name in use.names:
                if name.text not in kb.types:
                    scope.failed_types.add(name.text)
                    known = ", ".join(sorted(kb.types)) or "none"
                    diagnostics.append(error(codes.UNKNOWN_OBJECT_TYPE,
                                             f"the knowledge base has no object type '{name.text}'", name.span,
                                             f"known types: {known}"))
                    continue
                if claim(name):
                    scope.types[name.text] = kb.types[name.text]

    def _used_kb(self, use: syntax.UseDecl, path: str, diagnostics: list[Diagnostic]) -> KnowledgeBase | None:
        where = use.source.text
        try:
            if where == KB_SOURCE:
                return self.kb
            if not where or Path(where).is_absolute():
                diagnostics.append(error(codes.BAD_USE_SOURCE, f"'{where}' is not a path relative to this file",
                                         use.source.span, f'the knowledge base is "{KB_SOURCE}"'))
                return None
            target = Path(path).parent / where
            if not target.exists():
                diagnostics.append(error(codes.BAD_USE_SOURCE, f"no object file or folder '{where}'",
                                         use.source.span, f'the knowledge base is "{KB_SOURCE}"; '
                                         "strategies come from a .sg file"))
                return None
            return load_knowledge_base([target])
        except KnowledgeBaseError as exc:
            diagnostics.append(error(codes.BAD_USE_SOURCE, f"the knowledge base does not load: {exc}",
                                     use.source.span))
            return None

    def _used_file(self, use: syntax.UseDecl, path: str, diagnostics: list[Diagnostic]) -> CompileResult | None:
        where = use.source.text
        candidates = [Path(path).parent / where, strategies_dir() / where]
        target = next((c for c in candidates if c.is_file()), None)
        if target is None:
            diagnostics.append(error(codes.BAD_USE_SOURCE, f"no strategy file '{where}' beside this file or in "
                                     "the strategy library", use.source.span))
            return None
        if target.resolve() in self._active:
            diagnostics.append(error(codes.IMPORT_CYCLE, f"'{where}' uses this file (directly or through others)",
                                     use.source.span, "files must not use each other in a cycle"))
            return None
        try:
            result = self.compile_file(target)
        except InputError as exc:
            diagnostics.append(error(codes.BAD_USE_SOURCE, f"cannot read '{where}': {exc}", use.source.span))
            return None
        if result.errors:
            first = result.errors[0]
            diagnostics.append(error(codes.BAD_USE_SOURCE, f"'{where}' has {len(result.errors)} error(s)",
                                     use.source.span, f"first: {first.span}: {first.message} [{first.code}]"))
            return None
        return result


def _position(d: Diagnostic) -> tuple:
    s = d.span
    return (s is None, s.path if s else "", s.line if s else 0, s.col if s else 0)


def expansion_diagnostics(strategies: dict[str, StrategyGraph], available: dict[str, StrategyGraph]) -> list[Diagnostic]:
    """E608 for each strategy whose call tree is deeper or larger than the expansion limits."""
    found = []
    for graph in strategies.values():
        try:
            check_expansion_limits(graph, available)
        except ExpansionLimit as exc:
            found.append(error(codes.EXPANSION_LIMIT, exc.cause, exc.span or graph.span,
                               f"at most {MAX_CALL_DEPTH} levels and {MAX_EXPANDED_SIZE} nodes and arcs"))
        except InputError:  # an unknown or recursive call: reported by the checks above
            continue
    return found


def temporal_diagnostics(graph: StrategyGraph, available: dict[str, StrategyGraph]) -> list[Diagnostic]:
    """E310 when the expanded, lowered strategy has no consistent assignment of times.

    The diagnostic points at the first constraint of the conflict (the core) and lists
    the others as notes.
    """
    try:
        tdcsp = lower(expand(graph, available))
    except InputError as exc:  # a structure the checks above let through
        return [warning(codes.TEMPORAL_UNDECIDED, f"temporal consistency of {graph.name} could not be "
                        f"checked: {exc}", graph.span)]
    try:
        solution = check_tdcsp(tdcsp, timeout=TEMPORAL_TIMEOUT, domains=False)  # consistency only
    except MemoryError:
        return [warning(codes.TEMPORAL_UNDECIDED, f"temporal consistency of {graph.name} could not be "
                        "checked: the problem is too large for the temporal solver", graph.span)]
    if solution.status == "consistent":
        return []
    if solution.status != "inconsistent":
        return [warning(codes.TEMPORAL_UNDECIDED, f"temporal consistency of {graph.name} could not be decided",
                        graph.span)]
    members = list(tdcsp.windows) + list(tdcsp.arcs)
    core = [members[i] for i in solution.core if 0 <= i < len(members)]
    described = []
    for c in core:
        if hasattr(c, "var"):
            described.append((c.origin, f"the window of node {c.var}"))
        else:
            described.append((c.origin, f"the node {c.node}" if c.node else f"arc {c.label or c.source + ' -> ' + c.target}"))
    located = [(o, w) for o, w in described if o is not None and o.path == (graph.span.path if graph.span else None)]
    span = located[0][0] if located else graph.span
    notes = tuple(f"{o}: {w} is part of the conflict" if o else f"{w} is part of the conflict" for o, w in described)
    return [error(codes.TEMPORALLY_INCONSISTENT, f"strategy {graph.name} is temporally inconsistent: "
                  "no times satisfy its windows and arc intervals together", span, *notes)]


def compile_file(path: str | os.PathLike, kb: KnowledgeBase | None = None) -> CompileResult:
    """Compile one ``.sg`` file: its strategies and all diagnostics (InputError if unreadable)."""
    return Compiler(kb).compile_file(path)


def compile_text(text: str, path: str = "<string>", kb: KnowledgeBase | None = None) -> CompileResult:
    """Compile source text as if read from ``path``."""
    return Compiler(kb).compile_source(text, path)


def _raise_errors(result: CompileResult) -> None:
    if result.errors:
        first = result.errors[0]
        more = f" (and {len(result.errors) - 1} more)" if len(result.errors) > 1 else ""
        raise LanguageError(result.errors, f"{first.span}: {first.message} [{first.code}]{more}")


def pick_strategy(result: CompileResult, name: str | None) -> StrategyGraph:
    """The strategy ``name`` of a compiled file, or its last one; InputError if absent."""
    if not result.strategies:
        raise InputError(f"{result.path}: defines no strategy")
    if name is None:
        return list(result.strategies.values())[-1]
    if name not in result.strategies:
        raise InputError(f"{result.path}: no strategy named {name!r} (it defines: {', '.join(result.strategies)})")
    return result.strategies[name]


def load_strategy(path: str | os.PathLike, name: str | None = None, kb: KnowledgeBase | None = None) -> StrategyGraph:
    """The strategy ``name`` (default: the last) of a file, not expanded; LanguageError on errors.

    Temporal consistency is not checked here (``check`` and the planner do that).
    """
    result = Compiler(kb, check_time=False).compile_file(path)
    _raise_errors(result)
    return pick_strategy(result, name)


def load_expanded(path: str | os.PathLike, name: str | None = None, kb: KnowledgeBase | None = None) -> StrategyGraph:
    """The strategy ``name`` (default: the last) with its sub-strategies expanded (§IV-D).

    LanguageError when the file has errors; temporal consistency is not checked here.
    """
    result = Compiler(kb, check_time=False).compile_file(path)
    _raise_errors(result)
    return expand(pick_strategy(result, name), result.available)


def load_tdcsp(path: str | os.PathLike, name: str | None = None, kb: KnowledgeBase | None = None) -> TDCSP:
    """The TDCSP of strategy ``name`` (default: the last): sub-strategies expanded, lowered (§VII).

    LanguageError when the file has errors; temporal consistency is not checked here.
    """
    return lower(load_expanded(path, name, kb))
