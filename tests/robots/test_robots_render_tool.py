"""tools/render_robot_svg.py: draws a URDF's primitives; bad arguments are one-line usage errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "render_robot_svg.py"
URDF = ROOT / "robots" / "kuka-schunk" / "kuka_schunk.urdf"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(TOOL), *args], capture_output=True, text=True, timeout=120)


def test_the_documented_command_draws_three_views(tmp_path: Path) -> None:
    out = tmp_path / "home.svg"
    done = _run(str(URDF), "-o", str(out), "--config", f"{URDF.parent / 'robot.yaml'}:home", "--mark", "H1_tcp")
    assert done.returncode == 0, done.stderr
    svg = out.read_text()
    assert svg.startswith("<svg") and svg.count("<polygon") > 50 and ">H1_tcp<" in svg


@pytest.mark.parametrize("args, message", [
    (("--set", "no_joint=1"), "no joint 'no_joint'"),
    (("--mark", "no_frame"), "no frame 'no_frame'"),
    (("--set", "H1_a1"), "expected JOINT=VALUE"),
    (("--config", f"{URDF.parent / 'robot.yaml'}:nowhere"), "no configuration 'nowhere'"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path: Path, args, message) -> None:
    done = _run(str(URDF), "-o", str(tmp_path / "x.svg"), *args)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "x.svg").exists()
