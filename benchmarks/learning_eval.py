"""Evaluation of learning: leave-one-out over six scripted tasks, acceptance and rejection.

Usage: ``python benchmarks/learning_eval.py [--seeds heldout|report|tune] [--count 7]
[--tasks pour_in,...] [--sizes 1,2,3,6] [--held-out N] [--segmentation changepoint|threshold]
[--out FILE]``

Generates ``count`` demonstrations of every task of the scripted demonstrator
(``examples/demos/demonstrator.py``) with demonstrator seeds from the *tuning* range
(100 + 10·t + k: used while choosing the learner's rules, margins and segmentation
penalty), the earlier *reporting* range (10 000 + 100·t + k: reported once, then looked
at, so tuning data now) or the *held-out* range (50 000 + 1000·t + k: run once with the
current learner, never tuned on), then runs :func:`stratgraph_cli.learning.evaluate.evaluate`
(learn from the others, the verifier must accept the held-out demonstration and reject
one of every other task) and prints the Markdown tables, with 95 % Wilson intervals, and
every wrong verdict. ``--out`` also writes them.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import tempfile
import time
from pathlib import Path

from stratgraph_cli.files import write_atomic
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.kb import load_knowledge_base
from stratgraph_cli.learning.evaluate import confusions, evaluate, table
from stratgraph_cli.learning.learner import LearnOptions
from stratgraph_cli.learning.segment import SegmentationParams

ROOT = Path(__file__).resolve().parents[1]


def _task_demos():
    """examples/demos/task_demos.py (the scripted demonstrator) as a module."""
    spec = importlib.util.spec_from_file_location("task_demos", ROOT / "examples" / "demos" / "task_demos.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


DEMOS = _task_demos()
TASKS, make_set = DEMOS.TASKS, DEMOS.make_set
#: Demonstrator seeds: ``tune`` while choosing the learner's rules and margins; ``report``
#: reported once, then looked at (its wipe confusions led to the free-motion rules), so it
#: is a tuning range now; ``heldout`` never looked at before its one reported run.
SEEDS = {"tune": lambda t, k: 100 + 10 * t + k, "report": lambda t, k: 10_000 + 100 * t + k,
         "heldout": lambda t, k: 50_000 + 1000 * t + k}
SEED_TEXT = {"tune": "100 + 10·task + k", "report": "10 000 + 100·task + k", "heldout": "50 000 + 1000·task + k"}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", choices=sorted(SEEDS), default="heldout")
    parser.add_argument("--count", type=int, default=7)
    parser.add_argument("--tasks", default=",".join(TASKS))
    parser.add_argument("--sizes", default="1,2,3,6")
    parser.add_argument("--segmentation", default="changepoint")
    parser.add_argument("--held-out", type=int, help="only the first N held-out demonstrations per task")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    if args.seeds == "tune" and args.count > 10:
        parser.error("--seeds tune has 10 seeds per task (100 + 10·task + k)")
    kb = load_knowledge_base()
    tasks = args.tasks.split(",")
    sizes = tuple(int(s) for s in args.sizes.split(","))
    options = LearnOptions(segmentation=SegmentationParams(method=args.segmentation))
    start, cpu = time.perf_counter(), time.process_time()
    with tempfile.TemporaryDirectory() as tmp:
        demos = {}
        for t, task in enumerate(tasks):
            seeds = [SEEDS[args.seeds](TASKS.index(task), k) for k in range(args.count)]
            demos[task] = [read_recording(p) for p in make_set(task, seeds, Path(tmp), kb)]
        verdicts = evaluate(demos, kb, options, sizes, args.held_out, progress=lambda what: print(what, file=sys.stderr, flush=True))
    seeds_text = SEED_TEXT[args.seeds]
    held = f"held out: the first {args.held_out} per task; " if args.held_out else ""
    lines = [f"Seeds: {args.seeds} ({seeds_text}, k = 0..{args.count - 1}); {held}segmentation {args.segmentation}; "
             f"{len(verdicts)} verdicts in {time.perf_counter() - start:.0f} s wall, "
             f"{time.process_time() - cpu:.0f} s CPU.", "", *table(verdicts)]
    for size in sorted(sizes, reverse=True):
        lines += ["", f"Wrong verdicts with {size} training demonstration{'s' if size > 1 else ''}:", ""]
        lines += [f"- {c}" for c in confusions(verdicts, size)] or ["- none"]
    print("\n".join(lines))
    if args.out:
        write_atomic(args.out, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
