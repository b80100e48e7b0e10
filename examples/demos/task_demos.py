"""Generate seeded demonstrations of the tasks of the scripted demonstrator as MCAP.

Usage: ``python examples/demos/task_demos.py --task pour_out --count 7 --seed 1000 --out DIR``
writes ``<task>_<k>.mcap`` for k = 1..count, demonstration k drawn from seed + k
(encodings rotate through ROS 2 CDR, Foxglove protobuf and JSON, per-topic and /tf).

The demonstrator and its six tasks (``demonstrator.py``) are scripted
with their own waypoints in the bundled kitchen scene, not generated from a ``.sg``
file. The bundled ``pour_in_*.mcap`` and ``place_1.mcap`` are still made by
``make_demos.py`` (the evaluation, ``benchmarks/learning_eval.py``, uses this one).
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

import numpy as np

from stratgraph_cli.kb import load_knowledge_base


def _demonstrator():
    """examples/demos/demonstrator.py as a module (it is a script's sibling, not a package)."""
    spec = importlib.util.spec_from_file_location("demonstrator", Path(__file__).resolve().parent / "demonstrator.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while it loads
    spec.loader.exec_module(module)
    return module


_DEMONSTRATOR = _demonstrator()
TASKS, script, simulate, write = _DEMONSTRATOR.TASKS, _DEMONSTRATOR.script, _DEMONSTRATOR.simulate, _DEMONSTRATOR.write
EXTRA_TASKS = _DEMONSTRATOR.EXTRA_TASKS  # not among the evaluation's six: powerful_pour (row B-learned)

ENCODINGS = (("ros2", "topics"), ("protobuf", "topics"), ("ros2", "tf"), ("json", "tf"))


def demonstration(task: str, seed: int, kb, tempo: float = 1.0) -> dict:
    """Sampled data of one demonstration of ``task`` drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    return simulate(script(task, rng, kb, tempo), rng, kb)


def make_set(task: str, seeds, out: Path, kb) -> list[Path]:
    """``<task>_<k>.mcap`` in ``out`` for each seed (encodings rotate), their paths."""
    paths = []
    for k, seed in enumerate(seeds, start=1):
        encoding, style = ENCODINGS[k % len(ENCODINGS)]
        path = out / f"{task}_{k}.mcap"
        write(path, demonstration(task, int(seed), kb), encoding, style)
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--task", choices=TASKS + EXTRA_TASKS, required=True)
    parser.add_argument("--count", type=int, default=7)
    args = parser.parse_args(argv)
    kb = load_knowledge_base()
    args.out.mkdir(parents=True, exist_ok=True)
    for path in make_set(args.task, range(args.seed + 1, args.seed + 1 + args.count), args.out, kb):
        print(path)


if __name__ == "__main__":
    main()
