"""Row C for real, and the simulation's speed: the force grasp executed in MuJoCo under perturbation.

    python benchmarks/simulate.py [--plans 10] [--trials 10] [--jobs 1] [--perturb object=box,range=20mm]
                                  [--strategy force_grasp_barrett.sg] [--plan-seed 100] [--trial-seed 1000]
                                  [--margin 3] [--angle 8] [--share 0.5] [--judge] [--replan]
                                  [--no-approach-check] [--markdown docs/bench/simulate.md]

Row C: the strategy is planned with ``--plans`` planner seeds (from ``--plan-seed``) on
the ur5-barrett's scene, its regions drawn in by ``--margin`` mm and ``--angle`` degrees
(:func:`stratgraph_cli.execute.margin.inset`: room for the arm's tracking error; a tip's
region about the box ``--share`` of its radius narrower: the box moves under the hand as
the fingers close); a plan whose approach to the pose above the box passes the hand
through the box (the scene lets the hand touch the box, to grasp it, so the planner may;
:func:`stratgraph_cli.execute.approach.approach_contacts`) is refused and planned again
with the seed + 1000 (twice at most; ``--no-approach-check``: kept). Each plan
executed ``--trials`` times with the box's position perturbed as ``--perturb`` says
(default: uniformly in ±20 mm along x and y; trial seeds from ``--trial-seed``) in the
same scene with the hand allowed to touch the table (what the force condition feels;
:func:`stratgraph_cli.execute.contact.touchable`), monitored and judged on the strategy as
written. Reported: the executor's success
(the strategy's target reached within its time windows), how often the contact-triggered
arc fired (and whether in every success), verify's verdicts of the recordings (the
independent judge; ``--judge``), the failures' reasons.

Speed: simulated seconds per second of the control loop (wall, and CPU: this machine's
2 cores are shared, so the CPU figure is the one that does not depend on the load), for
one arm (UR5 + Barrett hand, a 0.1 kg box, 2 ms physics steps, control and monitor at
250 Hz, recording at 50 Hz), over every trial of the Row C run.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import tempfile
import time
from pathlib import Path

from stratgraph_cli import resources
from stratgraph_cli.bench import LocalExecutor
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.execute import TrialJob, parse_perturbation, run_trials, summarise
from stratgraph_cli.execute.approach import APPROACH_SEED_STEP, clear_approach
from stratgraph_cli.execute.contact import touchable
from stratgraph_cli.execute.margin import inset
from stratgraph_cli.files import write_atomic
from stratgraph_cli.formats.trajectory import save_trajectory
from stratgraph_cli.pipeline import Task
from stratgraph_cli.planning import plan

PLAN_SEEDS = 100
TRIAL_SEEDS = 1000


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval (95 %) of a success rate."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def _percent(interval: tuple[float, float]) -> str:
    return f"[{100 * interval[0]:.1f}, {100 * interval[1]:.1f}] %"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plans", type=int, default=10)
    parser.add_argument("--trials", type=int, default=10, help="trials per plan")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--plan-seed", type=int, default=PLAN_SEEDS)
    parser.add_argument("--trial-seed", type=int, default=TRIAL_SEEDS)
    parser.add_argument("--margin", type=float, default=3.0, help="planning margin of positions, mm")
    parser.add_argument("--angle", type=float, default=8.0, help="planning margin of orientations, degrees")
    parser.add_argument("--share", type=float, default=0.5,
                        help="a tip's region about an object planned this share of its radius narrower, at least")
    parser.add_argument("--perturb", default="object=box,range=20mm", help="as stratgraph simulate --perturb")
    parser.add_argument("--strategy", default="force_grasp_barrett.sg")
    parser.add_argument("--judge", action="store_true", help="verify every trial's recording")
    parser.add_argument("--replan", action="store_true", help="plan the rest on the spot when the contact arc fires")
    parser.add_argument("--no-approach-check", dest="approach_check", action="store_false",
                        help="keep a plan whose approach passes the hand through the box (default: refuse it, "
                             "plan again with seed + 1000)")
    parser.add_argument("--markdown", type=Path)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()

    strategy = resources.strategies_dir() / args.strategy
    task = Task.create(strategy, "ur5-barrett")
    perturbation = parse_perturbation(args.perturb)
    scratch = tempfile.TemporaryDirectory(prefix="simulate-bench-")  # plans and the scene copy, removed at the end
    folder = Path(scratch.name)
    scene = touchable(task.scene.path, {"table": ["G1"]}, folder / "force_grasp_contact.yaml")
    margin, angle = args.margin / 1000.0, math.radians(args.angle)
    planned_tdcsp = inset(task.tdcsp, margin, angle, args.share)
    pieces = [inset(p, margin, angle, args.share) for p in task.pieces]
    jobs, unplanned, refused = [], [], []
    planning_started = time.perf_counter()
    for k in range(args.plans):
        seed = args.plan_seed + k
        def planned(tried: int):
            return plan(planned_tdcsp, task.robot, task.scene, seed=tried, timeout=120.0, pieces=pieces)

        try:  # a plan whose approach sweeps the hand through the box: refused, planned again
            if args.approach_check:
                trajectory, used, refusals = clear_approach(task, seed, planned)
                refused += refusals
                if refusals and refusals[-1][0] == used:  # none clear: skipped
                    continue
            else:
                trajectory = planned(seed)
        except PlanningFailed as exc:
            unplanned.append((seed, str(exc)))
            continue
        path = folder / f"plan_{seed}.traj.json"
        save_trajectory(trajectory, path)
        jobs += [TrialJob(str(strategy), None, "ur5-barrett", str(scene), str(path), (perturbation,),
                          args.trial_seed + k * args.trials + j, None, 600.0, args.judge, args.replan)
                 for j in range(args.trials)]
    planning_time = time.perf_counter() - planning_started
    started = time.perf_counter()
    results = run_trials(LocalExecutor(args.jobs), jobs)
    wall = time.perf_counter() - started
    scratch.cleanup()
    summary = summarise(results)
    per_plan = {}
    for job, result in zip(jobs, results):
        per_plan.setdefault(Path(job.trajectory).name, []).append(result.success)
    lines = [
        f"# Row C in simulation: {task.tdcsp.strategy} on ur5-barrett, perturbed: {perturbation.describe()}",
        "",
        f"`python benchmarks/simulate.py --plans {args.plans} --trials {args.trials} --perturb {args.perturb}"
        f" --strategy {args.strategy} --plan-seed {args.plan_seed} --trial-seed {args.trial_seed}"
        f" --margin {args.margin:g} --angle {args.angle:g} --share {args.share:g}{' --judge' if args.judge else ''}"
        f"{' --replan' if args.replan else ''}{'' if args.approach_check else ' --no-approach-check'}"
        f" --jobs {args.jobs}` on "
        f"{platform.machine()} "
        f"(Python {platform.python_version()}); plan seeds {args.plan_seed}-{args.plan_seed + args.plans - 1}, "
        f"trial seeds {args.trial_seed}-{args.trial_seed + args.plans * args.trials - 1}.",
        "",
        "| measure | value |",
        "|---|---|",
        f"| trials | {summary.trials} ({len(per_plan)} plans; {len(unplanned)} planner seed(s) found no plan) |",
        f"| plans refused, the approach passing the hand through the box (planned again, seed + "
        f"{APPROACH_SEED_STEP}) | {len(refused)}"
        + (" (" + ", ".join(f"{s}: {link} at {t:.2f} s" for s, (t, link, _) in refused) + ")" if refused else "")
        + " |",
        f"| success (target reached in time) | {summary.successes}/{summary.trials} "
        f"({100 * summary.success_rate:.1f} %; Wilson 95 % {_percent(wilson(summary.successes, summary.trials))}) |",
    ]
    if summary.verdicts:
        both = sum(1 for r in results if r.success and r.verdict == "consistent")
        agree = sum(1 for r in results if r.success == (r.verdict == "consistent"))
        lines.append(f"| success and verify consistent | {both}/{summary.trials} ({100 * both / summary.trials:.1f} %; "
                     f"Wilson 95 % {_percent(wilson(both, summary.trials))}) |")
        lines.append(f"| verify's verdict = the executor's | {agree}/{summary.trials} |")
    for arc, count in sorted(summary.firings.items()):
        lines.append(f"| `{arc}` fired | {count} trial(s); in every success: "
                     f"{'yes' if summary.fired_in_every_success[arc] else 'no'} |")
    successes_fired = sum(1 for r in results if r.success and r.firings)
    refuted: dict[str, int] = {}
    for r in results:
        if r.refuted_by:
            kind = r.refuted_by.split(":")[0] + ": " + r.refuted_by.split(":")[1].split(" at ")[0].strip()
            refuted[kind] = refuted.get(kind, 0) + 1
    lines.append(f"| successes in which a conditional arc fired | {successes_fired}/{summary.successes} |")
    for reason, count in sorted(summary.failures.items(), key=lambda item: -item[1]):
        lines.append(f"| failed: {reason} | {count} |")
    for verdict, count in sorted(summary.verdicts.items()):
        lines.append(f"| verify: {verdict} | {count} |")
    for kind, count in sorted(refuted.items(), key=lambda item: -item[1]):
        lines.append(f"| verify's first issue: {kind} | {count} |")
    lines += [
        f"| simulated | {summary.sim_time:.1f} s |",
        f"| control loop, wall | {summary.wall_time:.1f} s ({summary.real_time_factor:.1f}x real time) |",
        f"| control loop, CPU | {summary.cpu_time:.1f} s ({summary.sim_time / max(summary.cpu_time, 1e-9):.1f}x "
        "real time per core) |",
        f"| whole run (wall, {args.jobs} workers, model builds and judging included) | {wall:.1f} s; "
        f"planning {planning_time:.1f} s |",
        "",
        "Success per plan: " + ", ".join(f"{name.split('_')[1].split('.')[0]}: {sum(v)}/{len(v)}"
                                         for name, v in per_plan.items()),
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        write_atomic(args.markdown, text)
    if args.json:
        write_atomic(args.json, json.dumps({"summary": summary.to_dict(), "trials": [r.to_dict() for r in results],
                                            "unplanned": unplanned, "refused": refused}, indent=1))


if __name__ == "__main__":
    main()
