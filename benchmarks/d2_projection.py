"""D2's failure mode (§VIII-D): plain projection onto the constraint manifold collides; TDCSP-RRT does not fail.

    .venv/bin/python benchmarks/d2_projection.py [--samples 300] [--plans 20] [--seed 0]
                                                 [--scene examples/scenes/d2_table.yaml] [--out FILE]

The paper: "Planning of D2.3 fails in 67 % attempts since the projection on the
constraint manifold isn't collision free in nearly all cases". Two measurements per row
D2.1-D2.3 (``library/strategies/d2_bypass.sg``), on the cluttered table scene and on the
same scene with its obstacles removed (the bare table):

1. **Plain projection**, the paper's ConstrainedSample + projection with no collision
   awareness, done by the planner's own code (``ConstrainedSampler.sample``: a uniform
   configuration, the box placed by IK in its regions with the planner's probability, then
   ``Projector.project``, Newton's method or Stilman's RGD). For every constraint set of
   the row (each arc's and the target's), ``--samples`` samples: the share the projection
   meets the constraints at all, the share of those in collision, and what they hit
   (clutter if any clutter object is in a colliding pair, else the table, else the robot
   itself).
2. **TDCSP-RRT**: ``--plans`` plans (seeds from ``--seed``), each trajectory judged by the
   judge process as the bench does; the share judged consistent, the median CPU time, and
   the share of the search's projected extensions that were in collision (and discarded).

Sample seeds: ``--seed`` + row index; plan seeds ``--seed`` ... ``--seed + plans - 1``.
The figures in docs/bench/index.md were made with ``--seed 0`` after the clutter was
placed with seeds 1000-1009.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time as wallclock
from collections import Counter
from pathlib import Path

import numpy as np
import yaml

from stratgraph_cli.bench.jobs import Job
from stratgraph_cli.bench.runs import judged, load_task
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.planning import plan
from stratgraph_cli.planning.rrt import TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace

ROWS = (("D2.1", "D2_1"), ("D2.2", "D2_2"), ("D2.3", "D2_3"))
STRATEGY = "library/strategies/d2_bypass.sg"
ROBOT = "kuka-schunk"
TIMEOUT = 20.0  # s, as the D2 experiments


def bare_copy(scene: Path, into: Path) -> Path:
    """The scene with its ``obstacles`` removed, written into ``into`` (same directory semantics)."""
    data = yaml.safe_load(scene.read_text())
    data["obstacles"] = []
    path = into / scene.name.replace(".yaml", "_bare.yaml")
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def plain_projection(name: str, scene: Path, samples: int, method: str, seed: int) -> dict:
    """Sample-and-project on every constraint set of strategy ``name``: counts."""
    task = load_task(STRATEGY, name, ROBOT, str(scene))
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    search = TDCSPRRT(task.tdcsp, space, np.random.default_rng(seed))
    search.projector.method = method
    clutter = {o.name for o in task.scene.obstacles}
    hits, total, met = Counter(), 0, 0
    started = wallclock.process_time()
    for k in search.arcs:
        evaluators = search.sets[k].evaluators
        for _ in range(samples):
            total += 1
            q = search.sampler.sample(evaluators, project=False)
            projected = search.projector.project(q, evaluators)
            if projected is None:
                continue
            met += 1
            pairs = task.scene.collisions(space.kin.full(projected))
            names = {n for pair in pairs for n in pair}
            hits["free" if not pairs else "clutter" if names & clutter else "table" if "table" in names else "self"] += 1
    colliding = met - hits["free"]
    return {"samples": total, "met": met, "colliding": colliding, "share": colliding / met if met else None,
            "hits": dict(hits), "cpu": wallclock.process_time() - started}


def tdcsp_rrt(experiment: str, name: str, scene: Path, plans: int, seed: int) -> dict:
    """``plans`` TDCSP-RRT plans of ``name``, judged; the search's extension collisions."""
    task = load_task(STRATEGY, name, ROBOT, str(scene))
    searches: dict[int, TDCSPRRT] = {}
    consistent, cpu, extensions, collided = 0, [], 0, 0
    resume = TDCSPRRT.resume

    def recorded(search: TDCSPRRT, *args, **kwargs):  # every search the planner runs, to read its counts
        searches[id(search)] = search
        return resume(search, *args, **kwargs)

    TDCSPRRT.resume = recorded
    try:
        for k in range(plans):
            job = Job(experiment, "tdcsp-rrt", seed + k, TIMEOUT, STRATEGY, name, ROBOT, str(scene), None)
            searches.clear()
            started = wallclock.process_time()
            try:
                trajectory = plan(task.tdcsp, task.robot, task.scene, seed=job.seed, timeout=TIMEOUT,
                                  pieces=task.pieces)
            except PlanningFailed:
                trajectory = None
            spent = wallclock.process_time() - started
            extensions += sum(s.stats.extensions for s in searches.values())
            collided += sum(s.stats.collisions for s in searches.values())
            if trajectory is not None and judged(job, trajectory)[0]:
                consistent += 1
                cpu.append(spent)
    finally:
        TDCSPRRT.resume = resume
    return {"plans": plans, "consistent": consistent, "median_cpu": statistics.median(cpu) if cpu else None,
            "extensions": extensions, "extension_collisions": collided,
            "extension_share": collided / extensions if extensions else None}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=300, help="samples per constraint set")
    parser.add_argument("--plans", type=int, default=20, help="TDCSP-RRT plans per row and scene")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--scene", type=Path, default=Path("examples/scenes/d2_table.yaml"))
    parser.add_argument("--out", type=Path, help="also write the Markdown table here")
    args = parser.parse_args(argv)
    lines = ["| row | scene | projected (Newton) | of them colliding | hit clutter / table / self "
             "| colliding (RGD) | TDCSP-RRT judged consistent | median CPU s | extensions colliding |",
             "|---|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        scenes = (("cluttered", args.scene.resolve()), ("bare", bare_copy(args.scene.resolve(), Path(tmp))))
        for i, (experiment, name) in enumerate(ROWS):
            for label, scene in scenes:
                newton = plain_projection(name, scene, args.samples, "newton", args.seed + i)
                rgd = plain_projection(name, scene, args.samples, "rgd", args.seed + i)
                ours = tdcsp_rrt(experiment, name, scene, args.plans, args.seed)
                h = newton["hits"]
                cpu = "-" if ours["median_cpu"] is None else f"{ours['median_cpu']:.3f}"
                line = (f"| {experiment} | {label} | {newton['met']}/{newton['samples']} | {newton['colliding']}/"
                        f"{newton['met']} ({100 * newton['share']:.0f} %) | {h.get('clutter', 0)} / {h.get('table', 0)} "
                        f"/ {h.get('self', 0)} | {rgd['colliding']}/{rgd['met']} ({100 * rgd['share']:.0f} %) | "
                        f"{ours['consistent']}/{ours['plans']} | {cpu} | {ours['extension_collisions']}/"
                        f"{ours['extensions']} ({100 * ours['extension_share']:.0f} %) |")
                lines.append(line)
                print(line, flush=True)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
