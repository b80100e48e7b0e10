"""A CI manifest's counts are bounded: `runs:` and the runs of all its checks."""

from __future__ import annotations

import time

import pytest

from stratgraph_cli.bench.manifest import load_manifest
from stratgraph_cli.errors import InputError

from bench_data import run

STRATEGY = "strategy Reach() {\n    start s\n    target t\n    s -> t [0 s, 5 s]\n}\n"


def _manifest(tmp_path, runs: int, robots: int = 1):
    (tmp_path / "reach.sg").write_text(STRATEGY)
    listed = ", ".join(f"r{k}" for k in range(robots))
    path = tmp_path / "ci.yaml"
    path.write_text(f"runs: {runs}\nplan:\n  - {{strategy: reach.sg, robots: [{listed}], "
                    "scenes: [panda_constrained.yaml]}\n")
    return path


def test_a_manifest_with_a_billion_runs_is_one_line_exit_2_at_once(tmp_path):
    started = time.monotonic()
    result = run("ci", _manifest(tmp_path, 1_000_000_000))
    assert result.exit_code == 2, result.output
    assert "`runs` is 1000000000, over the limit of 10000 runs per check" in result.output
    assert len(result.output.strip().splitlines()) == 1 and time.monotonic() - started < 5.0


def test_runs_at_the_bound_load(tmp_path):
    checks, runs = load_manifest(_manifest(tmp_path, 10_000, robots=20))
    assert runs == 10_000 and len(checks) == 20


def test_checks_times_runs_over_the_bound_are_refused_at_the_first_check_too_many(tmp_path):
    with pytest.raises(InputError, match=r"plan\[0\]: more than 200000 runs in all"):
        load_manifest(_manifest(tmp_path, 10_000, robots=21))


def test_a_check_listed_twice_is_still_named(tmp_path):
    path = _manifest(tmp_path, 1)
    path.write_text(path.read_text().replace("robots: [r0]", "robots: [r0, r0]"))
    with pytest.raises(InputError, match="the check Reach@r0/panda_constrained is listed twice"):
        load_manifest(path)
