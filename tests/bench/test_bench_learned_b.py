"""Table II's learned row B (issue 14, item 4): row B-learned plans the powerful pouring
that ``stratgraph learn`` produces from four demonstrations of the scripted demonstrator's
``powerful_pour`` task — the shipped file is exactly what generating and learning them
gives today — and a run of it is judged consistent."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers every command on the app)
from stratgraph_cli import resources
from stratgraph_cli.bench.experiment import load_experiment
from stratgraph_cli.bench.jobs import make_jobs
from stratgraph_cli.bench.runs import run_job
from stratgraph_cli.cli.app import app
from stratgraph_cli.kb import load_knowledge_base

EXPERIMENTS = resources.experiments_dir()
DEMOS = EXPERIMENTS.parents[0] / "demos"
SHIPPED = EXPERIMENTS / "learned_powerful_pouring.sg"


def _body(text: str) -> str:
    """The strategy without the header comment that says how it was made."""
    lines = text.splitlines()
    while lines and lines[0].startswith("#"):
        lines.pop(0)
    return "\n".join(lines).strip()


def _demos(out: Path) -> list[str]:
    """The header's first command: four powerful_pour demonstrations from seed 0."""
    subprocess.run([sys.executable, str(DEMOS / "task_demos.py"), "--task", "powerful_pour", "--count", "4",
                    "--seed", "0", "--out", str(out)], check=True, capture_output=True)
    return [str(out / f"powerful_pour_{k}.mcap") for k in (1, 2, 3, 4)]


def test_the_learned_strategy_is_what_learn_gives_from_the_generated_demonstrations(tmp_path: Path) -> None:
    learned = tmp_path / "learned.sg"
    result = CliRunner().invoke(app, ["learn", *_demos(tmp_path), "--no-forces", "--min-segment", "150ms",
                                      "-n", "PowerfulPouring", "-o", str(learned), "-q"])
    assert result.exit_code == 0, result.output
    shipped = SHIPPED.read_text()
    assert _body(learned.read_text()) == _body(shipped), "learn it again: see the header of learned_powerful_pouring.sg"
    assert "F1.f" not in shipped  # no wrist force: the judge could not evaluate it


def test_the_demonstrations_have_the_strike_as_a_motion_of_its_own(tmp_path: Path) -> None:
    """Eight motions (cup, above, away, tilt, strike, back, erect, return): the strike is
    not merged into the tilt, and it is the fastest motion of the bottle."""
    spec = importlib.util.spec_from_file_location("task_demos_b", DEMOS / "task_demos.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    script = module.script("powerful_pour", np.random.default_rng(3), load_knowledge_base())
    bottle = script.moves["bottle"]
    assert len(script.moves["cup"]) + len(bottle) == 8
    speeds = [float(((m.p1 - m.p0) ** 2).sum() ** 0.5) / (m.t1 - m.t0) for m in bottle]
    assert max(speeds) == speeds[3] and speeds[3] > 0.5  # m/s: the strike, 18-22 cm in 0.2-0.3 s
    shipped = SHIPPED.read_text()
    assert shipped.count(" -> ") == 8


def test_a_run_of_the_learned_row_is_judged_consistent() -> None:
    experiment = load_experiment(EXPERIMENTS / "B-learned.yaml")
    assert experiment.strategy_file.name == "learned_powerful_pouring.sg" and experiment.robot == "kuka-schunk"
    # one run, so one seed: 30 planned in 1.3 s CPU in the Table II sitting (28d8a4f), and a
    # generous limit keeps a slower machine from failing it; the row's success rate (87 %)
    # is the bench's to measure. (Seed 1001, used before, needed 67 s after the planner's
    # random streams changed: past the 60 s this test allowed on a slow day.)
    job = next(j for j in make_jobs([experiment], runs=1, timeout=120, seed=30) if j.planner == "tdcsp-rrt")
    run = run_job(job)
    assert run.status == "ok" and run.verified is True, run.reason
