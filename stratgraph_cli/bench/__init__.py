"""Benchmarks of Table II (§VIII): experiments, run execution, results, plots.

``load_experiment(path)`` / ``resolve_experiments(selectors)`` read
``examples/experiments/*.yaml``; ``make_jobs(experiments, ...)`` lists the runs;
an :class:`Executor` (``LocalExecutor(workers)``) runs :func:`run_job` on them;
``summarise``, ``document``, ``results_table`` and ``plot_times`` report.
"""

from stratgraph_cli.bench.executor import Interrupted, LocalExecutor
from stratgraph_cli.bench.experiment import PLANNER_NAMES, Experiment, PaperNumbers, check_generate, generate_experiments, load_experiment, \
    resolve_experiments
from stratgraph_cli.bench.families import family_summary
from stratgraph_cli.bench.jobs import make_jobs
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.bench.manifest import load_manifest
from stratgraph_cli.bench.plot import plot_times
from stratgraph_cli.bench.progress import BenchProgress
from stratgraph_cli.bench.report import Summary, document, machine_info, results_table, summarise
from stratgraph_cli.bench.results import read_results
from stratgraph_cli.bench.runs import run_job
from stratgraph_cli.bench.sitting import make_executor, markdown_report, plan_runs, report_of, run_all, run_sitting
from stratgraph_cli.peers.ompl import require_ompl
from stratgraph_cli.planning.protocol import Executor, Job, RunResult

# The commands (stratgraph_cli.cli) import the bench through this package only (docs/architecture.md).
__all__ = ["PLANNER_NAMES", "BenchProgress", "Executor", "Experiment", "Interrupted", "Job", "LocalExecutor", "PaperNumbers",
           "RunResult", "Summary", "check_generate", "document", "family_summary", "generate_experiments", "load_experiment",
           "load_manifest", "machine_info", "make_executor", "make_jobs", "markdown_report", "plan_runs",
           "plot_times", "read_results", "refutation", "report_of", "require_ompl", "resolve_experiments",
           "results_table", "run_all", "run_job", "run_sitting", "summarise"]
