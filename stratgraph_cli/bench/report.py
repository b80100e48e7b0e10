"""Benchmark results: per-row summaries, the machine, the JSON document, the table.

A row summarises the runs of one experiment and planner: runs, successes (solved and
judged ``consistent`` by the judge process; ``unverified`` and refuted runs are
failures), the success rate (%) with its Wilson 95 % score interval, the median and
quartiles of planning time (s) over the successful runs (a row with no success has
none), and the cold runs apart: the first run of an experiment in a worker process,
with empty caches, against the warm ones after it.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
from dataclasses import dataclass
from importlib import metadata

from rich.table import Table

from stratgraph_cli.bench.experiment import Experiment
from stratgraph_cli.planning.protocol import RunResult

FORMAT = "stratgraph.bench/2"
_PACKAGES = ("stratgraph", "numpy", "scipy", "pin", "coal", "ompl", "matplotlib")
#: z of the two-sided 95 % normal quantile, for the Wilson interval.
Z95 = 1.959963984540054


def wilson(successes: int, runs: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval (%, lower and upper) of a success rate of ``successes`` in ``runs``."""
    if runs <= 0:
        return 0.0, 100.0
    p = successes / runs
    centre = (p + z * z / (2 * runs)) / (1 + z * z / runs)
    half = z * math.sqrt(p * (1 - p) / runs + z * z / (4 * runs * runs)) / (1 + z * z / runs)
    return 100.0 * max(0.0, centre - half), 100.0 * min(1.0, centre + half)


def quartiles(values: list[float]) -> tuple[float, float, float] | None:
    """First quartile, median and third quartile (inclusive method), None for no values."""
    if not values:
        return None
    if len(values) == 1:
        return values[0], values[0], values[0]
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, q2, q3


@dataclass(frozen=True)
class Summary:
    """The runs of one experiment with one planner (times in s)."""

    experiment: str
    planner: str
    runs: int
    successes: int
    verified: int
    median: float | None  #: s, over successful runs
    median_cpu: float | None  #: s of CPU, over successful runs
    failures: tuple[str, ...]  #: distinct reasons of failed runs, most frequent first
    quartiles: tuple[float, float] | None = None  #: s, first and third quartile of successful runs
    unverified: int = 0  #: runs the judge could not evaluate (e.g. a force)
    cold_runs: int = 0  #: runs that were the first of their experiment in their process
    cold_median: float | None = None  #: s, over successful cold runs
    warm_median: float | None = None  #: s, over successful warm runs
    judge_median: float | None = None  #: s, the judge's wall time per judged run

    @property
    def success_rate(self) -> float:
        return 100.0 * self.successes / self.runs if self.runs else 0.0

    @property
    def interval(self) -> tuple[float, float]:
        """Wilson 95 % interval of the success rate (%)."""
        return wilson(self.successes, self.runs)

    def to_dict(self) -> dict:
        low, high = self.interval
        return {"experiment": self.experiment, "planner": self.planner, "runs": self.runs,
                "successes": self.successes, "success_rate": self.success_rate, "wilson95": [low, high],
                "verified": self.verified, "unverified": self.unverified, "median_time": self.median,
                "quartiles_time": None if self.quartiles is None else list(self.quartiles),
                "median_cpu_time": self.median_cpu, "cold_runs": self.cold_runs, "cold_median_time": self.cold_median,
                "warm_median_time": self.warm_median, "judge_median_time": self.judge_median,
                "failure_reasons": list(self.failures)}


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def summarise(results: list[RunResult]) -> list[Summary]:
    """One Summary per (experiment, planner), in the order they first occur; skipped
    runs (a peer on a problem it does not take) are left out."""
    groups: dict[tuple[str, str], list[RunResult]] = {}
    for r in results:
        if r.status != "skipped":
            groups.setdefault((r.experiment, r.planner), []).append(r)
    out = []
    for (experiment, planner), runs in groups.items():
        good = [r for r in runs if r.success]
        times = [r.time for r in good]
        reasons: dict[str, int] = {}
        for r in runs:
            if not r.success:
                reasons[r.reason] = reasons.get(r.reason, 0) + 1
        spread = quartiles(times)
        cold = [r for r in runs if getattr(r, "cold", None)]
        out.append(Summary(
            experiment, planner, len(runs), len(times), sum(1 for r in runs if r.verified), _median(times),
            _median([r.cpu_time for r in good if r.cpu_time is not None]),
            tuple(sorted(reasons, key=lambda k: -reasons[k])),
            None if spread is None else (spread[0], spread[2]),
            sum(1 for r in runs if r.reason.startswith("judge: unverified")), len(cold),
            _median([r.time for r in cold if r.success]),
            _median([r.time for r in good if getattr(r, "cold", None) is False]),
            _median([r.judge_time for r in runs if getattr(r, "judge_time", None) is not None])))
    return out


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info() -> dict:
    """The machine the benchmark ran on: CPU model, cores, OS, Python, package versions,
    and the load average (1, 5, 15 min) when asked: other work slows wall times."""
    versions = {}
    for name in _PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    return {"cpu": _cpu_model(), "cores": os.cpu_count(), "system": platform.platform(),
            "python": platform.python_version(), "packages": versions,
            "load_average": None if load is None else [round(x, 2) for x in load]}


def ratio(summaries: list[Summary], experiment: str, planner: str = "tdcsp-rrt", peer: str = "ompl") -> float | None:
    """Median time of ``planner`` over the peer's on one experiment (None without both)."""
    by = {(s.experiment, s.planner): s for s in summaries}
    ours, theirs = by.get((experiment, planner)), by.get((experiment, peer))
    if ours is None or theirs is None or ours.median is None or theirs.median is None or theirs.median == 0:
        return None
    return ours.median / theirs.median


def goals(experiment: Experiment, summaries: list[Summary]) -> list[tuple[str, bool]]:
    """The row's goals and whether they are met: success ≥ the paper's, and ≥ 99 % where
    the paper reports ≥ 90 % (or the row's own goal); median ≤ a tenth of the paper's
    time; the baseline failing where the paper's did; against a peer, success ≥ its and
    a median ratio ≤ 1."""
    by = {s.planner: s for s in summaries if s.experiment == experiment.name}
    out = []
    ours = by.get("tdcsp-rrt")
    paper = experiment.paper.get("tdcsp-rrt")
    if ours is not None and paper is not None:
        if paper.success is not None:
            target = max(paper.success, 99.0) if paper.success >= 90 else paper.success
            out.append((f"success ≥ {target:g} %", ours.success_rate >= target))
        if paper.median is not None:
            tenth = paper.median / 10
            out.append((f"median ≤ {tenth:.3g} s", ours.median is not None and ours.median <= tenth))
    if ours is not None and experiment.goal_success is not None:
        out.append((f"success ≥ {experiment.goal_success:g} %", ours.success_rate >= experiment.goal_success))
    baseline, paper_baseline = by.get("rrt"), experiment.paper.get("rrt")
    if baseline is not None and paper_baseline is not None and paper_baseline.success == 0:
        out.append(("RRT fails", baseline.successes == 0))
    peer = by.get("ompl")
    if ours is not None and peer is not None:
        r = ratio(summaries, experiment.name)
        out.append(("success ≥ OMPL", ours.success_rate >= peer.success_rate))
        beaten = ours.median is not None and peer.median is None  # OMPL solved none, TDCSP-RRT some
        out.append(("ratio ≤ 1", beaten or (r is not None and r <= 1.0)))
    return out


def document(experiments: list[Experiment], results: list[RunResult], settings: dict, complete: bool = True) -> dict:
    """The JSON document of a benchmark: machine, settings, experiments, summaries, runs."""
    summaries = summarise(results)
    rows = []
    for e in experiments:
        rows.append({
            "name": e.name, "title": e.title, "kind": e.kind, "strategy": str(e.strategy_file),
            "strategy_name": e.strategy_name, "robot": e.robot, "scene": str(e.scene), "timeout": e.timeout,
            "paper": {p: {"median": n.median, "at_least": n.at_least, "success": n.success}
                      for p, n in e.paper.items()},
            "goals": [{"goal": g, "met": met} for g, met in goals(e, summaries)],
            "ompl_ratio": ratio(summaries, e.name),
        })
    return {"format": FORMAT, "complete": complete, "machine": machine_info(), "settings": settings,
            "experiments": rows, "summary": [s.to_dict() for s in summaries],
            "runs": [r.to_dict() for r in results]}


def _cell(value: float | None, digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _time(s: Summary | None, paper) -> str:
    """Median [first–third quartile] (the paper's time)."""
    if s is None:
        return "n/a"
    spread = "" if s.quartiles is None else f" [{s.quartiles[0]:.2f}–{s.quartiles[1]:.2f}]"
    return f"{_cell(s.median)}{spread} ({paper.median_text() if paper else '-'})"


def _rate(s: Summary | None, paper) -> str:
    """Success % [Wilson 95 %] (the paper's), with the runs the judge could not evaluate."""
    if s is None:
        return "n/a"
    low, high = s.interval
    unverified = f", {s.unverified} unverified" if s.unverified else ""
    return f"{s.success_rate:.0f} [{low:.0f}–{high:.0f}]{unverified} ({paper.success_text() if paper else '-'})"


def _header(with_peer: bool) -> list[str]:
    head = ["#", "TDCSP-RRT s: median [IQR] (paper)", "TDCSP-RRT %: [Wilson 95 %] (paper)",
            "cold s (n)", "warm s", "CPU s", "judge s", "RRT s: median [IQR] (paper)", "RRT %: [Wilson 95 %] (paper)"]
    if with_peer:
        head += ["OMPL s: median [IQR]", "OMPL % [Wilson 95 %]", "ratio"]
    return head + ["runs", "goals"]


def _rows(experiments: list[Experiment], results: list[RunResult]) -> tuple[list[str], list[list[str]]]:
    """Header and cells of Table II as measured: per planner the median time (s) with
    its quartiles and the success rate (%) with its Wilson 95 % interval, the paper's
    numbers in parentheses; TDCSP-RRT's cold and warm medians, median CPU time and the
    judge's median time; the OMPL peer and ratio (of wall times) when it ran; the runs
    (TDCSP-RRT's) and the row's goals."""
    summaries = summarise(results)
    by = {(s.experiment, s.planner): s for s in summaries}
    with_peer = any(s.planner == "ompl" for s in summaries)
    rows = []
    for e in experiments:
        ours, baseline = by.get((e.name, "tdcsp-rrt")), by.get((e.name, "rrt"))
        cells = [e.name, _time(ours, e.paper.get("tdcsp-rrt")), _rate(ours, e.paper.get("tdcsp-rrt"))]
        if ours is None:
            cells += ["n/a"] * 4
        else:
            cells += [f"{_cell(ours.cold_median)} ({ours.cold_runs})", _cell(ours.warm_median),
                      _cell(ours.median_cpu), _cell(ours.judge_median)]
        cells += [_time(baseline, e.paper.get("rrt")), _rate(baseline, e.paper.get("rrt"))]
        if with_peer:
            s = by.get((e.name, "ompl"))
            cells += [_time(s, None).rsplit(" (", 1)[0], _rate(s, None).rsplit(" (", 1)[0],
                      _cell(ratio(summaries, e.name))]
        cells.append(str(ours.runs if ours is not None else max((s.runs for s in summaries if s.experiment == e.name),
                                                                default=0)))
        cells.append(", ".join(("✓ " if met else "✗ ") + g for g, met in goals(e, summaries)) or "-")
        rows.append(cells)
    return _header(with_peer), rows


def results_table(experiments: list[Experiment], results: list[RunResult], title: str = "stratgraph bench") -> Table:
    """Table II as measured (see :func:`_rows`) for the terminal."""
    head, rows = _rows(experiments, results)
    table = Table(title=title)
    for k, name in enumerate(head):
        table.add_column(name, justify="left" if k in (0, len(head) - 1) else "right")
    for cells in rows:
        table.add_row(*cells)
    return table


def markdown_table(experiments: list[Experiment], results: list[RunResult]) -> str:
    """Table II as measured (see :func:`_rows`) as a Markdown table."""
    head, rows = _rows(experiments, results)
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cells) + " |" for cells in rows]
    return "\n".join(lines) + "\n"
