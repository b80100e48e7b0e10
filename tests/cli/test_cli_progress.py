"""Progress off a terminal: plain lines, each one whole line (never wrapped, no control
characters), the first once a job has run ``PLAIN_AFTER`` seconds, so a quick job (or a
quick failure) prints only its result; ``-q`` leaves only the result. (On a terminal the
same commands show rich's live display, cli/progress.py.)"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stratgraph_cli.cli import progress
from stratgraph_cli.cli.main import app

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]


def _plain(lines: list[str]) -> bool:
    return all("\x1b" not in line and "\r" not in line for line in lines)


@pytest.fixture
def at_once(monkeypatch):
    """Progress lines from a job's first update on (as for a job that runs long)."""
    monkeypatch.setattr(progress, "PLAIN_AFTER", 0.0)


def _quick_problem(path: Path) -> Path:
    """A problem without disjunctions: decided without the compiled search, whatever the
    state of numba's cache (an earlier test may have loaded that search in this process)."""
    path.write_text(json.dumps({"variables": ["s", "a", "t"], "constraints": [
        {"disjuncts": [{"var": "s", "lo": 0, "hi": 0}]},
        {"disjuncts": [{"from": "s", "to": "a", "lo": 1, "hi": 2}]},
        {"disjuncts": [{"from": "a", "to": "t", "lo": 1, "hi": 3}]}]}))
    return path


def test_a_job_done_within_plain_after_prints_only_its_result(monkeypatch, tmp_path):
    monkeypatch.setattr(progress, "PLAIN_AFTER", 600.0)  # however loaded the machine, tcsp is done by then
    result = runner.invoke(app, ["tcsp", str(_quick_problem(tmp_path / "quick.json"))])
    assert result.exit_code == 0 and result.stderr == "" and '"status": "consistent"' in result.stdout


def test_a_status_shows_its_latest_text_once_the_job_has_run_a_while(monkeypatch, capsys):
    monkeypatch.setattr(progress, "PLAIN_AFTER", 0.05)
    shown = ""
    with progress.Status("job") as status:
        status.update("job: step 1 of 2")
        waited = time.monotonic()
        while not shown and time.monotonic() - waited < 60:  # the job runs on until its line is shown
            time.sleep(0.02)
            shown += capsys.readouterr().err
    monkeypatch.setattr(progress, "PLAIN_AFTER", 600.0)
    with progress.Status("quick job") as status:
        status.update("quick job: done")
    shown += capsys.readouterr().err
    assert shown.splitlines() == ["job: step 1 of 2"]


def test_tcsp_says_what_it_decides_on_one_unwrapped_line_and_nothing_with_q(at_once, tmp_path):
    problem = _quick_problem(tmp_path / ("a_temporal_problem_with_a_name_long_enough_to_pass_eighty_columns_" * 2
                                         + ".json"))
    result = runner.invoke(app, ["tcsp", str(problem)])
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [f"tcsp: deciding {problem.name} (3 variables, 3 constraints, timeout 5 s)"]
    quiet = runner.invoke(app, ["tcsp", str(problem), "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == "" and quiet.stdout == result.stdout


def test_learn_reports_its_progress_as_plain_lines(at_once, monkeypatch, tmp_path):
    monkeypatch.setattr(progress, "PLAIN_EVERY", 0.0)  # every update a line, however fast the learner
    demo = ROOT / "examples" / "demos" / "pour_in_1.mcap"
    result = runner.invoke(app, ["learn", str(demo), "-o", str(tmp_path / "learned.sg")])
    assert result.exit_code == 0, result.output
    lines = result.stderr.splitlines()
    assert lines[0] == "learning: reading pour_in_1.mcap (1/1)" and _plain(lines)
    assert any(line.startswith("learning: fitting ") for line in lines)
    assert lines[-1] == f"wrote {tmp_path / 'learned.sg'}"
