"""Drawing a strategy as ``stratgraph render`` does: Graphviz source of the graph as
written (sub-strategy calls as clusters) or expanded, optionally labelled with the
minimal temporal network's intervals, written in the format of the output's suffix."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError

if TYPE_CHECKING:
    from stratgraph_cli.problem.strategy import Strategy


def check_drawing(output: str | os.PathLike, layout: str) -> None:
    """InputError for an output suffix Graphviz cannot write or an unknown layout (lr, tb)."""
    from stratgraph_cli.model.render import LAYOUTS, output_format

    output_format(output)
    if layout not in LAYOUTS:
        raise InputError(f"unknown layout {layout!r}; use {' or '.join(LAYOUTS)}")


def draw(strategy: "Strategy", output: str | os.PathLike, *, expand: bool = False, tightened: bool = False,
         layout: str = "lr", timeout: float | None = None) -> bool:
    """Write the drawing of ``strategy`` to ``output`` (.dot, .gv, .svg, .png, .pdf).

    ``tightened`` labels arcs and nodes with the minimal network's intervals (drawing the
    expanded graph), computed within ``timeout`` s. Returns False when those intervals
    are a sound superset (the minimal network was not completed in time), else True.
    """
    from stratgraph_cli.model.render import render_graph, write_rendering

    check_drawing(output, layout)
    arc_intervals = node_windows = None
    exact = True
    if tightened:
        arc_intervals, node_windows, exact = strategy.tightened(timeout)
    source = render_graph(strategy.written, strategy.available, expand=expand or tightened,
                          arc_intervals=arc_intervals, node_windows=node_windows, layout=layout)
    write_rendering(source, output)
    return exact
