"""Benchmark of the strategy language front end: parse + check + lower of a large strategy.

Generates a strategy of N nodes and about 2N arcs (a chain with a parallel shortcut
per step, every arc with an interval and a domain constraint), then times parsing,
checking (resolution, graph checks, temporal consistency), expansion + lowering, and
formatting, and ``stratgraph check`` on the shipped library.

    python benchmarks/lang_compile.py [--nodes 1000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from stratgraph_cli.lang import compiler as compiler_module
from stratgraph_cli.lang.compiler import Compiler
from stratgraph_cli.lang.formatter import format_source
from stratgraph_cli.lang.parser import lark_parser, parse_source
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
    args = parser.parse_args()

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
