"""Table II's learned row (issue 14, item 4): row A-learned plans the pour-in that
``stratgraph learn`` produces from the bundled demonstrations — the shipped file is
exactly what learning them gives today — and a run of it is judged consistent."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers every command on the app)
from stratgraph_cli import resources
from stratgraph_cli.bench.experiment import load_experiment
from stratgraph_cli.bench.jobs import make_jobs
from stratgraph_cli.bench.runs import run_job
from stratgraph_cli.cli.app import app

EXPERIMENTS = resources.experiments_dir()
DEMOS = EXPERIMENTS.parents[0] / "demos"


def _body(text: str) -> str:
    """The strategy without the header comment that says how it was made."""
    lines = text.splitlines()
    while lines and lines[0].startswith("#"):
        lines.pop(0)
    return "\n".join(lines).strip()


def test_the_learned_strategy_is_what_learn_gives_from_the_bundled_demonstrations(tmp_path: Path) -> None:
    learned = tmp_path / "learned.sg"
    demos = [str(DEMOS / f"pour_in_{k}.mcap") for k in (1, 2, 3, 4)]
    result = CliRunner().invoke(app, ["learn", *demos, "--no-forces", "-n", "PourIn", "-o", str(learned), "-q"])
    assert result.exit_code == 0, result.output
    shipped = (EXPERIMENTS / "learned_pour_in.sg").read_text()
    assert _body(learned.read_text()) == _body(shipped), "learn it again: see the header of learned_pour_in.sg"
    assert "F1.f" not in shipped  # no wrist force: the judge could not evaluate it


def test_a_run_of_the_learned_row_is_judged_consistent() -> None:
    experiment = load_experiment(EXPERIMENTS / "A-learned.yaml")
    assert experiment.strategy_file.name == "learned_pour_in.sg" and experiment.robot == "kuka-schunk"
    job = next(j for j in make_jobs([experiment], runs=1, timeout=60) if j.planner == "tdcsp-rrt")
    run = run_job(job)
    assert run.status == "ok" and run.verified is True, run.reason
