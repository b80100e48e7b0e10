"""Fixtures of the bench tests: experiment files in tmp_path."""

from __future__ import annotations

from pathlib import Path

import pytest

from stratgraph_cli.resources import experiments_dir


@pytest.fixture
def write_experiment(tmp_path):
    """Write an experiment YAML into tmp_path; a relative strategy file resolves to the shipped suite."""

    def write(text: str, name: str = "exp.yaml") -> Path:
        path = tmp_path / name
        path.write_text(text.replace("panda_constrained.sg", str(experiments_dir() / "panda_constrained.sg")))
        return path

    return write
