"""Time `verify_trajectory` on planned trajectories: the planner's gate calls and whole plans.

    python benchmarks/verify_speed.py [--experiments panda-orientation A] [--seeds 0 1 2] [--repeat 20]
                                      [--reports OUT.json]

Plans each experiment (examples/experiments/NAME.yaml) once per seed with
``stratgraph_cli.planning.plan``, recording every call of the planner's final gate
(``planning.acceptance.refutation``: one per planned piece, plus the joined path);
then times ``verify_trajectory`` on the recorded gate inputs and on the returned
trajectories, ``--repeat`` times each, and prints the median ms per call. ``--reports``
writes every report's JSON (to compare the verdicts of two versions of the verifier).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from stratgraph_cli.bench.experiment import load_experiment
from stratgraph_cli.bench.runs import load_problem
from stratgraph_cli.io.trajectory import PlannerInfo, Trajectory
from stratgraph_cli.planning import plan
from stratgraph_cli.planning import planner as planner_module
from stratgraph_cli.verify import verify_trajectory

EXPERIMENTS = Path(__file__).resolve().parent.parent / "examples" / "experiments"


def gate_trajectory(tdcsp, robot, scene, times, positions, node_times, pick_ups=()):
    """The trajectory the gate builds from its arguments (as planning.acceptance.refutation does)."""
    return Trajectory(robot.name, tdcsp.strategy, tuple(robot.joint_names), np.asarray(times), np.asarray(positions),
                      dict(node_times), PlannerInfo("gate"), [], str(scene.path), list(pick_ups))


def planned_cases(name: str, seeds: list[int]) -> list[tuple[str, tuple]]:
    """(label, verify_trajectory arguments) of every gate call and every returned plan."""
    experiment = load_experiment(EXPERIMENTS / f"{name}.yaml")
    problem = load_problem(str(experiment.strategy_file), experiment.strategy_name, experiment.robot,
                           str(experiment.scene))
    cases: list[tuple[str, tuple]] = []
    original = planner_module.refutation

    def recording(tdcsp, robot, scene, times, positions, node_times, pick_ups=()):
        cases.append((f"{name} gate", (gate_trajectory(tdcsp, robot, scene, times, positions, node_times, pick_ups),
                                       tdcsp, robot, scene)))
        return original(tdcsp, robot, scene, times, positions, node_times, pick_ups)

    planner_module.refutation = recording
    try:
        for seed in seeds:
            trajectory = plan(problem.tdcsp, problem.robot, problem.scene, seed=seed, timeout=experiment.timeout,
                              pieces=problem.pieces)
            cases.append((f"{name} plan", (trajectory, problem.tdcsp, problem.robot, problem.scene)))
    finally:
        planner_module.refutation = original
    return cases


def median_ms(repeat: int, args: tuple) -> float:
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        verify_trajectory(*args)
        samples.append(time.perf_counter() - start)
    return 1000 * statistics.median(samples)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", nargs="+", default=["panda-orientation", "A"])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--reports", type=Path, help="write every report's JSON here")
    args = parser.parse_args(argv)
    cases = [case for name in args.experiments for case in planned_cases(name, args.seeds)]
    for _, case in cases:  # warm-up: imports, first compilations, caches
        verify_trajectory(*case)
    print(f"{'case':<24} {'calls':>5} {'samples':>8} {'median ms/call':>15}")
    reports = []
    for label in dict.fromkeys(label for label, _ in cases):
        mine = [case for lab, case in cases if lab == label]
        times = [median_ms(args.repeat, case) for case in mine]
        samples = [verify_trajectory(*case).samples for case in mine]
        print(f"{label:<24} {len(mine):>5} {statistics.median(samples):>8.0f} {statistics.median(times):>15.2f}")
    if args.reports is not None:
        reports = [{"case": label, "report": verify_trajectory(*case).to_dict()} for label, case in cases]
        args.reports.write_text(json.dumps(reports, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
