"""Benchmark of the strategy language front end: parse + check + lower of a large strategy.

Generates a strategy of N nodes and about 2N arcs (a chain with a parallel shortcut
per step, every arc with an interval and a domain constraint), then times parsing,
checking (resolution, graph checks, temporal consistency), expansion + lowering, and
formatting, and ``stratgraph check`` on the shipped library.

``--chain 2000,5000,10000,50000`` instead times a plain chain of that many arcs
(``n0 -> n1 -> ...``, each ``[0 ms, 100 ms]``; the hostile-input issue's growth case)
phase by phase, in CPU seconds of this process (so other load on the machine counts
less), and ``stratgraph check`` of it as a whole process (wall and CPU of the child,
start-up included), to show each phase grows linearly. The goal is ``check`` of 50,000
arcs within 5 s.

    python benchmarks/lang_compile.py [--nodes 1000] [--repeat 3]
    python benchmarks/lang_compile.py --chain 2000,5000,10000,50000
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from stratgraph_cli.lang import compiler as compiler_module
from stratgraph_cli.lang.compiler import Compiler
from stratgraph_cli.lang.formatter import format_source
from stratgraph_cli.lang.parser import parse_source
from stratgraph_cli.lang.recovery import lark_parser
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.resources import strategies_dir


def generate(nodes: int) -> str:
    """A strategy with ``nodes`` nodes and 2·(nodes − 1) − 1 arcs."""
    names = ["s"] + [f"n{i}" for i in range(1, nodes - 1)] + ["t"]
    lines = ['use Cup, Bottle from "objects"', "", "strategy Big(bottle: Bottle, cup: Cup) {", "    start s",
             "    target t"]
    lines += [f"    node {n}" for n in names[1:-1]]
    region = "bottle.opening.r in Sphere(r0 = 0 mm, r1 = 300 mm) at cup.opening"
    for a, b in zip(names, names[1:]):
        lines.append(f"    {a} -> {b} [0 ms, 500 ms] {{ {region} }}")
    for a, c in zip(names, names[2:]):
        lines.append(f"    {a} -> {c} [0 ms, 1 s] | [2 s, 3 s] {{ bottle.q in Cone(a0 = 0 deg, a1 = 30 deg, h = 1) at world }}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def chain(arcs: int) -> str:
    """One strategy: a chain of ``arcs`` arcs, each with an interval, its nodes declared on one line."""
    lines = ["strategy Chain() {", "    start n0", f"    target n{arcs}",
             "    node " + ", ".join(f"n{i}" for i in range(1, arcs))]
    lines += [f"    n{i} -> n{i + 1} [0 ms, 100 ms]" for i in range(arcs)]
    return "\n".join(lines + ["}"]) + "\n"


def cpu_timed(fn) -> tuple[float, object]:
    """CPU seconds of this process for one call of ``fn``, and its result."""
    start = time.process_time()
    result = fn()
    return time.process_time() - start, result


def chain_report(sizes: list[int]) -> None:
    """Each phase of checking a chain, per size, and the whole ``stratgraph check`` process."""
    from stratgraph_cli.collector import collector_paused
    from stratgraph_cli.temporal.solver import check_tdcsp

    kb = compiler_module._shipped_kb()
    parse_source("strategy A() { start s target t s -> t }", "warm.sg")
    print("| arcs | parse | + resolve and checks | expand + lower | temporal check | check (process, wall) "
          "| check (process, CPU) |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for arcs in sizes:
        text = chain(arcs)
        with collector_paused():
            parse_s, _ = cpu_timed(lambda: parse_source(text, "chain.sg"))
            compile_s, result = cpu_timed(lambda: Compiler(kb, check_time=False).compile_source(text, "chain.sg"))
            assert result.ok, result.diagnostics[:3]
            lower_s, tdcsp = cpu_timed(lambda: lower(expand(result.strategies["Chain"], result.available)))
            temporal_s, solution = cpu_timed(lambda: check_tdcsp(tdcsp, timeout=60.0, domains=False))
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "chain.sg"
            path.write_text(text, encoding="utf-8")
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "stratgraph_cli", "check", str(path)], capture_output=True)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
        assert done.returncode == 0 and solution.status == "consistent", done.stderr[-500:]
        print(f"| {arcs} | {parse_s:.2f} s | {compile_s:.2f} s | {lower_s:.2f} s | {temporal_s:.2f} s "
              f"| {wall:.2f} s | {cpu:.2f} s |")


def timed(fn, repeat: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nodes", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--chain", type=str, default=None, help="comma-separated arc counts of chains to time")
    args = parser.parse_args()
    if args.chain:
        chain_report([int(n) for n in args.chain.split(",")])
        return

    build, _ = timed(lambda: (lark_parser.cache_clear(), lark_parser()), 1)
    text = generate(args.nodes)
    arcs = text.count("->")
    kb = compiler_module._shipped_kb()
    print(f"strategy: {args.nodes} nodes, {arcs} arcs, {len(text) / 1e3:.0f} kB of text")
    print(f"grammar load (once per process): {build * 1e3:8.1f} ms")
    parse_s, _ = timed(lambda: parse_source(text, "big.sg"), args.repeat)
    print(f"parse:                           {parse_s * 1e3:8.1f} ms")
    compile_s, result = timed(lambda: Compiler(kb, check_time=False).compile_source(text, "big.sg"), args.repeat)
    assert result.ok, result.diagnostics[:3]
    print(f"parse + check:                   {compile_s * 1e3:8.1f} ms")
    graph = result.strategies["Big"]
    lower_s, tdcsp = timed(lambda: lower(expand(graph, result.available)), args.repeat)
    print(f"expand + lower:                  {lower_s * 1e3:8.1f} ms   ({len(tdcsp.arcs)} TDCSP arcs)")
    print(f"parse + check + lower:           {(compile_s + lower_s) * 1e3:8.1f} ms")
    full_s, full = timed(lambda: Compiler(kb).compile_source(text, "big.sg"), args.repeat)
    print(f"... with temporal consistency:   {full_s * 1e3:8.1f} ms   ({len(full.diagnostics)} diagnostics)")
    fmt_s, _ = timed(lambda: format_source(text, "big.sg"), args.repeat)
    print(f"format:                          {fmt_s * 1e3:8.1f} ms")
    library = sorted(Path(strategies_dir()).glob("*.sg"))

    def check_library():
        c = Compiler(kb)
        return [d for p in library for d in c.compile_file(p).diagnostics]

    lib_s, diags = timed(check_library, args.repeat)
    print(f"check library/strategies ({len(library)} files): {lib_s * 1e3:8.1f} ms   ({len(diags)} diagnostics)")


if __name__ == "__main__":
    main()
