"""Hostile sizes get a clean error that names the limit (exit 2), before anything of that
size is allocated: a sample at t = 1e7 s, a resolution of 1 µs, too many samples."""

from __future__ import annotations

import copy
import resource

import numpy as np
import pytest
from typer.testing import CliRunner

from stratgraph_cli.cli.main import app
from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.trajectory import save_trajectory
from stratgraph_cli.verify import verify_trajectory
from stratgraph_cli.verify.limits import MAX_GRID_POINTS, MAX_SAMPLES, MIN_RESOLUTION

from verify_data import POUR_IN

runner = CliRunner()


def _late_sample(trajectory):
    """The trajectory with one more sample, at t = 1e7 s, where the last one is."""
    late = copy.deepcopy(trajectory)
    late.times = np.append(late.times, 1e7)
    late.positions = np.vstack([late.positions, late.positions[-1]])
    return late


def test_a_sample_at_ten_million_seconds_is_refused_by_the_grid_limit(trajectory, tdcsp, robot, scene):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(InputError, match="MAX_GRID_POINTS") as caught:
        verify_trajectory(_late_sample(trajectory), tdcsp, robot, scene)
    assert f"{MAX_GRID_POINTS}" in str(caught.value)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 500 * 1024  # no GiB allocated


def test_a_resolution_below_the_limit_is_refused(trajectory, tdcsp, robot, scene):
    with pytest.raises(InputError, match="MIN_RESOLUTION"):
        verify_trajectory(trajectory, tdcsp, robot, scene, resolution=1e-6)
    assert MIN_RESOLUTION > 1e-6


def test_too_many_samples_are_refused(tdcsp, robot, scene, trajectory):
    many = copy.deepcopy(trajectory)
    many.times = np.linspace(0.0, 1.0, MAX_SAMPLES + 1)
    many.positions = np.repeat(trajectory.positions[:1], MAX_SAMPLES + 1, axis=0)
    with pytest.raises(InputError, match="MAX_SAMPLES"):
        verify_trajectory(many, tdcsp, robot, scene)


def test_the_command_exits_2_naming_the_limit(trajectory, tmp_path):
    late = tmp_path / "late.json"
    save_trajectory(_late_sample(trajectory), late)
    result = runner.invoke(app, ["verify", str(late), str(POUR_IN)])
    assert result.exit_code == 2 and "MAX_GRID_POINTS" in result.output, result.output
    fine = tmp_path / "fine.json"
    save_trajectory(trajectory, fine)
    result = runner.invoke(app, ["verify", str(fine), str(POUR_IN), "--resolution", "1e-6"])
    assert result.exit_code == 2 and "MIN_RESOLUTION" in result.output, result.output
    assert "Traceback" not in result.output
