"""``-o -`` is standard output: the bytes ``-o FILE`` writes, and nothing else on stdout
(summaries, tables and ``wrote`` lines go to stderr or are left out); an output that
cannot be stdout refuses ``-`` in one line with exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app

POUR_IN = resources.strategies_dir() / "pour_in.sg"
PLAN = ("plan", POUR_IN, "-n", "PourIn", "--robot", "panda", "--seed", "0", "--timeout", "30")
TINY = """\
name: tiny
title: a tiny experiment
kind: peer
strategy: {{file: {strategy}, name: PandaBox}}
robot: panda
scene: panda_constrained.yaml
timeout: 5
runs: 1
planners: [tdcsp-rrt]
"""


def run(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(autouse=True)
def in_tmp(tmp_path, monkeypatch):
    """Every command runs in an empty folder: a file named ``-`` would be found there."""
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    assert not (tmp_path / "-").exists(), "-o - wrote a file named -"


@pytest.fixture(scope="module")
def planned(tmp_path_factory) -> tuple[Path, object]:
    """PourIn planned with seed 0 into a file, and the same plan made with ``-o -``."""
    path = tmp_path_factory.mktemp("plan") / "pour_in.traj.json"
    to_file = run(*PLAN, "-o", path, "-q")
    assert to_file.exit_code == 0, to_file.output
    return path, run(*PLAN, "-o", "-")


def test_plan_to_stdout_writes_the_trajectory_a_file_gets_and_its_summary_on_stderr(planned):
    path, result = planned
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout_bytes) == json.loads(path.read_bytes())
    assert result.stdout_bytes == path.read_bytes()  # the same seed plans the same trajectory
    assert "solved" in result.stderr and "stdout" in result.stderr  # the table, on stderr


def test_render_to_stdout_writes_svg():
    result = run("render", POUR_IN, "-o", "-")
    assert result.exit_code == 0, result.output
    assert result.stdout_bytes.lstrip().startswith((b"<?xml", b"<svg"))
    assert b"</svg>" in result.stdout_bytes and "wrote" not in result.stderr


def test_export_to_stdout_writes_csv_as_a_csv_file_gets(planned, in_tmp):
    path, _ = planned
    assert run("export", path, "-o", in_tmp / "t.csv", "-q").exit_code == 0
    result = run("export", path, "-o", "-")
    assert result.exit_code == 0, result.output
    assert result.stdout_bytes == (in_tmp / "t.csv").read_bytes()
    assert result.stdout.startswith("time,panda_joint1,")


def test_verify_writes_its_json_report_to_stdout(planned, in_tmp):
    path, _ = planned
    to_file = run("verify", path, POUR_IN, "--format", "json", "-o", in_tmp / "report.json")
    result = run("verify", path, POUR_IN, "--format", "json", "-o", "-")
    assert result.exit_code == to_file.exit_code == 0, result.output
    assert result.stdout_bytes == (in_tmp / "report.json").read_bytes()
    assert json.loads(result.stdout)["format"] == "stratgraph.verify/1" and result.stderr == ""


def test_check_writes_its_json_report_to_stdout_and_its_count_on_stderr(in_tmp):
    broken = in_tmp / "broken.sg"
    broken.write_text("strategy Broken() {\n    start s\n    s -> t [0 s, 1 s]\n}\n")
    to_file = run("check", broken, "--format", "json", "-o", in_tmp / "d.json")
    result = run("check", broken, "--format", "json", "-o", "-")
    assert result.exit_code == to_file.exit_code == 1
    assert result.stdout_bytes == (in_tmp / "d.json").read_bytes() and json.loads(result.stdout)
    assert "wrote" not in result.stderr


def test_a_report_to_stdout_keeps_the_default_format_of_a_file_without_suffix(in_tmp):
    # `-` has no suffix: text, as for -o pieces.txt (json only when -o names a .json file)
    assert run("lower", POUR_IN, "-o", in_tmp / "tdcsp.txt").exit_code == 0
    result = run("lower", POUR_IN, "-o", "-")
    assert result.exit_code == 0 and result.stderr == ""
    assert result.stdout_bytes == (in_tmp / "tdcsp.txt").read_bytes()
    assert json.loads(run("lower", POUR_IN, "--format", "json", "-o", "-").stdout)["format"] == "stratgraph.tdcsp/1"


def test_bench_to_stdout_writes_only_the_json_report_the_table_goes_to_stderr(in_tmp):
    experiment = in_tmp / "tiny.yaml"
    experiment.write_text(TINY.format(strategy=resources.experiments_dir() / "panda_constrained.sg"))
    result = run("bench", experiment, "--timeout", "0.05", "-o", "-")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["format"].startswith("stratgraph.bench/")
    assert "stratgraph bench (measured" in result.stderr
    assert (in_tmp / "bench-results.jsonl").is_file() and not (in_tmp / "-.jsonl").exists()


@pytest.mark.parametrize("args, says", [
    (("bench", "D2.1", "--runs", "1", "--timeout", "0.05", "--results", "-"), "--results -: the results file is appended to"),
    (("bench", "--resume", "-"), "--resume -: the results file is appended to"),
    (("bench", "--report", "r.jsonl", "--markdown", "-"), "--markdown -: stdout carries the report"),
    (("simulate", POUR_IN, "-r", "panda", "--record", "-"), "--record -: a trial's recording is an MCAP file"),
])
def test_an_output_that_cannot_be_stdout_refuses_dash_in_one_line(args, says):
    result = run(*args)
    assert result.exit_code == 2, result.output
    assert result.stdout == "" and "Traceback" not in result.stderr
    [line] = result.stderr.splitlines()
    assert line.startswith(f"stratgraph: error: {says}") and line.endswith("; give a file")


def test_write_output_writes_bytes_to_stdout_unchanged(capsysbinary, tmp_path):
    from stratgraph_cli.cli.options import is_stdout, write_output

    assert is_stdout("-") and is_stdout(Path("-")) and not is_stdout(tmp_path / "-") and not is_stdout(None)
    write_output("-", b"\x00\xff binary\n")
    write_output("-", "text é\n")
    assert capsysbinary.readouterr().out == b"\x00\xff binary\ntext \xc3\xa9\n"
    write_output(tmp_path / "f", "to a file")
    assert (tmp_path / "f").read_text() == "to a file" and capsysbinary.readouterr().out == b""
