"""Scenes with many box obstacles: scene loading, collision-world build, queries, memory.

    python benchmarks/obstacles.py [--sizes 0,10,100,500,1000,2000,5000,10000] [--queries 1000]
                                   [--seed 0] [--timeout 300] [--memory-gib 8]

Each size runs in a fresh process (``--child N``), so one size's memory and caches do
not reach the next. A scene has the panda at the world origin, the pour-in's table,
glass and held bottle (``examples/scenes/panda_pour.yaml``) and N boxes (sides 3–15 cm,
random orientation about z) spread at a constant density (one per 0.05 m² of floor, z
in 0–1.5 m) over a ring from 0.9 m around the robot's base: the nearest are within
reach of the arm and the held bottle, the farthest 12.6 m away at N = 10,000. The
obstacles come from ``--seed``; the 1,000 query configurations (uniform within the
joint limits) from ``--seed`` too, the same for every N.

Columns: ``load`` (s) is ``load_scene`` with the robot already loaded, ``of it YAML``
(s) the bounded YAML reader alone (``stratgraph_cli.files.read_yaml``); ``build`` (s) is
``Scene.collision_world()``; ``query`` (µs) is the median of ``Scene.in_collision``
over the queries, ``colliding`` the share of them in collision; ``naming`` (µs) the
median of ``Scene.collisions`` (every colliding pair by name) over the first 20;
``max RSS`` (MiB) the child's peak resident memory (``ru_maxrss``) when its last stage
finished. A size that runs past ``--timeout`` or ``--memory-gib`` of address space is
reported as not finished, with the stages it did finish.

The last rows are the per-check cost of the planner's collision check on the shipped
pour-in scenes (``examples/scenes/panda_pour.yaml``, ``kitchen_pour.yaml``): the median
of ``Scene.in_collision`` on 2,000 configurations near the start (every active joint
moved by a normal 0.3 rad), as the planner's samples are.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

DENSITY_AREA = 0.05  # m² of floor per obstacle
INNER_RADIUS = 0.9  # m: the ring of obstacles starts here (the panda reaches 0.86 m)
POUR_SCENES = ("panda_pour.yaml", "kitchen_pour.yaml")


def scene_text(n: int, seed: int) -> str:
    """The YAML of the pour-in table scene with ``n`` seeded box obstacles."""
    rng = np.random.default_rng(seed)
    outer = math.sqrt(INNER_RADIUS ** 2 + n * DENSITY_AREA / math.pi)
    lines = [
        "robot: panda",
        "objects:",
        "  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}",
        "  glass: {type: Glass, pose: {xyz: [0.5, -0.2, 0.0]}}",
        "  bottle: {type: Bottle, held_by: H1, grasp: grasp}",
        "obstacles:" if n else "obstacles: []",
    ]
    for k in range(n):
        radius = math.sqrt(rng.uniform(INNER_RADIUS ** 2, outer ** 2))  # uniform over the ring's area
        angle = rng.uniform(0.0, 2.0 * math.pi)
        size = rng.uniform(0.03, 0.15, 3)
        xyz = (radius * math.cos(angle), radius * math.sin(angle), rng.uniform(0.0, 1.5))
        lines.append(f"  - {{name: box{k}, shape: box, size: [{size[0]:.4f}, {size[1]:.4f}, {size[2]:.4f}], "
                     f"pose: {{xyz: [{xyz[0]:.4f}, {xyz[1]:.4f}, {xyz[2]:.4f}], rpy: [0, 0, {rng.uniform(-3.14, 3.14):.4f}]}}}}")
    lines.append("start: {panda_joint1: 0.1126, panda_joint2: -0.6474, panda_joint3: 0.4403, panda_joint4: -2.9218, "
                 "panda_joint5: -2.4421, panda_joint6: 2.3902, panda_joint7: 0.5244, panda_finger_joint1: 0.03}")
    return "\n".join(lines) + "\n"


def median_us(fn, inputs) -> float:
    """Median wall time (µs) of ``fn`` over ``inputs``."""
    clock = time.perf_counter
    times = np.empty(len(inputs))
    for k, x in enumerate(inputs):
        start = clock()
        fn(x)
        times[k] = clock() - start
    return float(np.median(times) * 1e6)


def child_obstacles(n: int, queries: int, seed: int) -> None:
    """Print one size's figures as JSON, one line per finished stage (the last line has them all)."""
    from stratgraph_cli.files import read_yaml
    from stratgraph_cli.world import load_robot
    from stratgraph_cli.world.scene import load_scene

    def report(**figures) -> None:
        row.update(figures, rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
        print(json.dumps(row), flush=True)

    row: dict = {"n": n}
    robot = load_robot("panda")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"obstacles_{n}.yaml"
        path.write_text(scene_text(n, seed))
        start = time.perf_counter()
        read_yaml(path)
        report(yaml=time.perf_counter() - start)
        start = time.perf_counter()
        scene = load_scene(path, robot)
        report(load=time.perf_counter() - start)
        start = time.perf_counter()
        scene.collision_world()
        report(build=time.perf_counter() - start)
    rng = np.random.default_rng(seed)
    configs = [robot.random_configuration(rng) for _ in range(queries)]
    report(query=median_us(scene.in_collision, configs),
           colliding=float(np.mean([scene.in_collision(q) for q in configs])))
    report(naming=median_us(scene.collisions, configs[:20]))


def child_pour(seed: int) -> list[dict]:
    """Per-check cost of ``Scene.in_collision`` near the start of the shipped pour-in scenes."""
    from stratgraph_cli import resources
    from stratgraph_cli.world.scene import load_scene

    out = []
    for name in POUR_SCENES:
        scene = load_scene(resources.scenes_dir() / name)
        robot, rng = scene.robot, np.random.default_rng(seed)
        configs = [robot.clip(scene.start + np.where(np.isin(np.arange(robot.nq), robot.free_indices),
                                                     rng.normal(0.0, 0.3, robot.nq), 0.0)) for _ in range(2000)]
        for q in configs[:50]:  # warm the caches
            scene.in_collision(q)
        out.append({"scene": name, "robot": robot.name, "obstacles": len(scene.obstacles),
                    "query": median_us(scene.in_collision, configs),
                    "colliding": float(np.mean([scene.in_collision(q) for q in configs]))})
    return out


def run_child(arguments: list[str], timeout: float, memory_gib: float) -> tuple[dict | list | None, str]:
    """The last JSON line a child printed (None if none) and why it stopped early ('' if it did not)."""
    limit = int(memory_gib * 2 ** 30)

    def cap_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    try:
        done = subprocess.run([sys.executable, __file__, *arguments], capture_output=True, text=True,
                              timeout=timeout, preexec_fn=cap_memory)
        out, why = done.stdout, ""
        if done.returncode != 0:
            why = "failed: " + (done.stderr.strip().splitlines() or ["no output"])[-1][:80]
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        why = f"not finished in {timeout:g} s"
    lines = out.strip().splitlines()
    return (json.loads(lines[-1]) if lines else None), why


def _cell(row: dict, key: str, form: str) -> str:
    return format(row[key], form) if key in row else "—"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="0,10,100,500,1000,2000,5000,10000", help="obstacle counts, comma-separated")
    parser.add_argument("--queries", type=int, default=1000, help="in_collision queries per size")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=300.0, help="s per size")
    parser.add_argument("--memory-gib", type=float, default=8.0, help="address-space limit of each child")
    parser.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child == "pour":
        print(json.dumps(child_pour(args.seed)))
        return
    if args.child is not None:
        child_obstacles(int(args.child), args.queries, args.seed)
        return
    print("| obstacles | load, s | of it YAML, s | build, s | query, µs | colliding | naming, µs | max RSS, MiB | |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in (int(s) for s in args.sizes.split(",")):
        row, why = run_child(["--child", str(n), "--queries", str(args.queries), "--seed", str(args.seed)],
                             args.timeout, args.memory_gib)
        row = row or {}
        print(f"| {n:,} | {_cell(row, 'load', '.3f')} | {_cell(row, 'yaml', '.3f')} | {_cell(row, 'build', '.3f')} "
              f"| {_cell(row, 'query', '.1f')} "
              f"| {_cell(row, 'colliding', '.0%')} | {_cell(row, 'naming', '.1f')} | {_cell(row, 'rss', '.0f')} "
              f"| {why} |", flush=True)
    print()
    print("| pour-in scene | robot | obstacles | per check, µs | colliding |")
    print("|---|---|---|---|---|")
    rows, why = run_child(["--child", "pour", "--seed", str(args.seed)], args.timeout, args.memory_gib)
    for row in rows or []:
        print(f"| {row['scene']} | {row['robot']} | {row['obstacles']} | {row['query']:.1f} | {row['colliding']:.0%} |")
    if why:
        print(f"| pour-in: {why} | | | | |")


if __name__ == "__main__":
    main()
