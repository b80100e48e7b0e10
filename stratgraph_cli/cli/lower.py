"""``stratgraph lower FILE``: the TDCSP of a strategy (sub-strategies expanded, §VII split)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from stratgraph_cli.cli.app import EXIT_USAGE, app
from stratgraph_cli.cli.options import TextOrJson, deprecated, emit, format_option, hidden_option, name_option, \
    output_option, quiet_option, report_format
from stratgraph_cli.errors import LanguageError


@app.command()
def lower(
    file: Path = typer.Argument(..., help="Strategy file (.sg)."),
    name: str | None = name_option("Strategy to lower (default: the file's last)."),
    output_format: TextOrJson | None = format_option("text, or json (format stratgraph.tdcsp/1); default: json "
                                                     "when -o names a .json file, else text."),
    output: Path | None = output_option("Write the TDCSP to this file instead of stdout."),
    quiet: bool = quiet_option(),
    old_strategy: str | None = hidden_option("--strategy"),
    old_json: bool = hidden_option("--json", flag=True),
) -> None:
    """Print the TDCSP of a strategy: variables, windows, arcs and their domain constraints.

    Text writes values as the language does (mm, deg, ms); json is in SI (m, rad, s).
    """
    from stratgraph_cli.cli.check import render_diagnostics
    from stratgraph_cli.cli.progress import set_verbosity
    from stratgraph_cli.pipeline import Strategy, tdcsp_text

    set_verbosity(quiet)
    name = deprecated(name, old_strategy, "--strategy", "-n/--name")
    chosen = report_format(output_format, output, old_json)
    try:
        tdcsp = Strategy.load(file, name).lower()
    except LanguageError as exc:
        typer.echo(render_diagnostics(exc.diagnostics, "text", {}), err=True)
        raise typer.Exit(EXIT_USAGE) from None
    emit(json.dumps(tdcsp.to_dict(), indent=2) if chosen == "json" else tdcsp_text(tdcsp), output)
