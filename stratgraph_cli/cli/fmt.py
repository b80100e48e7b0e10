"""``stratgraph fmt PATH...``: rewrite strategy files in the canonical layout.

``-`` formats standard input to standard output. ``--check`` writes nothing and
exits 1 when a file would change; ``--diff`` prints a unified diff instead of
writing. A file that does not parse is reported and left alone (exit 1).
"""

from __future__ import annotations

import difflib
import sys
from pathlib import Path

import typer

from stratgraph_cli.cli.app import EXIT_FAILED, EXIT_USAGE, app
from stratgraph_cli.cli.options import quiet_option

STDIN = "-"


def _format(raw: bytes, path: str) -> tuple[str, str | None]:
    """(source text, formatted text or None when it does not parse; diagnostics printed)."""
    from stratgraph_cli.cli.check import render_diagnostics
    from stratgraph_cli.pipeline import format_file

    text, formatted, diagnostics = format_file(raw, path)
    if diagnostics:
        typer.echo(render_diagnostics(diagnostics, "text", {path: text}), err=True)
    return text, formatted


@app.command()
def fmt(
    paths: list[str] = typer.Argument(..., help="Strategy files or folders; '-' reads standard input."),
    check: bool = typer.Option(False, "--check", help="Write nothing; exit 1 if a file would change."),
    diff: bool = typer.Option(False, "--diff", help="Print a unified diff instead of writing."),
    quiet: bool = quiet_option(),
) -> None:
    """Format strategy files in place in the one canonical layout, keeping comments."""
    from stratgraph_cli.cli.progress import say, set_verbosity
    from stratgraph_cli.errors import InputError
    from stratgraph_cli.formats import write_atomic
    from stratgraph_cli.pipeline import collect_files, read_source

    set_verbosity(quiet)
    failed = False
    if STDIN in paths:
        if len(paths) > 1:
            raise typer.BadParameter("'-' (standard input) cannot be combined with other paths")
        text, formatted = _format(read_source(None), "<stdin>")
        if formatted is None:
            raise typer.Exit(EXIT_FAILED)
        if diff:
            sys.stdout.write("".join(difflib.unified_diff(text.splitlines(True), formatted.splitlines(True),
                                                          "<stdin>", "<stdin> (formatted)")))
        elif not check:
            sys.stdout.write(formatted)
        if check and formatted != text:
            raise typer.Exit(EXIT_FAILED)
        return
    files, _objects = collect_files([Path(p) for p in paths])
    changed, unreadable = 0, False
    for path in files:
        try:
            raw = read_source(path)
        except InputError as exc:  # the others are still formatted; exit 2 at the end
            typer.echo(f"stratgraph: error: {exc}", err=True)
            unreadable = True
            continue
        text, formatted = _format(raw, str(path))
        if formatted is None:
            failed = True
            continue
        if formatted == text:
            continue
        changed += 1
        if diff:
            typer.echo("".join(difflib.unified_diff(text.splitlines(True), formatted.splitlines(True),
                                                    str(path), f"{path} (formatted)")), nl=False)
        if check:
            say(f"would reformat {path}")
        elif not diff:
            write_atomic(path, formatted)
            say(f"reformatted {path}")
    if check and changed:
        failed = True
    if unreadable:
        raise typer.Exit(EXIT_USAGE)
    if failed:
        raise typer.Exit(EXIT_FAILED)
