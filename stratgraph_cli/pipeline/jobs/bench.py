"""Benchmark sittings and library CI on a local pool or a Dask cluster: what ``bench`` and
``ci`` run (:mod:`stratgraph_cli.bench`; docs/bench/index.md, docs/cluster.md)."""

from stratgraph_cli.bench import (PLANNER_NAMES, BenchProgress, Interrupted, check_generate, document, family_summary, generate_experiments,
                                  load_manifest, make_executor, make_jobs, markdown_report, plan_runs, plot_times,
                                  read_results, report_of, require_ompl, resolve_experiments, results_table, run_all,
                                  run_sitting)

__all__ = ["PLANNER_NAMES", "BenchProgress", "Interrupted", "check_generate", "document", "family_summary", "generate_experiments", "load_manifest",
           "make_executor", "make_jobs", "markdown_report", "plan_runs", "plot_times", "read_results", "report_of",
           "require_ompl", "resolve_experiments", "results_table", "run_all", "run_sitting"]
