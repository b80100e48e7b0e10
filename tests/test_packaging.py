"""The wheel carries everything a user needs: grammar, library, robots and scenes."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> zipfile.ZipFile:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(ROOT)],
        check=True,
    )
    (path,) = out.glob("stratgraph-*.whl")
    return zipfile.ZipFile(path)


def test_wheel_contains_the_grammar(wheel):
    assert "stratgraph_cli/_data/grammar/stratgraph.lark" in wheel.namelist()


@pytest.mark.parametrize("folder", ["library/strategies", "library/objects", "robots"])
def test_wheel_contains_every_shipped_file(wheel, folder):
    names = set(wheel.namelist())
    shipped = [p for p in (ROOT / folder).rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    assert shipped, f"nothing shipped under {folder}"
    for path in shipped:
        assert f"stratgraph_cli/_data/{path.relative_to(ROOT).as_posix()}" in names


def test_wheel_declares_the_console_command(wheel):
    entry_points = next(n for n in wheel.namelist() if n.endswith("entry_points.txt"))
    assert "stratgraph = stratgraph_cli.cli.main:main" in wheel.read(entry_points).decode()
