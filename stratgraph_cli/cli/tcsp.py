"""``stratgraph tcsp FILE.json``: decide a temporal problem, print the result (JSON by default).

The verdict (assignment or core) is written and flushed as soon as it is known; with
``--domains`` the feasible domains follow in the same JSON object, bounded by the same
``--timeout`` (exact, or a sound superset with ``"domains_exact": false``).

Exit codes: 0 decided (consistent or inconsistent), 1 undecided within ``--timeout``
(status "unknown", with the AC-3 bounds as ``domains``), 2 unreadable or malformed input.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import typer

from stratgraph_cli.cli.app import EXIT_FAILED, app
from stratgraph_cli.cli.options import TextOrJson, emit, format_option, output_option, quiet_option, \
    report_format, timeout_option

#: Seconds ``tcsp`` may spend in all (decision, core minimisation, domains) by default.
DEFAULT_TIMEOUT = 5.0


def _interval_text(lo: float | None, hi: float | None) -> str:
    return f"[{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}]"


def result_text(result: dict) -> str:
    """The result for people: status, then the assignment, core or domains (s)."""
    lines = [f"status: {result['status']}"]
    lines += [f"  {name} = {t:g} s" for name, t in (result.get("assignment") or {}).items()]
    if "core" in result:
        lines.append(f"core: constraints {', '.join(str(c) for c in result['core'])}")
    if "domains" in result:
        lines.append("domains (s)" + ("" if result.get("domains_exact", True) else ", a sound superset") + ":")
        lines += [f"  {name} in {' u '.join(_interval_text(lo, hi) for lo, hi in union) or 'nothing'}"
                  for name, union in result["domains"].items()]
    return "\n".join(lines)


@app.command()
def tcsp(
    file: Path = typer.Argument(..., help="temporal problem JSON (DESIGN.md format, or `lower --format json` output)"),
    timeout: float = timeout_option(DEFAULT_TIMEOUT, "seconds for the whole command; past it: status unknown "
                                                     "(exit 1), or domains as a sound superset"),
    domains: bool = typer.Option(False, "--domains", help="also compute each variable's feasible times"),
    output_format: TextOrJson | None = format_option("json (default) or text."),
    output: Path | None = output_option("Write the result to this file instead of stdout."),
    quiet: bool = quiet_option(),
) -> None:
    """Decide a disjunctive temporal problem: a consistent assignment or an unsatisfiable core."""
    from stratgraph_cli.cli.progress import Status, set_verbosity
    from stratgraph_cli.pipeline.temporal import feasible_times, load_problem, verdict

    set_verbosity(quiet)
    if not timeout >= 0:
        raise typer.BadParameter(f"expected seconds ≥ 0, got {timeout}", param_hint="--timeout")
    chosen = report_format(output_format, output, default="json")
    deadline = time.perf_counter() + timeout
    problem = load_problem(file)
    with Status(f"tcsp: deciding {file.name}") as status:
        status.update(f"tcsp: deciding {file.name} ({len(problem.variables)} variables, "
                      f"{len(problem.constraints)} constraints, timeout {timeout:g} s)")
        head = verdict(problem, deadline - time.perf_counter())
        streamed = chosen == "json" and output is None and head["status"] == "consistent" and domains
        if streamed:  # the verdict now, the domains when they are known: one JSON object
            sys.stdout.write(json.dumps(head, indent=2)[:-2])
            sys.stdout.flush()
        if head["status"] == "consistent" and domains:
            status.update(f"tcsp: feasible times of {file.name}")
            tail = feasible_times(problem, deadline)
        else:
            tail = {}
    if streamed:
        sys.stdout.write(",\n" + json.dumps(tail, indent=2)[2:] + "\n")
        sys.stdout.flush()
    else:
        result = {**head, **tail}
        emit(json.dumps(result, indent=2) if chosen == "json" else result_text(result), output)
    if head["status"] == "unknown":
        raise typer.Exit(EXIT_FAILED)
