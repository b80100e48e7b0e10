"""The bench's counts are bounded: runs, generated problems and runs planned in all are
refused up front, in one line with exit 2, before anything of that size is built."""

from __future__ import annotations

import time

import pytest

from stratgraph_cli.bench import experiment
from stratgraph_cli.cli import options
from stratgraph_cli.errors import InputError

from bench_data import GOOD, run


def test_the_cli_and_the_bench_have_the_same_bounds():
    assert (options.MAX_RUNS, options.MAX_COUNT, options.MAX_PLANNED_RUNS) == \
        (experiment.MAX_RUNS, experiment.MAX_COUNT, experiment.MAX_PLANNED_RUNS)


@pytest.mark.parametrize("args, shown", [
    (("--runs", "1000000000"), "'--runs': 1000000000 is not in the range x<=10000"),
    (("--runs", "10001"), "'--runs': 10001 is not in the range x<=10000"),
    (("--generate", "cone", "--count", "99999999999999999999999"),
     "'--count': 99999999999999999999999 is not in the range x<=10000"),
])
def test_a_count_over_its_bound_is_a_usage_error_at_once(tmp_path, monkeypatch, args, shown):
    monkeypatch.chdir(tmp_path)
    started = time.monotonic()
    result = run("bench", "A", *args, "--results", tmp_path / "big.jsonl")
    assert result.exit_code == 2 and shown in result.output, result.output
    assert not (tmp_path / "big.jsonl").exists() and not (tmp_path / "generated").exists()
    assert time.monotonic() - started < 5.0


def test_the_runs_at_the_bound_are_accepted_by_the_option(tmp_path):
    result = run("bench", "no-such-experiment", "--runs", "10000", "--results", tmp_path / "r.jsonl")
    assert result.exit_code == 2 and "no experiment of that name" in result.output  # past the option's check


def test_generating_more_than_the_bound_is_refused_by_the_api_too(tmp_path):
    with pytest.raises(InputError, match="--count: 10001 problems is over the limit of 10000"):
        experiment.generate_experiments("cone", experiment.MAX_COUNT + 1, 0, tmp_path / "g")
    assert not (tmp_path / "g").exists()


def test_an_experiment_file_with_too_many_runs_is_refused(write_experiment):
    path = write_experiment(GOOD.replace("runs: 1", "runs: 1000000000"))
    with pytest.raises(InputError, match=r"`runs` is 1000000000, over the limit of 10000 runs"):
        experiment.load_experiment(path)


def test_a_sitting_over_the_planned_runs_bound_is_refused_before_planning(write_experiment, tmp_path):
    names = []
    for k in range(21):  # 21 experiments of 10000 runs of one planner: 210000 > 200000
        text = GOOD.replace("name: tiny", f"name: tiny{k}").replace("runs: 1", "runs: 10000")
        names.append(write_experiment(text, f"e{k}.yaml"))
    started = time.monotonic()
    result = run("bench", *names, "--results", tmp_path / "r.jsonl")
    assert result.exit_code == 2, result.output
    assert "would plan more than 200000 runs (the limit; 21 experiment(s))" in result.output
    assert len(result.output.strip().splitlines()) == 1 and not (tmp_path / "r.jsonl").exists()
    assert time.monotonic() - started < 10.0


def test_the_planned_runs_bound_counts_every_planner_and_resume_is_checked_too(write_experiment, tmp_path,
                                                                               monkeypatch):
    from stratgraph_cli.bench import jobs

    monkeypatch.setattr(jobs, "MAX_PLANNED_RUNS", 5)
    path = write_experiment(GOOD.replace("planners: [tdcsp-rrt]", "planners: [tdcsp-rrt, rrt]"))
    result = run("bench", path, "--runs", "3", "--results", tmp_path / "r.jsonl")  # 3 + 3 runs
    assert result.exit_code == 2 and "would plan more than 5 runs" in result.output, result.output
    results = tmp_path / "edited.jsonl"
    results.write_text('{"type":"bench","format":"stratgraph.bench.results/1","version":"x",'
                       f'"settings":{{"runs":1000000000,"selectors":["{path}"]}},"planned":[]}}\n')
    resumed = run("bench", "--resume", results)
    assert resumed.exit_code == 2 and "--runs: 1000000000 runs is over the limit of 10000" in resumed.output
