"""The results file: one durable line per run, torn tails ignored, resume runs exactly what is missing."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from stratgraph_cli.bench.results import ResultsWriter, read_results, run_record
from stratgraph_cli.errors import InputError
from stratgraph_cli.planning.protocol import RunResult

from bench_data import GOOD, run

#: A cheap sitting: the panda box problem with a 50 ms limit per run (most runs time out fast).
CHEAP = ("--timeout", "0.05")


def _result(seed: int) -> RunResult:
    return RunResult("tiny", "tdcsp-rrt", seed, 0.1, 3, True, True, "", "ok", 0.05)


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_each_run_is_one_line_and_reads_back(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path, fresh=True) as writer:
        writer.write(run_record("k0", "h", _result(0)))
        writer.write(run_record("k1", "h", _result(1)))
    assert len(path.read_text().splitlines()) == 2
    stored = read_results(path)
    assert list(stored.runs) == ["k0", "k1"] and stored.runs["k1"]["run"]["seed"] == 1
    assert stored.versions and all(line["hash"] == "h" for line in stored.runs.values())


def test_a_torn_last_line_is_ignored_and_cut_before_the_next_append(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path, fresh=True) as writer:
        writer.write(run_record("k0", "h", _result(0)))
    whole = path.read_text()
    path.write_text(whole + whole[: len(whole) // 2])  # a crash in the middle of the second line
    assert list(read_results(path).runs) == ["k0"]
    with ResultsWriter(path) as writer:
        writer.write(run_record("k1", "h", _result(1)))
    assert list(read_results(path).runs) == ["k0", "k1"]
    assert len(path.read_text().splitlines()) == 2


def test_a_damaged_line_in_the_middle_is_an_input_error_naming_the_line(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path, fresh=True) as writer:
        writer.write(run_record("k0", "h", _result(0)))
    path.write_text(path.read_text() + "{not json\n" + path.read_text())
    with pytest.raises(InputError, match=r"r\.jsonl:2: not a results record"):
        read_results(path)


def test_a_run_written_twice_counts_once(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path, fresh=True) as writer:
        writer.write(run_record("k0", "h", _result(0)))
        writer.write(run_record("k0", "h", _result(0)))
    assert len(read_results(path).runs) == 1


def test_unwritable_outputs_are_found_before_any_run(write_experiment, tmp_path):
    started = time.monotonic()
    result = run("bench", write_experiment(GOOD), "-o", tmp_path / "no" / "such" / "b.json")
    assert result.exit_code == 2 and "cannot write" in result.output and "no folder" in result.output
    assert not (tmp_path / "no").exists() and time.monotonic() - started < 5.0
    (tmp_path / "md").mkdir()
    result = run("bench", write_experiment(GOOD), "--markdown", tmp_path / "md")
    assert result.exit_code == 2 and "is a folder" in result.output


@pytest.mark.parametrize("where, cause", [("/sys/x.jsonl", "Permission denied"),
                                          ("/proc/x.jsonl", "No such file or directory")])
def test_a_results_file_that_cannot_be_created_is_one_line_before_planning(write_experiment, tmp_path,
                                                                        monkeypatch, where, cause):
    monkeypatch.chdir(tmp_path)  # os.access says yes to root in /sys and /proc: the file is really tried
    started = time.monotonic()
    result = run("bench", write_experiment(GOOD), "--runs", 1, "--timeout", 1, "--results", where)
    assert result.exit_code == 2, result.output
    assert result.output.strip().splitlines() == [f"stratgraph: error: {where}: cannot write: {cause}"] or \
        result.output.strip().splitlines() == [f"stratgraph: error: {where}: cannot write: permission denied"]
    assert "Traceback" not in result.output and "results:" not in result.output  # nothing planned
    assert not Path(where).exists() and time.monotonic() - started < 5.0


def test_the_results_writer_raises_a_one_line_input_error(tmp_path):
    for where in (Path("/proc/x.jsonl"), tmp_path):
        with pytest.raises(InputError, match="cannot write the results file") as caught:
            ResultsWriter(where, fresh=True)
        assert str(caught.value).startswith(f"{where}: ") and "\n" not in str(caught.value)


def test_probing_a_new_results_file_leaves_no_file(tmp_path):
    result = run("bench", "no-such-experiment", "--results", tmp_path / "r.jsonl")
    assert result.exit_code == 2 and "no-such-experiment" in result.output  # refused after the probe
    assert not (tmp_path / "r.jsonl").exists()


def _wait_for_runs(path: Path, count: int, process: subprocess.Popen, limit: float = 60.0) -> None:
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        if path.is_file() and path.read_text().count('"type":"run"') >= count:
            return
        assert process.poll() is None, "the bench ended before it could be interrupted"
        time.sleep(0.05)
    raise AssertionError(f"fewer than {count} runs in {limit} s")


def test_resuming_a_killed_100_run_bench_runs_exactly_the_missing_runs(write_experiment, tmp_path):
    experiment = write_experiment(GOOD)
    results = tmp_path / "r.jsonl"
    command = [sys.executable, "-m", "stratgraph_cli", "bench", str(experiment), "--runs", "100", *CHEAP,
               "--results", str(results)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        _wait_for_runs(results, 20, process)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the bench and its worker, mid-run
        process.wait()
    before = read_results(results)
    done_before = set(before.runs)
    assert len(before.planned) == 100 and 20 <= len(done_before) < 100

    md = tmp_path / "b.md"
    report = run("bench", "--report", results, "--markdown", md)
    assert report.exit_code == 0, report.output
    assert f"**Incomplete:** {len(done_before)} of 100 runs" in md.read_text()

    resumed = run("bench", "--resume", results)  # the recorded experiments and options
    assert resumed.exit_code == 0, resumed.output
    lines = _lines(results)
    last_sitting = max(i for i, line in enumerate(lines) if line["type"] == "bench")
    new = [line["key"] for line in lines[last_sitting:] if line["type"] == "run"]
    assert sorted(new) == sorted(set(before.planned) - done_before)  # exactly the missing ones, once each
    keys = [line["key"] for line in lines if line["type"] == "run"]
    assert len(keys) == len(set(keys)) == 100
    after = read_results(results)
    assert after.complete and set(after.runs) == set(after.planned) == set(before.planned)

    whole = tmp_path / "whole.md"
    assert run("bench", "--report", results, "--markdown", whole).exit_code == 0
    assert "Incomplete" not in whole.read_text() and "| tiny |" in whole.read_text()


def test_resume_after_the_experiment_changed_runs_everything_again(write_experiment, tmp_path):
    experiment = write_experiment(GOOD)
    results = tmp_path / "r.jsonl"
    assert run("bench", experiment, "--runs", "2", *CHEAP, "--results", results).exit_code == 0
    first = set(read_results(results).runs)
    source = Path(experiment.read_text().split("file: ")[1].split(",")[0])
    copy = tmp_path / "panda_constrained.sg"
    copy.write_text(source.read_text() + "\n# changed\n")
    experiment.write_text(experiment.read_text().replace(str(source), str(copy)))
    assert run("bench", experiment, "--runs", "2", *CHEAP, "--resume", results).exit_code == 0
    stored = read_results(results)
    assert len(stored.runs) == 4 and not first & set(stored.planned)


def test_resume_refuses_a_recorded_sitting_whose_options_were_edited_into_nonsense(write_experiment, tmp_path):
    experiment = write_experiment(GOOD)
    results = tmp_path / "r.jsonl"
    assert run("bench", experiment, "--runs", "1", *CHEAP, "--results", results).exit_code == 0
    lines = _lines(results)
    for key, value in (("seed", -4), ("seed", "x"), ("runs", "3"), ("selectors", [1]), ("planner", ["rrt"]),
                       ("planner", "prm")):
        edited = [dict(line, settings={**line["settings"], key: value}) if line["type"] == "bench" else line
                  for line in lines]
        results.write_text("".join(json.dumps(line) + "\n" for line in edited))
        resumed = run("bench", "--resume", results)
        assert resumed.exit_code == 2, resumed.output
        assert f"the recorded sitting's `{key}` is not valid ({value!r})" in resumed.output


def test_planner_runs_only_the_planner_named_and_a_resume_keeps_to_it(write_experiment, tmp_path):
    experiment = write_experiment(GOOD.replace("planners: [tdcsp-rrt]", "planners: [tdcsp-rrt, rrt]"))
    results = tmp_path / "r.jsonl"
    first = run("bench", experiment, "--runs", "2", *CHEAP, "--planner", "tdcsp-rrt", "--results", results)
    assert first.exit_code == 0, first.output
    planners = {line["run"]["planner"] for line in _lines(results) if line["type"] == "run"}
    assert planners == {"tdcsp-rrt"} and len(read_results(results).planned) == 2
    resumed = run("bench", "--resume", results)  # the recorded sitting: still without the baseline
    assert resumed.exit_code == 0, resumed.output
    assert len(read_results(results).planned) == 2 and read_results(results).complete
    both = run("bench", experiment, "--runs", "2", *CHEAP, "--resume", results)  # named again: both planners
    assert both.exit_code == 0, both.output
    assert {line["run"]["planner"] for line in _lines(results) if line["type"] == "run"} == {"tdcsp-rrt", "rrt"}


def test_planner_refuses_an_unknown_name_and_one_no_experiment_runs(write_experiment):
    unknown = run("bench", write_experiment(GOOD), "--planner", "prm")
    assert unknown.exit_code == 2 and "--planner: expected one of tdcsp-rrt, rrt, got 'prm'" in unknown.output
    absent = run("bench", write_experiment(GOOD), "--planner", "rrt")  # GOOD runs tdcsp-rrt only
    assert absent.exit_code == 2 and "no experiment chosen runs it" in absent.output


def test_a_negative_seed_is_a_usage_error():
    result = run("bench", "D2.1", "--seed", "-1")
    assert result.exit_code == 2 and "-1 is not in the range x>=0" in result.output


def test_report_takes_no_experiments(tmp_path):
    result = run("bench", "D2.1", "--report", tmp_path / "r.jsonl")
    assert result.exit_code == 2 and "--report" in result.output


def test_ctrl_c_writes_the_report_of_the_finished_runs_marked_incomplete(write_experiment, tmp_path):
    results, md = tmp_path / "r.jsonl", tmp_path / "b.md"
    command = [sys.executable, "-m", "stratgraph_cli", "bench", str(write_experiment(GOOD)), "--runs", "100", *CHEAP,
               "--results", str(results), "--markdown", str(md)]
    # Ctrl-C as at a terminal: a shell starts background jobs with SIGINT ignored, which a
    # child inherits (Python then never raises KeyboardInterrupt), so the bench gets it back
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_runs(results, 5, process)
        os.killpg(process.pid, signal.SIGINT)  # Ctrl-C at a terminal reaches the whole group
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    assert process.returncode == 130, err.decode()
    done = len(read_results(results).runs)
    assert 5 <= done < 100
    assert md.read_text().startswith(f"> **Incomplete:** {done} of 100 runs")
    assert f"stratgraph bench --resume {results}" in err.decode()
