"""The planner's gate against the bench's judge: plan with and without verify's gate, judge both.

For every Table II row and seed, TDCSP-RRT plans the task twice in this process, once
with its own checks only (``gate=None``) and once with verify's swept gate on every piece
(``gate=refutation``, what ``stratgraph plan`` passes); each trajectory is then judged
by the judge process (``python -m stratgraph_cli.verify.worker``, fresh state per
judgement), as the bench does. Prints one line per run and a summary per row: judged
consistent, median planning wall time (s).

    nice .venv/bin/python benchmarks/judge_gate.py --seeds 5 [ROW ...]
"""

from __future__ import annotations

import argparse
import statistics
import time as wallclock

from stratgraph_cli.bench.experiment import resolve_experiments
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.bench.jobs import make_jobs
from stratgraph_cli.bench.runs import judged, load_task
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.planning import plan

ROWS = ["A", "B", "C", "D1", "D2.1", "D2.2", "D2.3", "D3"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rows", nargs="*", default=ROWS)
    parser.add_argument("--seeds", type=int, default=5)
    args = parser.parse_args()
    for experiment in resolve_experiments(args.rows):
        jobs = [j for j in make_jobs([experiment], runs=args.seeds) if j.planner == "tdcsp-rrt"]
        task = load_task(jobs[0].strategy_file, jobs[0].strategy_name, jobs[0].robot, jobs[0].scene)
        plan(task.tdcsp, task.robot, task.scene, seed=10_000, timeout=experiment.timeout, pieces=task.pieces)  # warm
        summary = {}
        for job in jobs:
            for name, gate in (("own checks", None), ("verify gate", refutation)):
                started = wallclock.monotonic()
                try:
                    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=job.seed, timeout=job.timeout,
                                      pieces=task.pieces, gate=gate)
                except PlanningFailed as exc:
                    print(f"{experiment.name} seed {job.seed} {name}: no plan ({exc.reason})")
                    summary.setdefault(name, []).append((False, wallclock.monotonic() - started))
                    continue
                consistent, why, judge_time = judged(job, trajectory)
                seconds = float(trajectory.planner.wall_time)
                summary.setdefault(name, []).append((consistent, seconds))
                print(f"{experiment.name} seed {job.seed} {name}: plan {seconds:.2f} s, judge {judge_time:.2f} s, "
                      f"{'consistent' if consistent else why}", flush=True)
        for name, runs in summary.items():
            ok = sum(1 for c, _ in runs if c)
            print(f"== {experiment.name} {name}: judged consistent {ok}/{len(runs)}, median plan "
                  f"{statistics.median(s for _, s in runs):.2f} s", flush=True)


if __name__ == "__main__":
    main()
