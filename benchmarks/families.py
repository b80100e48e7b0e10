"""TDCSP-RRT against OMPL (projected and atlas) on generated problem families (#15).

    python benchmarks/families.py generate --family all --count 10 --seed 0 --out DIR
    python benchmarks/families.py tune --count 10 --seed 0 --timeout 5 --ranges auto 0.1 0.3 1.0
    python benchmarks/families.py run --count 200 --seed 1000 --timeout 10 \\
        --ranges-from docs/bench/families_tuning.json --results docs/bench/families_runs.jsonl
    python benchmarks/families.py run --count 200 --seed 5000 --planners tdcsp-rrt --results R.jsonl
    python benchmarks/families.py report --results docs/bench/families_runs.jsonl \\
        --json docs/bench/families.json --plot docs/bench/families.png

Problems come from :mod:`stratgraph_cli.bench.generate` (family ``all``: problem k is
family k mod 5, seed ``seed + k``). ``tune`` runs both OMPL variants with every
candidate RRTConnect range on the tuning seeds and writes, per variant, the range with
the most successes (then the lowest median time) to ``--out`` (JSON); ``run`` then
plans every problem with TDCSP-RRT and both OMPL variants at those fixed ranges, one
after the other in this process (the order rotates from problem to problem), and
appends each run to ``--results`` (JSON Lines; a rerun skips the runs it holds:
resume). TDCSP-RRT runs through the bench (:func:`stratgraph_cli.bench.runs.run_job`),
so its success is the judge's verdict on the written trajectory; OMPL's success is its
own exact solution (its paths are not time-parameterised). Every failure is classified
(:func:`failure_class`) and printed. ``report`` prints the per-family table (success,
median wall and CPU time of the successes, ratio to the best OMPL variant, failure
classes) and writes it as JSON and a plot.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time as wallclock
from collections import Counter, defaultdict
from pathlib import Path

from stratgraph_cli.bench.families import FAMILIES
from stratgraph_cli.bench.generate import generate_problem
from stratgraph_cli.bench.generated import load_problem
from stratgraph_cli.files import write_atomic

OURS = "tdcsp-rrt"
VARIANTS = ("projected", "atlas")
#: Each OMPL variant's runs with its solved paths held to TDCSP-RRT's own check at the
#: judge's resolution (a path with a fault there fails; the check's CPU time is added).
CHECKED = tuple(f"{v}+check" for v in VARIANTS)
_TEXT_CLASSES = (  # the planner's reason text -> class, for planners that give no failure kind
    ("violates the constraints of the arcs leaving", "no-start-projection"),
    ("no collision-free configuration satisfying", "no-goal-projection"),
    ("no collision-free goal configuration", "no-goal-projection"),
    ("temporally inconsistent", "time-window-infeasible"),
    ("time window", "time-window-infeasible"),
    ("judge:", "path-refuted"),
    ("verification:", "path-refuted"),
    ("faulty samples", "path-refuted"),
    ("OMPL: Timeout", "connect-timeout"),
    ("OMPL: Approximate solution", "connect-timeout"),
)


def problem_of(k: int, family: str, seed: int, out: Path):
    """Problem k of a sequence (family ``all`` cycles the families), generated once into ``out``."""
    name = FAMILIES[k % len(FAMILIES)] if family == "all" else family
    folder = out / f"{name}-{seed + k}"
    if (folder / "problem.json").is_file():
        return load_problem(folder)
    return generate_problem(name, seed + k, out)


def failure_class(run: dict) -> str | None:
    """The class of a failed run: the planner's own failure kind when it gives one, else
    read from its reason; ``unclassified`` when neither says."""
    if run["success"]:
        return None
    if run["solved"] and run["time"] > run["timeout"]:
        return "past-time-limit"  # a path, returned after the limit
    if run["solved"]:
        return "path-refuted"  # solved, refuted by the judge
    if run.get("failure"):
        return run["failure"]
    for text, kind in _TEXT_CLASSES:
        if text in run["reason"]:
            return kind
    return "unclassified"


def run_one(problem, planner: str, timeout: float, rrt_range: float | None) -> dict:
    """One run of ``planner`` (tdcsp-rrt, projected, atlas) on a generated problem."""
    from stratgraph_cli.bench.runs import load_task, run_job
    from stratgraph_cli.planning.protocol import Job

    job = Job(f"{problem.family}-{problem.seed}", OURS if planner == OURS else "ompl", problem.seed, timeout,
              str(problem.strategy_file), problem.name, problem.robot, str(problem.scene_file))
    if planner == OURS:
        result = run_job(job)
        success = bool(result.solved and result.verified is True)
    else:
        from stratgraph_cli.peers.ompl import run_variant

        result = run_variant(job, load_task(job.strategy_file, job.strategy_name, job.robot, job.scene),
                             planner, rrt_range)
        success = bool(result.solved)
    success = success and result.time <= timeout  # OMPL's solve may return past its time limit
    run = {"problem": job.experiment, "family": problem.family, "robot": problem.robot, "seed": problem.seed,
           "planner": planner, "range": rrt_range, "timeout": timeout, "success": success, "solved": bool(result.solved),
           "time": result.time, "cpu": result.cpu_time, "reason": result.reason, "status": result.status,
           "failure": getattr(result, "failure", None), "check_fault": getattr(result, "check_fault", None),
           "check_cpu": getattr(result, "check_cpu", None)}
    run["class"] = failure_class(run)
    return run


def read_runs(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def sweep(problems: int, family: str, seed: int, out: Path, timeout: float, settings: list[tuple[str, float | None]],
          results: Path) -> list[dict]:
    """Every (planner, range) of ``settings`` on every problem, rotating the order per
    problem; runs already in ``results`` are skipped; each new run is appended at once."""
    runs = read_runs(results)
    done = {(r["problem"], r["planner"], r["range"]) for r in runs}
    for k in range(problems):
        problem = problem_of(k, family, seed, out)
        name = f"{problem.family}-{problem.seed}"
        shift = k % len(settings)
        for planner, rrt_range in settings[shift:] + settings[:shift]:
            if (name, planner, rrt_range) in done:
                continue
            run = run_one(problem, planner, timeout, rrt_range)
            runs.append(run)
            with results.open("a") as handle:
                handle.write(json.dumps(run) + "\n")
            verdict = "ok" if run["success"] else f"FAILED [{run['class']}] {run['reason'][:140]}"
            print(f"[{k + 1}/{problems}] {name} ({problem.robot}) {planner}"
                  f"{'' if rrt_range is None or planner == OURS else f' range {rrt_range:g}'}: "
                  f"{run['time']:.2f} s {verdict}", flush=True)
    return runs


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _paired_ratio(runs: list[dict], family: str, peer: str | None, key: str = "cpu") -> float | None:
    """Median of TDCSP-RRT's times (``key``: cpu or time, the wall time) over the median
    of ``peer``'s, both on the problems of ``family`` that both solved."""
    times = defaultdict(dict)
    for r in runs:
        if r["success"] and family in (r["family"], "all") and r[key] is not None:
            times[r["problem"]][r["planner"]] = r[key]
    both = [t for t in times.values() if OURS in t and peer in t]
    if not both:
        return None
    return statistics.median(t[OURS] for t in both) / statistics.median(t[peer] for t in both)


def _unsolved(runs: list[dict], family: str) -> int:
    """Problems of ``family`` that no planner solved."""
    solved = defaultdict(bool)
    for r in runs:
        if family in (r["family"], "all"):
            solved[r["problem"]] |= r["success"]
    return sum(1 for v in solved.values() if not v)


def checked_runs(runs: list[dict]) -> list[dict]:
    """The OMPL runs whose paths were held to the same check, as runs of ``CHECKED``."""
    out = []
    for r in runs:
        if r["planner"] in VARIANTS and "check_fault" in r and (r["check_fault"] is not None or not r["success"]):
            extra = r["check_cpu"] or 0.0
            fault = r["check_fault"] or ""
            out.append({**r, "planner": f"{r['planner']}+check", "success": r["success"] and not fault,
                        "cpu": None if r["cpu"] is None else r["cpu"] + extra, "time": r["time"] + extra,
                        "reason": r["reason"] or fault, "failure": r["failure"] or ("path-refuted" if fault else None)})
    return out


def summarise(runs: list[dict]) -> dict:
    """Per family and planner: runs, successes, median wall/CPU time of the successes,
    failure classes; per family the best OMPL variant (most successes, then lowest
    median CPU time) and the ratio of TDCSP-RRT's median CPU time to its median (the
    machine is shared: CPU time is what each planner spent; the wall ratio is kept too);
    the same for the OMPL variants held to TDCSP-RRT's check (:func:`checked_runs`)."""
    table: dict = {}
    by = defaultdict(list)
    runs = runs + checked_runs(runs)
    for r in runs:
        r["class"] = failure_class(r)
        by[(r["family"], r["planner"])].append(r)
    for family in FAMILIES + ("all",):
        rows = {}
        for planner in (OURS, *VARIANTS, *CHECKED):
            group = [r for (f, p), rs in by.items() if p == planner and family in (f, "all") for r in rs]
            if not group:
                continue
            ok = [r for r in group if r["success"]]
            rows[planner] = {"runs": len(group), "successes": len(ok), "success": 100.0 * len(ok) / len(group),
                             "median": _median([r["time"] for r in ok]),
                             "median_cpu": _median([r["cpu"] for r in ok if r["cpu"] is not None]),
                             "failures": dict(Counter(r["class"] for r in group if not r["success"]))}
        if not rows:
            continue

        def best_of(variants: tuple[str, ...]) -> str | None:
            peers = [p for p in variants if p in rows]
            return min(peers, key=lambda p: (-rows[p]["successes"], rows[p]["median_cpu"] or float("inf")), default=None)

        def ratio(key: str, best: str | None) -> float | None:
            ours, theirs = rows.get(OURS, {}).get(key), rows[best][key] if best else None
            return ours / theirs if ours is not None and theirs else None

        best, checked = best_of(VARIANTS), best_of(CHECKED)
        table[family] = {"planners": rows, "best_ompl": best, "ratio": ratio("median_cpu", best),
                         "ratio_wall": ratio("median", best), "paired_ratio": _paired_ratio(runs, family, best),
                         "unsolved": _unsolved([r for r in runs if r["planner"] not in CHECKED], family),
                         "best_checked": checked, "ratio_checked": ratio("median_cpu", checked),
                         "paired_ratio_checked": _paired_ratio(runs, family, checked)}
    return table


def markdown(table: dict) -> str:
    lines = ["| family | runs | TDCSP-RRT % | median CPU s (wall) | OMPL projected % | median CPU s (wall) | "
             "OMPL atlas % | median CPU s (wall) | best OMPL | ratio CPU (wall) | ratio CPU, both solved | "
             "solved by none | TDCSP-RRT failures |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def cell(row: dict | None, cpu: bool = False) -> tuple[str, str]:
        if row is None:
            return "-", "-"
        median = "-" if row["median_cpu"] is None else f"{row['median_cpu']:.2f}"
        if cpu and row["median"] is not None:
            median += f" ({row['median']:.2f})"
        return f"{row['success']:.0f} ({row['successes']}/{row['runs']})", median

    for family, entry in table.items():
        rows = entry["planners"]
        ours, pj, at = (cell(rows.get(p), True) for p in (OURS, "projected", "atlas"))
        failures = ", ".join(f"{k} {n}" for k, n in sorted(rows.get(OURS, {}).get("failures", {}).items())) or "-"
        ratio = "-" if entry["ratio"] is None else f"{entry['ratio']:.2f}"
        if entry.get("ratio_wall") is not None:
            ratio += f" ({entry['ratio_wall']:.2f})"
        paired = "-" if entry["paired_ratio"] is None else f"{entry['paired_ratio']:.2f}"
        lines.append(f"| {family} | {rows.get(OURS, {}).get('runs', 0)} | {ours[0]} | {ours[1]} | {pj[0]} | {pj[1]} | "
                     f"{at[0]} | {at[1]} | {entry['best_ompl'] or '-'} | {ratio} | {paired} | {entry['unsolved']} | "
                     f"{failures} |")
    checked = [(family, entry) for family, entry in table.items() if entry.get("best_checked")]
    if checked:
        lines += ["", "OMPL's paths held to TDCSP-RRT's check at the judge's resolution (its CPU time added):", "",
                  "| family | OMPL projected+check % | median CPU s | OMPL atlas+check % | median CPU s | best | "
                  "ratio CPU | ratio CPU, both solved |", "|---|---|---|---|---|---|---|---|"]
        for family, entry in checked:
            rows = entry["planners"]
            pj, at = (cell(rows.get(p)) for p in CHECKED)
            ratio = "-" if entry["ratio_checked"] is None else f"{entry['ratio_checked']:.2f}"
            paired = "-" if entry["paired_ratio_checked"] is None else f"{entry['paired_ratio_checked']:.2f}"
            lines.append(f"| {family} | {pj[0]} | {pj[1]} | {at[0]} | {at[1]} | {entry['best_checked']} | {ratio} | "
                         f"{paired} |")
    return "\n".join(lines)


def plot(runs: list[dict], path: Path) -> None:
    """Per family, the success rate and the CPU times of the successes of each planner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    planners = (OURS, *VARIANTS)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    width = 0.27
    for j, planner in enumerate(planners):
        xs = [i + (j - 1) * width for i in range(len(FAMILIES))]
        rates, times = [], []
        for family in FAMILIES:
            group = [r for r in runs if r["family"] == family and r["planner"] == planner]
            rates.append(100.0 * sum(r["success"] for r in group) / len(group) if group else 0.0)
            times.append([r["cpu"] for r in group if r["success"] and r["cpu"] is not None] or [float("nan")])
        top.bar(xs, rates, width, label=planner if planner == OURS else f"OMPL {planner}")
        parts = bottom.boxplot(times, positions=xs, widths=width * 0.9, patch_artist=True, manage_ticks=False)
        for box in parts["boxes"]:
            box.set_facecolor(f"C{j}")
    top.set_ylabel("success, %")
    top.set_ylim(0, 105)
    top.legend(loc="upper center", bbox_to_anchor=(0.5, 1.18), ncol=3, fontsize=8)
    bottom.set_yscale("log")
    bottom.set_ylabel("CPU time of successes, s")
    bottom.set_xticks(range(len(FAMILIES)), FAMILIES)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def _range(text: str) -> float | None:
    return None if text == "auto" else float(text)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("generate", "tune", "run"):
        p = sub.add_parser(name)
        p.add_argument("--family", default="all", choices=(*FAMILIES, "all"))
        p.add_argument("--count", type=int, default=10)
        p.add_argument("--seed", type=int, default=0)
        p.add_argument("--out", type=Path, default=Path("generated"), help="folder of the generated problems")
        p.add_argument("--timeout", type=float, default=10.0)
    sub.choices["tune"].add_argument("--ranges", nargs="+", default=["auto", "0.1", "0.3", "1.0"])
    sub.choices["tune"].add_argument("--results", type=Path, default=Path("families_tuning.jsonl"))
    sub.choices["tune"].add_argument("--chosen", type=Path, default=Path("families_tuning.json"))
    sub.choices["run"].add_argument("--ranges-from", type=Path, help="the tuned ranges (needed with OMPL)")
    sub.choices["run"].add_argument("--planners", nargs="+", choices=(OURS, *VARIANTS), default=[OURS, *VARIANTS],
                                    help="the planners to run (default: all three)")
    sub.choices["run"].add_argument("--results", type=Path, default=Path("families_runs.jsonl"))
    report = sub.add_parser("report")
    report.add_argument("--results", type=Path, required=True)
    report.add_argument("--json", type=Path)
    report.add_argument("--plot", type=Path)
    args = parser.parse_args(argv)
    if args.command == "generate":
        started = wallclock.monotonic()
        for k in range(args.count):
            problem = problem_of(k, args.family, args.seed, args.out)
            print(f"{problem.folder}: {problem.family} on {problem.robot}")
        print(f"{args.count} problems in {wallclock.monotonic() - started:.1f} s")
        return 0
    if args.command == "tune":
        settings = [(v, _range(r)) for v in VARIANTS for r in args.ranges]
        runs = sweep(args.count, args.family, args.seed, args.out, args.timeout, settings, args.results)
        chosen = {}
        for variant in VARIANTS:
            scores = []
            for r in args.ranges:
                group = [x for x in runs if x["planner"] == variant and x["range"] == _range(r)]
                ok = [x["cpu"] for x in group if x["success"]]  # CPU time: the machine is shared
                scores.append((-len(ok), _median(ok) or float("inf"), r))
                print(f"{variant} range {r}: {len(ok)}/{len(group)} solved, median CPU {_median(ok)}")
            chosen[variant] = _range(min(scores)[2])
        write_atomic(args.chosen, json.dumps({"seeds": [args.seed, args.seed + args.count - 1],
                                              "timeout": args.timeout, "ranges": chosen}, indent=1) + "\n")
        print(f"chosen ranges: {chosen} -> {args.chosen}")
        return 0
    if args.command == "run":
        peers = [v for v in VARIANTS if v in args.planners]
        if peers and args.ranges_from is None:
            parser.error("run: --ranges-from is needed for the OMPL variants")
        ranges = json.loads(args.ranges_from.read_text())["ranges"] if peers else {}
        settings = ([(OURS, None)] if OURS in args.planners else []) + [(v, ranges[v]) for v in peers]
        runs = sweep(args.count, args.family, args.seed, args.out, args.timeout, settings, args.results)
        print(markdown(summarise(runs)))
        return 0
    runs = read_runs(args.results)
    table = summarise(runs)
    print(markdown(table))
    if args.json:
        write_atomic(args.json, json.dumps({"table": table, "runs": len(runs)}, indent=1) + "\n")
    if args.plot:
        plot(runs, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
