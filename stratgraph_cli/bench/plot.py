"""PNG plot of the planning-time distributions per experiment and planner (matplotlib).

matplotlib is not a dependency of stratgraph: it comes with the optional extra
``bench`` (``pip install 'stratgraph[bench]'``); without it :func:`plot_times` raises an
InputError saying so. Successful runs are dots on a log time axis with a bar at their
median; failed runs are crosses at the time they gave up; the paper's time is a diamond
(Table II does not say whether it is a median or a mean).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from stratgraph_cli.bench.experiment import Experiment
from stratgraph_cli.planning.protocol import RunResult
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import write_atomic

_COLOURS = {"tdcsp-rrt": "#1f77b4", "rrt": "#d62728", "ompl": "#2ca02c"}


def plot_times(experiments: list[Experiment], results: list[RunResult], out: Path) -> None:
    """Write the time distributions of ``results`` as a PNG to ``out`` (atomically)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError(f"{out}: --plot needs matplotlib, which is not installed "
                         "(pip install 'stratgraph[bench]' or pip install matplotlib)") from None
    planners = [p for p in ("tdcsp-rrt", "rrt", "ompl") if any(r.planner == p for r in results)]
    names = [e.name for e in experiments]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(names) + 2), 4.5), dpi=110)
    width = 0.8 / max(1, len(planners))
    rng = np.random.default_rng(0)  # horizontal jitter of the dots only
    labelled: set[str] = set()

    def label(text: str) -> str | None:
        if text in labelled:
            return None
        labelled.add(text)
        return text

    for j, planner in enumerate(planners):
        colour = _COLOURS[planner]
        for i, e in enumerate(experiments):
            x0 = i - 0.4 + width * (j + 0.5)
            runs = [r for r in results if r.experiment == e.name and r.planner == planner and r.status != "skipped"]
            ok = np.array([max(r.time, 1e-3) for r in runs if r.success])
            bad = np.array([max(r.time, 1e-3) for r in runs if not r.success])
            if ok.size:
                ax.scatter(x0 + rng.uniform(-0.3, 0.3, ok.size) * width, ok, s=12, color=colour, alpha=0.7,
                           label=label(planner))
                ax.hlines(np.median(ok), x0 - 0.45 * width, x0 + 0.45 * width, color=colour, linewidth=2.5)
            if bad.size:
                ax.scatter(x0 + rng.uniform(-0.3, 0.3, bad.size) * width, bad, s=18, marker="x", color=colour,
                           alpha=0.7, label=label(f"{planner} (failed)"))
            paper = e.paper.get(planner)
            if paper is not None and paper.median is not None:
                ax.scatter([x0], [paper.median], marker="D", s=30, facecolors="none", edgecolors="black",
                           label=label("paper's time (Table II)"))
    ax.set_yscale("log")
    ax.set_xticks(range(len(names)), names, rotation=30 if len(names) > 5 else 0)
    ax.set_ylabel("planning time, s (x: failed at)")
    ax.set_title("stratgraph bench: planning time per run")
    ax.grid(axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_atomic(out, buffer.getvalue())
