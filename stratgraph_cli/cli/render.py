"""``stratgraph render FILE -o OUT``: draw a strategy graph (.dot, .svg, .png, .pdf; ``-o -``: SVG on stdout)."""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import deprecated, hidden_option, is_stdout, name_option, output_option, \
    quiet_option, staged_output, timeout_option, wrote
from stratgraph_cli.errors import InputError

#: What ``-o -`` draws: SVG, text that a browser, a pipe or a Markdown page takes (the
#: suffix of a file chooses its format; stdout has none).
STDOUT_DRAWING = Path("stdout.svg")


@app.command()
def render(
    file: Path = typer.Argument(..., help="Strategy file (.sg)."),
    output: Path = output_option("Output file; the format follows its suffix: .dot, .svg, .png, .pdf (-: SVG on "
                                        "stdout).", required=True),
    name: str | None = name_option("Strategy to draw (default: the file's last)."),
    expand: bool = typer.Option(False, "--expand", help="Inline sub-strategy calls instead of drawing them as clusters."),
    tight: bool = typer.Option(False, "--tightened", help="Label arcs and nodes with the minimal network's intervals (implies --expand)."),
    layout: str = typer.Option("lr", "--layout", help="lr: left to right (as in the paper's figures); tb: top down."),
    timeout: float = timeout_option(30.0, "Seconds allowed for the minimal network (--tightened)."),
    quiet: bool = quiet_option(),
    old_strategy: str | None = hidden_option("--strategy"),
) -> None:
    """Draw a strategy graph with its windows, intervals and constraints (Graphviz)."""
    from stratgraph_cli.cli.progress import say, set_verbosity
    from stratgraph_cli.pipeline import Strategy, check_drawing, draw

    set_verbosity(quiet)
    name = deprecated(name, old_strategy, "--strategy", "-n/--name")
    check_drawing(STDOUT_DRAWING if is_stdout(output) else output, layout)
    if not timeout > 0:
        raise InputError(f"--timeout {timeout:g}: must be a positive number of seconds")
    with staged_output(output, STDOUT_DRAWING.suffix) as path:
        exact = draw(Strategy.load(file, name), path, expand=expand, tightened=tight, layout=layout, timeout=timeout)
    if not exact:
        say("note: the minimal network was not completed in time; intervals shown are a sound superset")
    wrote(output)
