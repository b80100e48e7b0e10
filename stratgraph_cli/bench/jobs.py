"""The runs of a benchmark: one job per experiment, planner and seed."""

from __future__ import annotations

from stratgraph_cli.bench.experiment import MAX_PLANNED_RUNS, Experiment
from stratgraph_cli.errors import InputError
from stratgraph_cli.planning.protocol import Job

#: Most runs of the plain RRT baseline per experiment: it mostly runs to its time limit,
#: and 10 runs tell 0 % (Wilson 95 %: 0-28 %) from the paper's 81 %.
BASELINE_RUNS = 10


def make_jobs(experiments: list[Experiment], runs: int | None = None, timeout: float | None = None,
              seed: int = 0, peers: tuple[str, ...] = (), ompl_range: float | None = None,
              planners: tuple[str, ...] | None = None, gated: bool = False) -> list[Job]:
    """Jobs for every experiment × planner (its own, then ``peers``) × run.

    Run k uses seed ``seed + k`` with every planner (paired runs, distinct seeds); the
    plain RRT baseline runs at most :data:`BASELINE_RUNS` of them.
    ``runs`` and ``timeout`` (s) override the experiment's own when given;
    ``ompl_range`` (rad) is the OMPL peer's RRTConnect range (None: OMPL's automatic one);
    ``planners`` (None: all) keeps only those of each experiment's own planners;
    ``gated`` plans TDCSP-RRT and the RRT with verify as their gate (:attr:`Job.gated`).
    InputError, before more are built, when there would be more than :data:`MAX_PLANNED_RUNS`.
    """
    jobs = []
    for e in experiments:
        n = runs if runs is not None else e.runs
        limit = timeout if timeout is not None else e.timeout
        own = e.planners if planners is None else tuple(p for p in e.planners if p in planners)
        for planner in (*own, *peers):
            for k in range(min(n, BASELINE_RUNS) if planner == "rrt" else n):
                jobs.append(Job(e.name, planner, seed + k, limit, str(e.strategy_file), e.strategy_name,
                                e.robot, str(e.scene), ompl_range if planner == "ompl" else None,
                                gated and planner != "ompl"))
        if len(jobs) > MAX_PLANNED_RUNS:  # checked per experiment: at most one experiment's jobs over
            raise InputError(f"the sitting would plan more than {MAX_PLANNED_RUNS} runs (the limit; "
                             f"{len(experiments)} experiment(s)): give fewer --runs, --count or experiments")
    return jobs
