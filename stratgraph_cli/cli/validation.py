"""The report of ``robot check`` and ``scene check``: the problems found in one file."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from stratgraph_cli.cli.options import Report
from stratgraph_cli.errors import JobFailed


def report_problems(kind: str, path: Path, problems: list[str], summary: str, chosen: str,
                    output: Path | None) -> None:
    """Report ``problems`` of the ``kind`` file at ``path`` as ``chosen`` (text: each problem
    on stderr as ``PATH: problem``, then ``summary`` on stdout; json: one object; github:
    one ``::error`` annotation per problem) on stdout or into ``output``; JobFailed (exit
    1) when there are any."""
    report = Report(output)
    if chosen == "json":
        report.line(json.dumps({"kind": kind, "path": str(path), "ok": not problems, "problems": problems,
                                "summary": None if problems else summary}, indent=2))
    elif chosen == "github":
        for problem in problems:
            report.line(f"::error file={path},title=stratgraph {kind} check::{problem}")
    else:
        for problem in problems:
            typer.echo(f"{path}: {problem}", err=True)
        if not problems:
            report.line(summary)
    report.close()
    if problems:
        raise JobFailed(f"{kind} {path}: {len(problems)} problem(s)")
