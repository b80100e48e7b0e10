"""``stratgraph check PATH...``: every diagnostic of strategy files and object YAML.

Folders are searched recursively for ``.sg`` files and knowledge-base object files
(YAML in a folder named ``objects`` or with a top-level ``geometry:`` key). Exit 0
when clean, 1 when errors were found (or warnings, with ``--strict``), 2 for bad
usage or a path that does not exist.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from stratgraph_cli.cli.app import EXIT_FAILED, app
from stratgraph_cli.cli.options import Format, emit, format_option, output_option, quiet_option, report_format, \
    verbose_option

if TYPE_CHECKING:
    from stratgraph_cli.diagnostics import Diagnostic


def _source_of(path: str, sources: dict[str, str]) -> str | None:
    if path not in sources:
        try:
            sources[path] = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            sources[path] = ""
    return sources[path] or None


def render_diagnostics(diagnostics: list[Diagnostic], output: str, sources: dict[str, str]) -> str:
    """Diagnostics as ``text`` (with source lines and carets), ``json`` or ``github`` annotations."""
    from stratgraph_cli.diagnostics import format_github, format_json, format_text
    if output == "json":
        return format_json(diagnostics)
    if output == "github":
        return "\n".join(format_github(d) for d in diagnostics)
    return "\n".join(format_text(d, _source_of(d.span.path, sources) if d.span else None) for d in diagnostics)


@app.command()
def check(
    paths: list[Path] = typer.Argument(..., help="Strategy files (.sg), object files (.yaml) or folders."),
    output_format: Format | None = format_option("text, json or github (annotations); default: json when -o "
                                                 "names a .json file, else text."),
    output: Path | None = output_option("Write the report to this file instead of stdout."),
    strict: bool = typer.Option(False, "--strict", help="Fail on warnings too."),
    quiet: bool = quiet_option(),
    verbose: bool = verbose_option("Name every file checked, with its errors and warnings."),
) -> None:
    """Check strategies and knowledge-base objects; report every error with its place."""
    from stratgraph_cli.cli.progress import detail, say, set_verbosity
    from stratgraph_cli.pipeline import check_paths

    set_verbosity(quiet, verbose)
    chosen = report_format(output_format, output)
    diagnostics, sources, files = check_paths(paths)
    if not files:
        say(f"warning: no strategy (.sg) or object (.yaml) files in {', '.join(str(p) for p in paths)}")
    errors = sum(1 for d in diagnostics if d.is_error)
    warnings = len(diagnostics) - errors
    for path in files:
        own = [d for d in diagnostics if d.span is not None and Path(d.span.path) == path]
        bad = sum(1 for d in own if d.is_error)
        detail(f"checked {path}: {bad} error(s), {len(own) - bad} warning(s)")
    if chosen == "json" or diagnostics or output is not None:
        emit(render_diagnostics(diagnostics, chosen, sources), output)
    if chosen == "text":
        say(f"{len(files)} file(s) checked: {errors} error(s), {warnings} warning(s)")
    if errors or (strict and warnings):
        raise typer.Exit(EXIT_FAILED)
