"""Start-up latency of the ``stratgraph`` command: whole processes, median of N runs.

    python benchmarks/startup.py [--runs 10] [--markdown docs/bench/startup.md]

Times, as a user sees them (a fresh process each run, the installed console script):
``stratgraph --help``, ``stratgraph check`` of the bundled pour-in, and ``stratgraph
tcsp`` of the 3-variable example of the temporal docs. Goals ([install] issue):
--help <= 0.25 s, check <= 0.5 s, tcsp <= 0.5 s. Before the timed runs each command
runs once untimed, so compiled-code caches are warm; ``--cold`` instead points
NUMBA_CACHE_DIR and XDG_CACHE_HOME at a new empty folder for every run, the first
call on a fresh machine. Either way Python's bytecode cache is warm, as after ``pip
install`` (which compiles the package): a machine that sets PYTHONDONTWRITEBYTECODE
would otherwise compile every module from source in every run, so the processes write
their bytecode under a temporary PYTHONPYCACHEPREFIX (never into the source tree) in
an untimed first run. Beside the wall times (the goal) it reports each process's CPU
time (user + system, median), which other load on a shared machine inflates far less.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from stratgraph_cli.resources import strategies_dir

EXAMPLE_TCSP = {
    "variables": ["s", "a", "t"],
    "constraints": [
        {"disjuncts": [{"var": "s", "lo": 0, "hi": 0}]},
        {"disjuncts": [{"from": "s", "to": "a", "lo": 1, "hi": 2}]},
        {"disjuncts": [{"from": "a", "to": "t", "lo": 1, "hi": 3}, {"from": "a", "to": "t", "lo": 5, "hi": 6}]},
        {"disjuncts": [{"from": "s", "to": "t", "lo": None, "hi": 4.5}]},
    ],
}
GOALS_S = {"--help": 0.25, "check pour_in.sg": 0.5, "tcsp example.json": 0.5}


def stratgraph_executable() -> str:
    """The console script next to this interpreter, else the one on PATH."""
    here = Path(sys.executable).with_name("stratgraph")
    found = str(here) if here.exists() else shutil.which("stratgraph")
    if found is None:
        raise SystemExit("stratgraph is not installed in this environment")
    return found


def time_command(argv: list[str], runs: int, cold: bool, cwd: Path, bytecode: Path) -> tuple[list[float], list[float]]:
    """(wall seconds, CPU seconds) of ``runs`` fresh processes of ``argv`` (exit codes 0 or 1 accepted).

    ``bytecode`` is the folder the processes keep their compiled modules in.
    """
    times, cpu = [], []
    base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env = {**base, "PYTHONPYCACHEPREFIX": str(bytecode)}
    subprocess.run(argv, cwd=cwd, env=env, capture_output=True, check=False)  # bytecode (and, warm, caches)
    for _ in range(runs):
        if cold:
            cache = tempfile.mkdtemp(prefix="stratgraph-cold-")
            env = {**base, "PYTHONPYCACHEPREFIX": str(bytecode), "XDG_CACHE_HOME": cache,
                   "NUMBA_CACHE_DIR": str(Path(cache) / "numba")}
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, check=False)
        times.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        if done.returncode not in (0, 1):
            raise SystemExit(f"{' '.join(argv)} exited {done.returncode}: {done.stderr.decode()[-400:]}")
        if cold:
            shutil.rmtree(cache, ignore_errors=True)
    return times, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--cold", action="store_true", help="empty compiled-code caches for every run")
    parser.add_argument("--markdown", type=Path, help="also write the table to this file")
    args = parser.parse_args()
    exe = stratgraph_executable()
    work = Path(tempfile.mkdtemp(prefix="stratgraph-startup-"))
    (work / "example.json").write_text(json.dumps(EXAMPLE_TCSP))
    commands = {
        "--help": [exe, "--help"],
        "check pour_in.sg": [exe, "check", str(strategies_dir() / "pour_in.sg")],
        "tcsp example.json": [exe, "tcsp", "example.json"],
    }
    rows = []
    for label, argv in commands.items():
        times, cpu = time_command(argv, args.runs, args.cold, work, work / "bytecode")
        median = statistics.median(times)
        goal = GOALS_S[label]
        rows.append(f"| `stratgraph {label}` | {median:.3f} | {min(times):.3f} | {max(times):.3f} | "
                    f"{statistics.median(cpu):.3f} | {goal} | {'✓' if median <= goal else '✗ missed'} |")
        print(rows[-1], file=sys.stderr)
    shutil.rmtree(work, ignore_errors=True)
    kind = "cold (empty caches every run)" if args.cold else "warm"
    table = "\n".join([
        f"{kind}; {args.runs} runs each; Python {platform.python_version()}, {platform.machine()}, "
        f"{os.cpu_count()} cores",
        "",
        "| command | median, s | min, s | max, s | CPU median, s | goal, s | |",
        "|---|---|---|---|---|---|---|",
        *rows,
    ])
    print(table)
    if args.markdown:
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text(table + "\n")


if __name__ == "__main__":
    main()
