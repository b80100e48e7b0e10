"""Start-up: the light commands never import the heavy parts they do not use.

Each command runs in a fresh interpreter (as the console script would) and reports
which of numba, pinocchio and coal ended up in ``sys.modules``; ``check`` (held to
0.5 s for the pour-in: docs/bench/startup.md) loads no numpy, scipy, lark, networkx or
pydantic either.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from stratgraph_cli.resources import objects_dir

HEAVY = ("numba", "pinocchio", "coal")
#: What else ``check`` of a file that parses never needs.
NOT_FOR_CHECK = ("numpy", "scipy", "lark", "networkx", "pydantic")

_PROBE = """
import json, sys
sys.argv = ["stratgraph", *json.loads(sys.argv[1])]
from stratgraph_cli.cli.commands import run
try:
    run()
except SystemExit:
    pass
heavy = sorted({m.split(".")[0] for m in sys.modules} & set(%r))
print("HEAVY=" + json.dumps(heavy), file=sys.stderr)
""" % (list(HEAVY + NOT_FOR_CHECK),)

SIMPLE = """use Box from "objects"

strategy Carry(box: Box) {
    start s
    target t {
        box.r in Sphere(r0 = 0 mm, r1 = 30 mm) at world * Pose(xyz = [850 mm, 0 mm, 950 mm], rpy = [0 deg, 0 deg, 0 deg])
    }
    s -> t [1 s, 8 s] {
        box.q in Cone(a0 = 0 deg, a1 = 20 deg, h = 1) at world
    }
}
"""


def heavy_modules_after(args: list[str], cwd: Path) -> list[str]:
    """The heavy top-level packages imported by ``stratgraph ARGS`` in a fresh process."""
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps(args)],
        cwd=cwd, capture_output=True, text=True, timeout=120,
    )
    marker = [line for line in done.stderr.splitlines() if line.startswith("HEAVY=")]
    assert marker, done.stderr
    return json.loads(marker[-1][len("HEAVY="):])


@pytest.fixture
def simple_strategy(tmp_path: Path) -> Path:
    (tmp_path / "objects").symlink_to(objects_dir())
    path = tmp_path / "carry.sg"
    path.write_text(SIMPLE)
    return path


def test_help_imports_no_heavy_part(tmp_path: Path) -> None:
    assert set(heavy_modules_after(["--help"], tmp_path)).isdisjoint(HEAVY)


def test_fmt_imports_no_heavy_part(simple_strategy: Path) -> None:
    assert set(heavy_modules_after(["fmt", "--check", str(simple_strategy)], simple_strategy.parent)).isdisjoint(HEAVY)


def test_check_without_disjunctions_imports_no_heavy_part(simple_strategy: Path) -> None:
    assert heavy_modules_after(["check", str(simple_strategy)], simple_strategy.parent) == []


def test_check_of_the_bundled_pour_in_imports_nothing_it_does_not_need(tmp_path: Path) -> None:
    pour_in = objects_dir().parent / "strategies" / "pour_in.sg"
    assert heavy_modules_after(["check", str(pour_in)], tmp_path) == []


def test_the_probe_sees_heavy_imports(tmp_path: Path) -> None:
    """The probe itself can fail: `robot info` loads pinocchio and is reported."""
    assert "pinocchio" in heavy_modules_after(["robot", "info", "panda"], tmp_path)
