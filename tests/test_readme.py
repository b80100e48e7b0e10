"""The README is what its sources give, and it tells the truth about CI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_is_built_from_its_sources():
    result = subprocess.run([sys.executable, str(ROOT / "tools" / "build_readme.py"), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_ci_runs_the_test_command_the_readme_gives():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "python3 -m pytest" in ci.splitlines()[-1]
    assert "python3 -m pip install -e '.[test]' && python3 -m pytest" in readme


def test_readme_opens_with_the_main_job():
    first_block = (ROOT / "README.md").read_text(encoding="utf-8").split("```sh\n", 1)[1].split("```", 1)[0]
    assert first_block.strip() == (
        "python3 -m pip install . && stratgraph plan library/strategies/pour_in.sg --robot kuka-schunk")
