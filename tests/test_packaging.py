"""The wheel carries everything a user needs: grammar, library, robots and scenes."""

from __future__ import annotations

import subprocess
import sys
import sysconfig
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


@pytest.mark.parametrize("folder", ["library/strategies", "library/objects", "robots", "examples/scenes", "examples/experiments"])
def test_wheel_contains_every_shipped_file(wheel, folder):
    names = set(wheel.namelist())
    shipped = [p for p in (ROOT / folder).rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    assert shipped, f"nothing shipped under {folder}"
    for path in shipped:
        relative = path.relative_to(ROOT).as_posix().removeprefix("examples/")
        assert f"stratgraph_cli/_data/{relative}" in names


def test_wheel_declares_the_console_command(wheel):
    entry_points = next(n for n in wheel.namelist() if n.endswith("entry_points.txt"))
    assert "stratgraph = stratgraph_cli.cli.commands:run" in wheel.read(entry_points).decode()


@pytest.fixture(scope="module")
def installed(tmp_path_factory, wheel) -> tuple[Path, Path]:
    """A virtual environment with the wheel installed (dependencies from this one).

    The test environment's site-packages join the new one's through a ``.pth`` line
    (``site.addsitedir``, so their own ``.pth`` files such as pinocchio's run too); they
    come after the new site-packages, so ``stratgraph_cli`` is the wheel's.
    """
    venv = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    own_site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                              check=True, capture_output=True, text=True).stdout.strip()
    ours = sorted({sysconfig.get_path("purelib"), sysconfig.get_path("platlib")})
    Path(own_site, "zz_test_dependencies.pth").write_text(
        "".join(f"import site; site.addsitedir({path!r})\n" for path in ours))
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall", wheel.filename],
                   check=True)
    data = subprocess.run([str(python), "-c", "import stratgraph_cli.resources as r; print(r.data_dir('library'))"],
                          check=True, capture_output=True, text=True, cwd=venv).stdout.strip()
    return venv, Path(data).parent


def test_the_installed_package_uses_its_own_data(installed):
    venv, data = installed
    assert str(data).startswith(str(venv)), data
    assert (data / "grammar" / "stratgraph.lark").is_file()


@pytest.mark.parametrize("args", [
    ["check", "{data}/library"],
    ["lower", "{data}/library/strategies/pour_in.sg", "--format", "json"],
    ["robot", "check", "kuka-schunk"],
    ["scene", "check", "{data}/scenes/kitchen_pour.yaml", "--robot", "kuka-schunk"],
])
def test_the_installed_command_works_outside_a_checkout(installed, tmp_path, args):
    venv, data = installed
    argv = [str(venv / "bin" / "stratgraph")] + [a.format(data=data) for a in args]
    result = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
