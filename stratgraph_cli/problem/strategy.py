"""A strategy loaded once: source → compiled graph → sub-strategies expanded → TDCSP.

:meth:`Strategy.load` is the one place a command turns a ``.sg`` file into the graph
it works on; :meth:`Strategy.lower` gives the TDCSP (§VII), :meth:`Strategy.pieces`
the TDCSPs planned one after the other (cut at subgoals), :meth:`Strategy.branch` the
problem of a conditional arc's branch. Errors in the source raise
:class:`~stratgraph_cli.errors.LanguageError` (with every diagnostic); the warnings
travel with the strategy in :attr:`Strategy.diagnostics`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from stratgraph_cli.errors import LanguageError

if TYPE_CHECKING:
    from stratgraph_cli.diagnostics import Diagnostic
    from stratgraph_cli.kb import KnowledgeBase
    from stratgraph_cli.lang.compiler import CompileResult
    from stratgraph_cli.model.graph import StrategyGraph
    from stratgraph_cli.model.tdcsp import TDCSP


def raise_errors(result: "CompileResult") -> None:
    """LanguageError carrying every error of ``result``, named by its first (no-op without errors)."""
    errors = result.errors
    if errors:
        first = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise LanguageError(errors, f"{first.span}: {first.message} [{first.code}]{more}")


@dataclass(frozen=True, eq=False)
class Strategy:
    """One strategy of a source file: as written (:attr:`written`) and with its
    sub-strategies expanded (:attr:`graph`, §IV-D, expanded when first asked for); the
    compile's warnings; the strategies its calls may name (:attr:`available`)."""

    written: "StrategyGraph"
    source: Path
    diagnostics: tuple["Diagnostic", ...] = ()
    available: dict[str, "StrategyGraph"] = field(default_factory=dict)

    @classmethod
    def load(cls, path: str | os.PathLike, name: str | None = None, *, kb: "KnowledgeBase | None" = None,
             check_time: bool = False) -> "Strategy":
        """The strategy ``name`` (default: the file's last) of the ``.sg`` file at ``path``.

        ``check_time`` also decides temporal consistency (an inconsistent strategy is
        then error E310). Raises InputError when the file cannot be read or has no such
        strategy, LanguageError when it does not compile.
        """
        from stratgraph_cli.lang.compiler import Compiler

        return cls.from_result(Compiler(kb, check_time=check_time).compile_file(path), name)

    @classmethod
    def from_text(cls, text: str, path: str = "<string>", name: str | None = None, *,
                  kb: "KnowledgeBase | None" = None, check_time: bool = False) -> "Strategy":
        """As :meth:`load`, for source text read as if from ``path``."""
        from stratgraph_cli.lang.compiler import Compiler

        return cls.from_result(Compiler(kb, check_time=check_time).compile_source(text, path), name)

    @classmethod
    def from_result(cls, result: "CompileResult", name: str | None = None) -> "Strategy":
        """The strategy ``name`` (default: the last) of a compiled file."""
        from stratgraph_cli.lang.compiler import pick_strategy

        raise_errors(result)
        return cls(pick_strategy(result, name), Path(result.path), tuple(result.diagnostics), dict(result.available))

    @classmethod
    def defined_in(cls, path: str | os.PathLike, name: str | None, recorded: str | None) -> str | None:
        """``name`` if given, else ``recorded`` (the strategy a trajectory or recording names)
        when the file at ``path`` defines it, else None (the file's last)."""
        if name is not None or recorded is None:
            return name
        from stratgraph_cli.lang.compiler import Compiler

        return recorded if recorded in Compiler(check_time=False).compile_file(path).strategies else None

    @property
    def name(self) -> str:
        return self.written.name

    @cached_property
    def graph(self) -> "StrategyGraph":
        """The strategy with its sub-strategies expanded (§IV-D)."""
        from stratgraph_cli.model.expand import expand

        return expand(self.written, self.available)

    @cached_property
    def tdcsp(self) -> "TDCSP":
        """The TDCSP of the expanded graph (§VII: node constraints split into arcs)."""
        from stratgraph_cli.model.lower import lower

        return lower(self.graph)

    def lower(self) -> "TDCSP":
        """The TDCSP of the expanded graph (computed once)."""
        return self.tdcsp

    def pieces(self) -> list["TDCSP"]:
        """The TDCSPs planned one after the other: the graph cut at its subgoals
        (:func:`stratgraph_cli.model.pieces.planning_pieces`)."""
        from stratgraph_cli.model.pieces import planning_pieces

        return planning_pieces(self.graph)

    def piece_graphs(self, expanded: bool = True) -> list["StrategyGraph"]:
        """The pieces of :meth:`pieces` as strategy graphs, of the expanded graph or (``expanded``
        False) of the graph as written (:func:`stratgraph_cli.model.pieces.subgoal_pieces`)."""
        from stratgraph_cli.model.pieces import subgoal_pieces

        return subgoal_pieces(self.graph if expanded else self.written)

    def tightened(self, timeout: float | None = None) -> tuple[dict, dict, bool]:
        """Arc intervals and node windows of the expanded graph from its minimal temporal
        network, for :func:`stratgraph_cli.model.render.render_graph` with ``expand=True``:
        ``(arc_intervals, node_windows, exact)``, per arc of the expanded graph the feasible
        values of t_target − t_source, per node its feasible times (s); ``exact`` is False
        when the temporal engine fell back to a sound superset within ``timeout`` (s).
        Raises TemporallyInconsistent (JobFailed) when no times satisfy the strategy."""
        from stratgraph_cli.temporal.tightening import minimal_network

        network = minimal_network(self.tdcsp, timeout=timeout)
        arc_intervals = {a.arc: tuple(network.arcs[a.index]) for a in self.tdcsp.arcs
                         if a.arc is not None and a.index in network.arcs}
        node_windows = {name: tuple(network.variables[name]) for name in self.graph.nodes if name in network.variables}
        return arc_intervals, node_windows, network.exact

    def branch(self, source: str, target: str) -> "TDCSP":
        """The problem of the branch of the conditional arc ``source -> target``
        (:func:`stratgraph_cli.model.pieces.branch_tdcsp`)."""
        from stratgraph_cli.model.pieces import branch_tdcsp

        return branch_tdcsp(self.graph, source, target)
