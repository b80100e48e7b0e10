"""Fuzzing the JSON and MCAP inputs: temporal problems, trajectories and recordings.

Properties: reading only ever raises the input's one-line InputError; ``tcsp`` and
``verify`` on any of them exit 0, 1 or 2 without a traceback, within the watchdogs
(30 s, 2 GiB of address space).
"""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import given

from fuzz_cli import CLI, IN_PROCESS, assert_clean, run_stratgraph
from fuzz_inputs import demo_recording, mcap_bytes, panda_trajectory, tcsp_json, trajectory_json
from stratgraph_cli.bench import results
from stratgraph_cli.bench.results import read_results
from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.formats.trajectory import MAX_TRAJECTORY_BYTES, load_trajectory
from stratgraph_cli.lang.compiler import MAX_SOURCE_BYTES
from stratgraph_cli.problem.recorded import pick_ups_from
from stratgraph_cli.resources import strategies_dir
from stratgraph_cli.temporal.problem import TemporalProblem

BASE_TRAJECTORY = panda_trajectory()
RECORDING = demo_recording()
POUR_IN = strategies_dir() / "pour_in.sg"


def write(tmp_path_factory, name: str, data: str | bytes):
    path = tmp_path_factory.mktemp("fuzz") / name
    path.write_bytes(data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data)
    return path


def assert_one_line(exc: BaseException) -> None:
    assert "\n" not in str(exc) and len(str(exc)) <= 600, str(exc)[:2000]


@IN_PROCESS
@given(tcsp_json())
def test_a_hostile_temporal_problem_is_an_input_error_or_reads(tmp_path_factory, text):
    try:
        TemporalProblem.load_json(write(tmp_path_factory, "problem.json", text))
    except InputError as exc:
        assert_one_line(exc)


@IN_PROCESS
@given(trajectory_json(BASE_TRAJECTORY))
def test_a_hostile_trajectory_is_an_input_error_or_reads(tmp_path_factory, text):
    try:
        load_trajectory(write(tmp_path_factory, "trajectory.json", text))
    except InputError as exc:
        assert_one_line(exc)


@IN_PROCESS
@given(mcap_bytes(RECORDING))
def test_a_corrupted_recording_is_an_input_error_or_reads(tmp_path_factory, data):
    try:
        read_recording(write(tmp_path_factory, "demo.mcap", data))
    except InputError as exc:
        assert_one_line(exc)


@CLI
@given(tcsp_json())
def test_tcsp_exits_cleanly(tmp_path_factory, text):
    assert_clean(run_stratgraph("tcsp", write(tmp_path_factory, "problem.json", text), "--timeout", "5"))


@CLI
@given(trajectory_json(BASE_TRAJECTORY))
def test_verify_of_a_hostile_trajectory_exits_cleanly(tmp_path_factory, text):
    assert_clean(run_stratgraph("verify", write(tmp_path_factory, "trajectory.json", text), POUR_IN))


@CLI
@given(mcap_bytes(RECORDING))
def test_verify_of_a_corrupted_recording_exits_cleanly(tmp_path_factory, data):
    assert_clean(run_stratgraph("verify", write(tmp_path_factory, "demo.mcap", data), POUR_IN))


def test_the_unedited_trajectory_reads(tmp_path):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(BASE_TRAJECTORY))
    assert load_trajectory(path).joint_names[0] == "panda_joint1"


@pytest.mark.parametrize("extra_time", [1e7])
def test_verify_refuses_a_far_future_sample_within_the_watchdogs(tmp_path, extra_time):
    document = json.loads(json.dumps(BASE_TRAJECTORY))
    document["times"].append(extra_time)
    document["positions"].append(document["positions"][-1])
    path = tmp_path / "t.json"
    path.write_text(json.dumps(document))
    run = run_stratgraph("verify", path, POUR_IN)
    assert_clean(run)
    assert run.code == 2 and "limit" in run.stderr


@pytest.mark.parametrize("hostile", ["9" * 5000, "[" * 100_000 + "]" * 100_000])
def test_a_trajectory_with_a_huge_number_or_deep_nesting_is_not_json(tmp_path, hostile):
    # found by the harness: a ValueError and a RecursionError traceback
    path = tmp_path / "t.json"
    path.write_text(json.dumps(BASE_TRAJECTORY).replace('"seed": 0', f'"seed": {hostile}'))
    with pytest.raises(InputError, match="not JSON"):
        load_trajectory(path)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_trajectory_over_the_size_limit_is_refused_in_one_line(tmp_path):
    # a link to /dev/zero ended `verify` in a MemoryError traceback; a huge file was read whole
    zero, sparse = tmp_path / "zero.json", tmp_path / "sparse.json"
    zero.symlink_to("/dev/zero")
    sparse.touch()
    os.truncate(sparse, MAX_TRAJECTORY_BYTES + 1)
    pour_in = strategies_dir() / "pour_in.sg"
    for path, cause in ((zero, "more than 268435456 bytes"), (sparse, "268435457 bytes, over the limit of 268435456")):
        run = run_stratgraph("verify", path, pour_in, cwd=tmp_path)
        assert_clean(run)
        assert run.code == 2 and f"{path.name}: {cause}" in run.stderr, run.stderr


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
@pytest.mark.parametrize("command", [("plan",), ("render", "-o", "out.svg")])
def test_a_strategy_file_without_end_is_refused_in_one_line(tmp_path, command):
    # a link to /dev/zero ended `plan` and `render` in a MemoryError traceback
    zero = tmp_path / "zero.sg"
    zero.symlink_to("/dev/zero")
    run = run_stratgraph(command[0], zero, *command[1:], cwd=tmp_path)
    assert_clean(run)
    assert run.code == 2 and f"zero.sg: more than {MAX_SOURCE_BYTES} bytes" in run.stderr, run.stderr


@pytest.mark.parametrize("hostile", ["9" * 5000, "[" * 100_000 + "]" * 100_000])
def test_a_results_line_with_a_huge_number_or_deep_nesting_is_a_damaged_line(tmp_path, hostile):
    # a RecursionError traceback from `bench --resume` before
    path = tmp_path / "r.jsonl"
    path.write_text(f'{{"type": "run", "key": {hostile}}}\n')
    with pytest.raises(InputError, match=r"r\.jsonl:1: not a results record") as error:
        read_results(path)
    assert_one_line(error.value)
    run = run_stratgraph("bench", "A", "--runs", "1", "--resume", path, cwd=tmp_path)
    assert_clean(run)
    assert run.code == 2 and "r.jsonl:1: not a results record" in run.stderr


@pytest.mark.parametrize("hostile", ["9" * 5000, "[" * 100_000 + "]" * 100_000])
def test_recorded_pick_ups_with_a_huge_number_or_deep_nesting_are_not_json(hostile):
    with pytest.raises(InputError, match="metadata pick_ups: not JSON"):
        pick_ups_from({"pick_ups": hostile}, "demo.mcap")


def test_a_results_line_longer_than_the_limit_is_refused_without_reading_it_whole(tmp_path, monkeypatch):
    # before, a line was read whole however long (a file of one 2 GB line: 2 GB of memory)
    path = tmp_path / "r.jsonl"
    path.write_text('{"type": "run", "key": "' + "k" * (results.MAX_LINE + 10) + '"}\n')
    run = run_stratgraph("bench", "--report", path, cwd=tmp_path)
    assert_clean(run)
    assert run.code == 2 and f"r.jsonl:1: a line of more than {results.MAX_LINE} characters" in run.stderr
    monkeypatch.setattr(results, "MAX_LINE", 100)
    read = []
    monkeypatch.setattr(results, "_read_line", lambda out, p, number, line: read.append(len(line)))
    path.write_text("{}\n" + "x" * 1000 + "\n")
    with pytest.raises(InputError, match=r"r\.jsonl:2: a line of more than 100 characters") as error:
        read_results(path)
    assert_one_line(error.value)
    assert read == [3]  # the first line was parsed, the second refused before it was


@pytest.mark.parametrize("field, value", [("time", "fast"), ("seed", True), ("verified", "yes"), ("cpu_time", [1]),
                                          ("cpu_time", True), ("nodes", 2.5), ("failure", 3)])
def test_a_run_record_whose_field_has_another_type_is_a_damaged_record(tmp_path, field, value):
    # a TypeError traceback from `bench --report` before (a string among the times to sort)
    fields = {"experiment": "A", "planner": "tdcsp-rrt", "seed": 0, "time": 1.5, "iterations": 10, "solved": True,
              "verified": True, "reason": "", "status": "ok", "cpu_time": 1.4}
    good = {"type": "run", "key": "k0", "hash": "h", "version": "1", "run": fields}
    bad = {**good, "key": "k1", "run": {**fields, field: value}}
    path = tmp_path / "r.jsonl"
    path.write_text(json.dumps(good) + "\n")
    assert len(read_results(path).runs) == 1  # the same record with its own types is read
    path.write_text(json.dumps(good) + "\n" + json.dumps(bad) + "\n")
    with pytest.raises(InputError, match=rf"r\.jsonl:2: a damaged run record \(ValueError: its {field} is") as error:
        read_results(path)
    assert_one_line(error.value)
    run = run_stratgraph("bench", "--report", path, cwd=tmp_path)
    assert_clean(run)
    assert run.code == 2 and "r.jsonl:2: a damaged run record" in run.stderr


@pytest.mark.parametrize("record", ['{"type": "experiment", "hash": "h", "experiment": 5}',
                                    '{"type": "run", "key": "k", "hash": "h", "version": "1", "run": [1]}'])
def test_a_results_record_with_a_field_of_another_shape_is_a_damaged_record(tmp_path, record):
    # an AttributeError traceback from `bench --resume` before
    path = tmp_path / "r.jsonl"
    path.write_text(record + "\n")
    with pytest.raises(InputError, match=r"r\.jsonl:1: a damaged (experiment|run) record") as error:
        read_results(path)
    assert_one_line(error.value)
