"""``stratgraph ci MANIFEST``: a strategy library's CI — check every strategy, then plan each on
the robots and scenes its manifest names (on the local pool or a Dask cluster).

Exit 0 when every strategy compiles and every check's runs all succeed (planned and
verified), 1 when any failed, 2 for a bad manifest or option. ``--format github``
writes failures as GitHub Actions annotations on the strategy's declaration line.
"""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import EXIT_FAILED, app
from stratgraph_cli.cli.options import TextOrGithub, format_option, output_option, quiet_option


@app.command()
def ci(
    manifest: Path = typer.Argument(..., help="CI manifest (YAML): strategies × robots × scenes to keep plannable."),
    output_format: TextOrGithub | None = format_option("text (default) or github (annotations)."),
    output: Path | None = output_option("Write the report to this file instead of stdout."),
    jobs: int = typer.Option(1, "--jobs", help="Parallel worker processes (local pool)."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Plan on the Dask cluster at this address "
                                         "(tcp://HOST:8786; needs stratgraph[cluster])."),
    cluster: str | None = typer.Option(None, "--cluster", help="Plan on a local Dask cluster: local:N."),
    quiet: bool = quiet_option(),
) -> None:
    """Check a library's strategies and plan each on the robots and scenes of a manifest."""
    from stratgraph_cli.pipeline.jobs.bench import BenchProgress, load_manifest, make_executor, make_jobs, plan_runs, run_all
    from stratgraph_cli.cli.check import render_diagnostics
    from stratgraph_cli.cli.options import Report
    from stratgraph_cli.cli.progress import bench_progress_options, say, set_verbosity
    from stratgraph_cli.errors import InputError
    from stratgraph_cli.pipeline import check_paths

    set_verbosity(quiet)
    if jobs < 1:
        raise InputError(f"--jobs: expected at least 1 worker, got {jobs}")
    github = output_format is TextOrGithub.github
    report = Report(output)
    checks, _ = load_manifest(manifest)
    files = sorted({c.strategy_file for c in checks})
    diagnostics, sources, _ = check_paths(list(files))
    if diagnostics:
        report.line(render_diagnostics(diagnostics, "github" if github else "text", sources))
    broken = {d.span.path for d in diagnostics if d.is_error and d.span is not None}
    plannable = [c for c in checks if str(c.strategy_file) not in broken]
    work = make_jobs(plannable, gated=True)  # planned as `plan` plans: verify gates every found path
    executor = make_executor(jobs, scheduler, cluster)
    try:
        bundles = None
        if scheduler is not None or cluster is not None:
            say(f"Dask: {scheduler or cluster}, dashboard: {executor.dashboard_link or 'none'}")
            bundles = {p.job.experiment: p.bundle for p in plan_runs(plannable, work)}
        with BenchProgress(len(work), label="ci", **bench_progress_options()) as progress:
            results = run_all(executor, work, progress, bundles)
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()
    failed = len(checks) - len(plannable)
    for check in plannable:
        runs = [r for r in results if r.experiment == check.name]
        bad = [r for r in runs if not r.success]
        if not bad:
            if not github:
                report.line(f"ok    {check.name} ({len(runs)} run(s), {max(r.time for r in runs):.2f} s at most)")
            continue
        failed += 1
        why = f"{len(bad)} of {len(runs)} run(s) failed; seed {bad[0].seed}: {bad[0].reason or bad[0].status}"
        report.line(_annotation(check, why) if github else f"FAIL  {check.name}: {why}")
    for check in checks:
        if check not in plannable and not github:
            report.line(f"FAIL  {check.name}: {check.strategy_file} does not compile")
    report.close()
    say(f"{len(checks)} check(s): {len(checks) - failed} ok, {failed} failed")
    if failed:
        raise typer.Exit(EXIT_FAILED)


def _annotation(check, why: str) -> str:
    """A GitHub Actions error annotation on the line declaring the check's strategy."""
    from stratgraph_cli.pipeline import declaration_line

    line = declaration_line(check.strategy_file, check.strategy_name)
    message = f"{check.name}: {why}".replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    return f"::error file={check.strategy_file},line={line},title=stratgraph ci (not plannable)::{message}"
