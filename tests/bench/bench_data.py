"""Shared data of the bench tests (a module of its own: test folders share the name conftest)."""

from __future__ import annotations

from typer.testing import CliRunner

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
    """Invoke the stratgraph CLI in-process with ``args``."""
    return CliRunner().invoke(app, [str(a) for a in args])
