"""The import structure: layers point down only, planning and verify are independent,
commands import only the pipeline, formats, diagnostics and errors, and no module imports itself
back through others (docs/architecture.md). Checked with import-linter's ``lint-imports``
on the contract in pyproject.toml, and shown to fail on a copy of the package with a
back edge put in."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import grimp
import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def lint_imports(tree: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the package in ``tree`` with the contract of ``tree/pyproject.toml``."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    return subprocess.run([str(LINT_IMPORTS), "--config", str(tree / "pyproject.toml"), "--no-cache"],
                          cwd=tree, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture
def copy_of_the_package(tmp_path: Path) -> Path:
    shutil.copytree(ROOT / "stratgraph_cli", tmp_path / "stratgraph_cli",
                    ignore=shutil.ignore_patterns("__pycache__", "_data"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    return tmp_path


def test_the_package_keeps_every_contract():
    done = lint_imports(ROOT)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "0 broken" in done.stdout


def test_the_contract_fails_on_a_new_back_edge(copy_of_the_package):
    assert lint_imports(copy_of_the_package).returncode == 0  # the copy is checked as the package is
    graph_module = copy_of_the_package / "stratgraph_cli" / "model" / "graph.py"
    graph_module.write_text(graph_module.read_text() + "\nfrom stratgraph_cli.planning import plan  # noqa\n")
    done = lint_imports(copy_of_the_package)
    assert done.returncode != 0
    assert "layers point down only BROKEN" in done.stdout
    assert "stratgraph_cli.model.graph -> stratgraph_cli.planning" in done.stdout


def test_the_contract_fails_when_planning_reaches_the_verifier(copy_of_the_package):
    planner = copy_of_the_package / "stratgraph_cli" / "planning" / "planner.py"
    planner.write_text(planner.read_text() + "\n\ndef _judge():\n    from stratgraph_cli.verify import verify_trajectory\n")
    done = lint_imports(copy_of_the_package)
    assert done.returncode != 0 and "the planner and its judge are independent BROKEN" in done.stdout


CLI_CONTRACT = "commands import only the pipeline, formats, diagnostics and errors"


@pytest.mark.parametrize("module", ["stratgraph_cli.model.lower", "stratgraph_cli.lang.compiler",
                                    "stratgraph_cli.world.scene", "stratgraph_cli.planning.planner",
                                    "stratgraph_cli.planning", "stratgraph_cli.verify", "stratgraph_cli.bench",
                                    "stratgraph_cli.files", "stratgraph_cli.problem"])
def test_the_contract_fails_when_a_command_goes_past_the_pipeline(copy_of_the_package, module):
    plan = copy_of_the_package / "stratgraph_cli" / "cli" / "plan.py"
    plan.write_text(plan.read_text() + f"\n\ndef _by_hand():\n    import {module}  # noqa\n")
    done = lint_imports(copy_of_the_package)
    assert done.returncode != 0
    assert f"{CLI_CONTRACT} BROKEN" in done.stdout and f"stratgraph_cli.cli.plan -> {module}" in done.stdout


def test_a_command_may_import_the_pipeline_its_jobs_formats_diagnostics_and_errors(copy_of_the_package):
    plan = copy_of_the_package / "stratgraph_cli" / "cli" / "plan.py"
    plan.write_text(plan.read_text() + "\n\ndef _allowed():\n"
                    "    from stratgraph_cli.pipeline.jobs.verify import render  # noqa\n"
                    "    from stratgraph_cli.pipeline import Strategy  # noqa\n"
                    "    from stratgraph_cli.formats.trajectory import load_trajectory  # noqa\n"
                    "    from stratgraph_cli.diagnostics import Diagnostic  # noqa\n"
                    "    from stratgraph_cli.errors import InputError  # noqa\n")
    assert lint_imports(copy_of_the_package).returncode == 0


def test_the_parts_below_cannot_reach_the_pipelines_jobs(copy_of_the_package):
    runs = copy_of_the_package / "stratgraph_cli" / "bench" / "runs.py"
    runs.write_text(runs.read_text() + "\n\ndef _up():\n    from stratgraph_cli.pipeline.jobs.plan import plan_task  # noqa\n")
    done = lint_imports(copy_of_the_package)
    assert done.returncode != 0 and "stratgraph_cli.bench.runs -> stratgraph_cli.pipeline.jobs.plan" in done.stdout


def test_the_parts_take_the_problem_not_the_pipeline(copy_of_the_package):
    """Planning, verification and the rest stand on ``problem`` (Strategy, Task); the
    pipeline, which runs them for the commands, lies above them."""
    runs = copy_of_the_package / "stratgraph_cli" / "planning" / "protocol.py"
    runs.write_text(runs.read_text() + "\n\ndef _up():\n    from stratgraph_cli.pipeline import Task  # noqa\n")
    done = lint_imports(copy_of_the_package)
    assert done.returncode != 0 and "stratgraph_cli.planning.protocol -> stratgraph_cli.pipeline" in done.stdout


def test_no_module_imports_itself_back_through_others():
    graph = grimp.build_graph("stratgraph_cli", exclude_type_checking_imports=True)
    imports = nx.DiGraph((m, n) for m in graph.modules for n in graph.find_modules_directly_imported_by(m))
    cycles = [sorted(c) for c in nx.strongly_connected_components(imports) if len(c) > 1]
    assert cycles == []
