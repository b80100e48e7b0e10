"""Shared helpers of the bench tests: the CLI runner and experiment files in tmp_path."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from stratgraph_cli.bench.experiment import experiments_dir
from stratgraph_cli.cli.main import app

GOOD = """\
name: tiny
title: a tiny experiment
kind: peer
strategy: {file: panda_constrained.sg, name: PandaBox}
robot: panda
scene: panda_constrained.yaml
timeout: 5
runs: 1
planners: [tdcsp-rrt]
"""


def run(*args) -> object:
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture
def write_experiment(tmp_path):
    """Write an experiment YAML into tmp_path; a relative strategy file resolves to the shipped suite."""

    def write(text: str, name: str = "exp.yaml") -> Path:
        path = tmp_path / name
        path.write_text(text.replace("panda_constrained.sg", str(experiments_dir() / "panda_constrained.sg")))
        return path

    return write
