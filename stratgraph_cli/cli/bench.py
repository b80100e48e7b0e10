"""``stratgraph bench [EXPERIMENT...]``: Table II measured on this machine or a Dask cluster (§VIII)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import MAX_COUNT, MAX_PLANNED_RUNS, MAX_RUNS, TextOrJson, deprecated, format_option, \
    hidden_option, is_stdout, output_option, quiet_option, refuse_stdout, report_format, seed_option, timeout_option
from stratgraph_cli.errors import InputError, JobFailed

EXIT_INTERRUPTED = 130
PEERS = ("ompl",)
DEFAULT_RESULTS = Path("bench-results.jsonl")


@app.command()
def bench(
    experiments: list[str] = typer.Argument(None, help="Experiment names (examples/experiments) or YAML paths; "
                                                        "default: every table and generalisation row."),
    generate: str | None = typer.Option(None, "--generate", metavar="FAMILY", help="Also bench generated constrained "
                                        "problems (#15): cone, slab, box, cone-slab, two-arc, or all (= "
                                        "panda-constrained: each in turn); problem k from seed --seed + k."),
    count: int | None = typer.Option(None, "--count", max=MAX_COUNT,
                                     help="How many problems --generate draws (default 20)."),
    into: Path | None = typer.Option(None, "--into", help="Folder --generate writes its problems to (default "
                                     "./generated; kept: the same seed loads the same problem)."),
    runs: int | None = typer.Option(None, "--runs", max=MAX_RUNS,
                                    help=f"Runs per experiment and planner (default: the experiment's; at most "
                                    f"{MAX_RUNS}, and {MAX_PLANNED_RUNS} in the sitting)."),
    jobs: int = typer.Option(1, "--jobs", help="Parallel worker processes (local pool)."),
    timeout: float | None = timeout_option(None, "Seconds per run (default: the experiment's)."),
    seed: int = seed_option("Seed of the first run; run k uses seed + k."),
    output: Path | None = output_option("Write the report to this file: every run, the summary and the machine "
                                        "(JSON unless --format text; -: on stdout, the table on stderr)."),
    output_format: TextOrJson | None = format_option("text or json: of -o's file (default: json), or on stdout "
                                                     "without -o (default: text, the table)."),
    plot: Path | None = typer.Option(None, "--plot", help="Write a PNG of the time distributions (needs matplotlib)."),
    markdown: Path | None = typer.Option(None, "--markdown", help="Write the table as Markdown."),
    planner: str | None = typer.Option(None, "--planner", help="Run only this one of the experiments' own planners: "
                                       "tdcsp-rrt or rrt (default: each experiment's planners)."),
    peer: list[str] = typer.Option([], "--peer", help="Also run a peer planner on single-arc problems: ompl."),
    ompl_range: float | None = typer.Option(None, "--ompl-range", help="RRTConnect range (rad) of the OMPL peer "
                                                                       "(default: OMPL's automatic range)."),
    results_file: Path | None = typer.Option(None, "--results", help="JSON Lines file every finished run is appended "
                                             "to (default: beside -o as .jsonl, else bench-results.jsonl)."),
    resume: Path | None = typer.Option(None, "--resume", help="Continue the results file FILE: skip the runs it "
                                       "holds for the same experiment contents, append the rest (no experiments "
                                       "named: the recorded sitting's experiments and options)."),
    report: Path | None = typer.Option(None, "--report", help="No runs: the table, JSON, Markdown and plot "
                                       "of the results file FILE."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Run on the Dask cluster at this address "
                                         "(tcp://HOST:8786; needs stratgraph[cluster])."),
    cluster: str | None = typer.Option(None, "--cluster", help="Start a local Dask cluster: local:N "
                                       "(N worker processes; needs stratgraph[cluster])."),
    quiet: bool = quiet_option(),
    old_json: Path | None = hidden_option("--json"),
) -> None:
    """Run TDCSP-RRT and the plain RRT baseline on each experiment; print Table II.

    Every returned trajectory is verified; one that fails verification is a failure.
    Each finished run is appended to the results file at once, so an interrupted bench
    continues with --resume FILE. Exit 0 when the benchmark ran (whatever the success
    rates), 1 when a run crashed or the cluster was lost, 2 bad input, 130 interrupted
    (the results so far are printed and written).
    """
    from stratgraph_cli.cli.progress import bench_progress_options, say, set_verbosity

    set_verbosity(quiet)
    output = deprecated(output, old_json, "--json FILE", "-o/--output FILE")
    _refuse_stdout(results_file, resume, markdown, plot, into)
    report_as = report_format(output_format, output, default="json" if output is not None else "text")
    if report is not None:
        if experiments or resume or scheduler or cluster or results_file:
            raise InputError("--report FILE makes the report of a results file: it takes no experiments and no "
                             "--resume, --results, --scheduler or --cluster")
        _check_writable([p for p in (output, markdown, plot) if p is not None])
        _report(report, output, report_as, markdown, plot, interrupted=False)
        return
    if resume is not None and not experiments:  # continue the recorded sitting as it was asked for
        runs, timeout, seed, peer, ompl_range, planner, experiments = _recorded(resume, runs, timeout, seed, peer,
                                                                                ompl_range, planner)
    _validate(runs, jobs, timeout, ompl_range, peer, planner)
    if generate is None and (count is not None or into is not None):
        raise InputError("--count and --into go with --generate FAMILY")
    if resume is not None and results_file is not None and resume != results_file:
        raise InputError("--resume FILE appends to FILE: leave out --results or give the same file")
    beside = output is not None and not is_stdout(output)
    results_path = resume or results_file or (output.with_suffix(".jsonl") if beside else DEFAULT_RESULTS)
    if resume is not None and not resume.is_file():
        raise InputError(f"--resume {resume}: no such results file")
    _check_writable([p for p in (output, markdown, plot, results_path) if p is not None])
    if plot is not None:
        _require_matplotlib(plot)

    from stratgraph_cli.pipeline.jobs.bench import BenchProgress, Interrupted, check_generate, generate_experiments, \
        make_executor, make_jobs, plan_runs, resolve_experiments, run_sitting

    selectors = [str(Path(e).resolve()) if Path(e).suffix in (".yaml", ".yml") else e for e in experiments or []]
    if generate is not None:  # its problems' experiment files, as if named: a --resume finds them again
        count, into = count if count is not None else 20, into if into is not None else Path("generated")
        check_generate(generate, count, seed)
        say(f"generating {count} {generate} problems from seed {seed} into {into}/")
        selectors += [str(p.resolve()) for p in generate_experiments(generate, count, seed, into.resolve())]
    chosen = resolve_experiments(selectors)
    # refused past MAX_PLANNED_RUNS as it is built
    work = make_jobs(chosen, runs=runs, timeout=timeout, seed=seed, peers=tuple(dict.fromkeys(peer)),
                     ompl_range=ompl_range, planners=None if planner is None else (planner,))
    if not work:
        raise InputError(f"--planner {planner}: no experiment chosen runs it "
                         "(an experiment's `planners` lists the planners it runs)")
    planned = plan_runs(chosen, work)
    settings = {"load_average_at_start": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
                "runs": runs, "jobs": jobs, "timeout": timeout, "seed": seed, "peers": list(peer), "ompl_range": ompl_range,
                "planner": planner,
                "executor": scheduler or cluster or f"local pool of {jobs}",
                "experiments": [e.name for e in chosen], "selectors": selectors, "command": " ".join(sys.argv[1:])}
    executor = make_executor(jobs, scheduler, cluster)
    interrupted, lost = False, None
    fresh: list = []
    try:
        if scheduler or cluster:
            say(f"Dask: {scheduler or cluster}, dashboard: {executor.dashboard_link or 'none'}")
        done_before = _already_done(resume, planned)
        say(f"results: {results_path} ({done_before} of {len(planned)} runs there already)")
        with BenchProgress(len(planned), done_before, **bench_progress_options()) as progress:
            def on_result(index, result) -> None:
                fresh.append(result)
                progress(index, result)

            try:
                run_sitting(executor, scheduler is not None or cluster is not None, chosen, planned, results_path,
                            resume is not None, settings, on_result)
            except Interrupted as exc:
                interrupted = True
                lost = str(exc) if type(exc) is not Interrupted else None
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()
    bad_input = [r for r in fresh if r.status == "input"]
    if bad_input:
        raise InputError(bad_input[0].reason)
    _report(results_path, output, report_as, markdown, plot, interrupted=interrupted)
    if generate is not None:  # the generated problems per family, after the table
        from stratgraph_cli.pipeline.jobs.bench import family_summary, report_of

        names = {e.name for e in chosen}
        lines = family_summary([r for r in report_of(results_path)[1] if r.experiment in names])
        typer.echo("\n".join(["per family:", *(f"  {line}" for line in lines)]),
                   err=(report_as == "json" and output is None) or is_stdout(output))
    crashed = [r for r in fresh if r.status == "crash"]
    if interrupted:
        typer.echo(f"continue with: stratgraph bench --resume {results_path}", err=True)
        if lost is not None:
            raise JobFailed(lost)
        raise typer.Exit(EXIT_INTERRUPTED)
    if crashed:
        raise JobFailed(f"{len(crashed)} run(s) crashed (first: {crashed[0].reason})")


def _refuse_stdout(results_file, resume, markdown, plot, into) -> None:
    """InputError for ``-`` (stdout) given where only a file or folder makes sense."""
    why = "the results file is appended to as each run finishes, and read back"
    refuse_stdout(results_file, "--results", why)
    refuse_stdout(resume, "--resume", why)
    refuse_stdout(markdown, "--markdown", "stdout carries the report (-o -)")
    refuse_stdout(plot, "--plot", "stdout carries the report (-o -)")
    refuse_stdout(into, "--into", "the generated problems are a folder of files")


def _validate(runs, jobs, timeout, ompl_range, peer, planner) -> None:
    """Check the options (InputError naming the first bad one)."""
    if runs is not None and runs < 1:
        raise InputError(f"--runs: expected a positive number of runs, got {runs}")
    if runs is not None and runs > MAX_RUNS:
        raise InputError(f"--runs: {runs} runs is over the limit of {MAX_RUNS}")
    if jobs < 1:
        raise InputError(f"--jobs: expected at least 1 worker, got {jobs}")
    if timeout is not None and not timeout > 0:
        raise InputError(f"--timeout: expected a positive number of seconds, got {timeout}")
    if ompl_range is not None and not ompl_range > 0:
        raise InputError(f"--ompl-range: expected a positive range in rad, got {ompl_range}")
    from stratgraph_cli.pipeline.jobs.bench import PLANNER_NAMES

    if planner is not None and planner not in PLANNER_NAMES:
        raise InputError(f"--planner: expected one of {', '.join(PLANNER_NAMES)}, got {planner!r}")
    for name in peer:
        if name not in PEERS:
            raise InputError(f"--peer: expected one of {', '.join(PEERS)}, got {name!r}")
    if "ompl" in peer:
        from stratgraph_cli.pipeline.jobs.bench import require_ompl

        require_ompl()


#: The types of the options a results file records for its sitting, which --resume reads back.
RECORDED = {"runs": (int, type(None)), "timeout": (int, float, type(None)), "seed": (int,),
            "peers": (list, type(None)), "ompl_range": (int, float, type(None)), "planner": (str, type(None)),
            "selectors": (list,)}


def _valid_recorded(key: str, value) -> bool:
    """Whether a recorded option of :data:`RECORDED` has its type (a seed ≥ 0, lists of names,
    a planner of the bench's)."""
    if isinstance(value, bool) or not isinstance(value, RECORDED[key]):
        return False
    if key == "seed":
        return value >= 0
    if key == "planner" and value is not None:
        from stratgraph_cli.pipeline.jobs.bench import PLANNER_NAMES

        return value in PLANNER_NAMES
    return not isinstance(value, list) or all(isinstance(v, str) for v in value)


def _recorded(resume: Path, runs, timeout, seed, peer, ompl_range, planner) -> tuple:
    """The options of the sitting recorded in ``resume``, where the command line gives none."""
    from stratgraph_cli.pipeline.jobs.bench import read_results

    stored = read_results(resume).settings
    if "selectors" not in stored:
        raise InputError(f"--resume {resume}: the file records no sitting; name the experiments")
    for key, value in stored.items():
        if key in RECORDED and not _valid_recorded(key, value):
            raise InputError(f"--resume {resume}: the recorded sitting's `{key}` is not valid ({value!r})")
    return (runs if runs is not None else stored.get("runs"), timeout if timeout is not None else stored.get("timeout"),
            seed if seed != 0 else stored.get("seed", 0), peer or list(stored.get("peers") or []),
            ompl_range if ompl_range is not None else stored.get("ompl_range"),
            planner if planner is not None else stored.get("planner"), list(stored["selectors"]))


def _already_done(resume: Path | None, planned) -> int:
    if resume is None:
        return 0
    from stratgraph_cli.pipeline.jobs.bench import read_results

    held = read_results(resume).runs
    return sum(1 for p in planned if p.key in held)


def _report(results_path: Path, output: Path | None, report_as: str, markdown: Path | None, plot: Path | None,
            interrupted: bool) -> None:
    """The report of the results file: the table on stdout (or, ``--format json`` without
    ``-o``, the JSON document), ``-o``'s file in the format chosen, the Markdown and the plot.
    With ``-o -`` stdout has only the report; the table is on stderr (json; not with ``-q``) or is the report."""
    import json

    from stratgraph_cli.pipeline.jobs.bench import document, markdown_report, plot_times, report_of, results_table
    from stratgraph_cli.cli.options import emit, rich_report
    from stratgraph_cli.cli.progress import VERBOSITY, say
    from stratgraph_cli.formats import write_atomic

    experiments, results, settings, done, planned = report_of(results_path)
    complete = done >= planned
    title = "stratgraph bench (measured; the paper's numbers in parentheses)"
    if not complete:
        title += f": {'interrupted, ' if interrupted else ''}incomplete, {done} of {planned} runs"
    table = results_table(experiments, results, title=title)
    settings = {**settings, "results_file": str(results_path), "runs_planned": planned, "runs_done": done}
    doc = json.dumps(document(experiments, results, settings, complete=complete), indent=1)
    if is_stdout(output):
        if report_as == "json" and not VERBOSITY.quiet:  # the table for people, beside the JSON
            rich_report(None, lambda console: console.print(table), width=200, err=True)
    elif output is not None or report_as == "text":
        rich_report(None, lambda console: console.print(table), width=200)
    for r in results:
        if r.status == "crash":
            typer.echo(f"crash: {r.experiment} {r.planner} seed {r.seed}: {r.reason}", err=True)
    if report_as == "json":
        emit(doc, output)
    elif output is not None:
        rich_report(output, lambda console: console.print(table), width=200)
    if markdown is not None:
        write_atomic(markdown, markdown_report(experiments, results, done, planned, results_path))
        say(f"wrote {markdown}")
    if plot is not None and results:
        plot_times(experiments, results, plot)
        say(f"wrote {plot}")


def _check_writable(paths: list[Path]) -> None:
    """InputError naming the first output that cannot be written (checked before any run)."""
    for path in paths:
        if is_stdout(path):
            continue
        folder = path.parent if str(path.parent) else Path(".")
        if path.is_dir():
            raise InputError(f"{path}: is a folder, expected a file to write")
        if not folder.is_dir():
            raise InputError(f"{path}: cannot write: no folder {folder}")
        if not os.access(folder, os.W_OK | os.X_OK) or (path.exists() and not os.access(path, os.W_OK)):
            raise InputError(f"{path}: cannot write: permission denied")
        _probe(path)


def _probe(path: Path) -> None:
    """Create and remove a ``path`` that does not exist yet, or open a regular file for
    appending: os.access says yes to root, also in /sys or /proc."""
    try:
        if not os.path.lexists(path):
            os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            os.unlink(path)
        elif path.is_file():
            open(path, "ab").close()
    except OSError as exc:
        raise InputError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _require_matplotlib(plot: Path) -> None:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError(f"{plot}: --plot needs matplotlib, which is not installed "
                         "(pip install 'stratgraph[bench]' or pip install matplotlib)") from None
