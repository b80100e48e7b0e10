"""Benchmark: the disjunctive temporal solver against z3, plus AC-3 / IntervalUnion micro-timings.

Random problems from the Stergiou–Koubarakis generator ⟨k, N, M = R·N, L⟩ (default
⟨2, 35, R·35, 100⟩ for R = 5…8, 50 instances per point). Both solvers decide every
instance; times are wall-clock and CPU per instance: ours is ``solve(problem,
domains=False, minimise_core=False)`` (decision only, like z3), z3's includes building
its formula. One solve before the timed ones loads (the first time on a machine:
compiles) the search's machine code; its time is printed separately.

    python benchmarks/temporal_vs_z3.py [--n 35] [--ratios 5 6 7 8] [--instances 50]
                                        [--seed 0] [--timeout 60] [--micro-only] [--sparse]

``--sparse`` runs our search on the sparse STP (the engine used for problems too large
for shortest-path matrices) instead of the dense one chosen at this size.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import timeit

import numpy as np

from stratgraph_cli.temporal import IntervalUnion, TemporalProblem, initial_restrictions, remove_inconsistent_values, revise
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis
from stratgraph_cli.temporal.solver import solve
from stratgraph_cli.temporal.z3_oracle import z3_consistent


def micro() -> None:
    """Per-call times of the planner's inner-loop operations (µs)."""
    x = IntervalUnion.interval(0.0, 5.0)
    y = IntervalUnion.interval(1.0, 7.0)
    u = IntervalUnion.interval(1.0, 2.0)
    two = IntervalUnion([(0.0, 1.0), (2.0, 3.0)])
    problem = TemporalProblem.build(
        ["s", "a", "b", "t"],
        [[("s", 0, 0)], [("s", "a", 0, 5)], [("a", "b", 0.5, 3)], [("b", "t", 0, 5)], [("a", "t", 1, 20)]],
        start="s", target="t")
    restrictions = initial_restrictions(problem)
    cases = {
        "IntervalUnion ∩ (1 interval each)": lambda: x.intersection(y),
        "IntervalUnion ∩ (2 intervals each)": lambda: two.intersection(two.shift(0.5)),
        "IntervalUnion ∪ (1 interval each)": lambda: x.union(y),
        "IntervalUnion Minkowski sum (1 interval)": lambda: x.minkowski_sum(1.0, 2.0),
        "membership (2 intervals)": lambda: 2.5 in two,
        "AC-3 revision of one arc, single intervals": lambda: revise(x, y, u),
        "Fig. 7/8 update + AC-3 (4 variables, 4 arcs)": lambda: remove_inconsistent_values(problem, restrictions, 2, 3.0, False),
    }
    print("micro-benchmarks (median of 5 × 20000 calls)")
    for name, fn in cases.items():
        runs = timeit.repeat(fn, number=20000, repeat=5)
        print(f"  {name:48s} {statistics.median(runs) / 20000 * 1e6:8.2f} µs")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=35, help="variables N")
    ap.add_argument("--k", type=int, default=2, help="disjuncts per constraint")
    ap.add_argument("--bound", type=int, default=100, help="L: bounds uniform in [-L, L]")
    ap.add_argument("--ratios", type=float, nargs="+", default=[5, 6, 7, 8], help="R = M/N values")
    ap.add_argument("--instances", type=int, default=50, help="instances per ratio")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=60.0, help="per-instance timeout of each solver (s)")
    ap.add_argument("--micro-only", action="store_true", help="only the micro-benchmarks")
    ap.add_argument("--sparse", action="store_true", help="our search on the sparse STP (potentials)")
    args = ap.parse_args(argv)
    micro()
    if args.micro_only:
        return 0
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    solve(stergiou_koubarakis(np.random.default_rng(args.seed + 1), 5, 10), domains=False,
          sparse=True if args.sparse else None)
    print(f"\nfirst solve (loads or compiles the compiled search): {time.perf_counter() - t0:.2f} s")
    print(f"\n⟨k={args.k}, N={args.n}, M=R·N, L={args.bound}⟩, {args.instances} instances per R, seed {args.seed}")
    print("seconds per instance; ratio = ours / z3 of the medians (wall clock, and CPU time)")
    print(f"{'R':>4} {'sat%':>5} {'ours med':>9} {'ours max':>9} {'z3 med':>8} {'z3 max':>8} {'med ratio':>9} "
          f"{'cpu ratio':>9} {'agree%':>7}")
    all_agree = True
    for ratio in args.ratios:
        ours, theirs, ours_cpu, theirs_cpu, agree, sat = [], [], [], [], 0, 0
        for i in range(args.instances):
            problem = stergiou_koubarakis(rng, args.n, int(round(ratio * args.n)), args.k, args.bound)
            t0, c0 = time.perf_counter(), time.process_time()
            result = solve(problem, timeout=args.timeout, domains=False, minimise_core=False,
                           sparse=True if args.sparse else None)
            ours.append(time.perf_counter() - t0)
            ours_cpu.append(time.process_time() - c0)
            t0, c0 = time.perf_counter(), time.process_time()
            reference = z3_consistent(problem, timeout=args.timeout)
            theirs.append(time.perf_counter() - t0)
            theirs_cpu.append(time.process_time() - c0)
            agree += result.consistent == reference and reference is not None
            sat += reference is True
            print(f"\r  R={ratio:g} {i + 1}/{args.instances}", end="", file=sys.stderr, flush=True)
        print("\r" + " " * 40 + "\r", end="", file=sys.stderr, flush=True)
        om, zm = statistics.median(ours), statistics.median(theirs)
        cpu_ratio = statistics.median(ours_cpu) / statistics.median(theirs_cpu)
        pct = 100.0 * agree / args.instances
        all_agree &= agree == args.instances
        print(f"{ratio:4g} {100.0 * sat / args.instances:5.0f} {om:9.4f} {max(ours):9.4f} {zm:8.4f} {max(theirs):8.4f} "
              f"{om / zm:9.2f} {cpu_ratio:9.2f} {pct:7.1f}")
    return 0 if all_agree else 1


if __name__ == "__main__":
    sys.exit(main())
