"""``stratgraph linearise FILE``: the pieces of a strategy between its subgoals (§VII end).

A piece is what ``plan`` plans in one go (:mod:`stratgraph_cli.model.pieces`): the
graph is cut at its subgoals, the cut nodes that carry node constraints; a cut node
without constraints lies inside a piece. ``plan`` reports the same number of pieces.
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import TextOrJson, deprecated, emit, format_option, hidden_option, name_option, \
    output_option, quiet_option, report_format


@app.command()
def linearise(
    file: Path = typer.Argument(..., help="Strategy file (.sg)."),
    name: str | None = name_option("Strategy to linearise (default: the file's last)."),
    output_format: TextOrJson | None = format_option("text, or json (format stratgraph.linearised/1); default: "
                                                     "json when -o names a .json file, else text."),
    output: Path | None = output_option("Write the pieces to this file instead of stdout."),
    no_expand: bool = typer.Option(False, "--no-expand", help="Cut the graph as written, without inlining sub-strategies."),
    quiet: bool = quiet_option(),
    old_strategy: str | None = hidden_option("--strategy"),
    old_json: bool = hidden_option("--json", flag=True),
) -> None:
    """Print the pieces a plan is made of: the sub-graphs between consecutive subgoals."""
    from stratgraph_cli.cli.progress import set_verbosity
    from stratgraph_cli.pipeline import Linearised, Strategy

    set_verbosity(quiet)
    name = deprecated(name, old_strategy, "--strategy", "-n/--name")
    chosen = report_format(output_format, output, old_json)
    pieces = Linearised(Strategy.load(file, name), expanded=not no_expand)
    emit(json.dumps(pieces.document(), indent=2) if chosen == "json" else pieces.text(), output)
