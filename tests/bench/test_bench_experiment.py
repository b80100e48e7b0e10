"""Experiment files: the shipped rows load and validate; bad files fail with one line."""

from __future__ import annotations

import pytest

from stratgraph_cli.bench.experiment import available_experiments, load_experiment, resolve_experiments
from stratgraph_cli.errors import InputError

from bench_data import GOOD, run

TABLE_II = {"A": (5.3, 90), "B": (6.2, 98), "C": (2.7, 100), "D1": (3.7, 95), "D2.1": (1.12, 99),
            "D2.2": (3.0, 98), "D2.3": (9.8, 33), "D3": (2.2, 100)}


def test_every_row_of_table_ii_ships_with_the_papers_numbers():
    loaded = {e.name: e for e in resolve_experiments([])}
    for name, (median, success) in TABLE_II.items():
        paper = loaded[name].paper["tdcsp-rrt"]
        assert (paper.median, paper.success) == (median, success), name
        assert loaded[name].strategy_file.is_file() and loaded[name].scene.is_file()
        assert loaded[name].planners == ("tdcsp-rrt", "rrt")
    assert loaded["D2.3"].paper["rrt"].at_least and loaded["D2.3"].paper["rrt"].median == 20
    assert loaded["D1"].paper["rrt"].median == 5.8 and not loaded["D1"].paper["rrt"].at_least
    assert loaded["A"].paper["rrt"].median is None and loaded["A"].paper["rrt"].median_text() == "-"


def test_generalisation_rows_name_robots_the_strategies_were_not_written_for():
    loaded = {e.name: e for e in resolve_experiments([])}
    assert loaded["G-baxter-pour-in"].robot == "baxter" and loaded["G-baxter-pour-in"].goal_success == 90
    assert loaded["G-panda-force-grasp"].robot == "panda"
    assert loaded["G-panda-force-grasp"].strategy_file.name == "force_grasp.sg"


def test_default_selection_leaves_out_the_peer_suite_which_loads_by_name():
    names = {e.name for e in resolve_experiments([])}
    assert not any(n.startswith("panda-") for n in names)
    suite = resolve_experiments(["panda-box", "panda-plane", "panda-line", "panda-orientation"])
    assert [e.kind for e in suite] == ["peer"] * 4
    assert set(available_experiments()) >= names | {"panda-box"}


def test_an_experiment_loads_by_path(write_experiment):
    e = resolve_experiments([str(write_experiment(GOOD))])[0]
    assert (e.name, e.runs, e.timeout, e.robot) == ("tiny", 1, 5.0, "panda")
    assert e.scene.name == "panda_constrained.yaml"  # found among the shipped scenes


@pytest.mark.parametrize("change, message", [
    (("runs: 1", "runs: 0"), "`runs` must be a positive integer"),
    (("timeout: 5", "timeout: fast"), "`timeout` must be a number"),
    (("robot: panda\n", ""), "missing field `robot`"),
    (("scene: panda_constrained.yaml", "scene: nowhere.yaml"), "`scene`: no file 'nowhere.yaml'"),
    (("planners: [tdcsp-rrt]", "planners: [prm]"), "`planners` must be a list of"),
    (("kind: peer", "kind: race"), "`kind` must be one of"),
    (("title:", "tilte:"), "unknown field `tilte`"),
    (("runs: 1", "runs: 1\npaper: {tdcsp-rrt: {median: soon}}"), "`paper.tdcsp-rrt.median` must be a number"),
    (("runs: 1", "runs: 1\npaper: {tdcsp-rrt: {success: 120}}"), "must be a percentage"),
    (("name: tiny", "name: [a, b]"), "`name` must be a word"),
    (("runs: 1", "runs: 1\n  bad: [indent"), "not valid YAML"),
])
def test_bad_experiment_files_fail_with_one_line_naming_the_file(write_experiment, change, message):
    path = write_experiment(GOOD.replace(*change))
    with pytest.raises(InputError) as info:
        load_experiment(path)
    text = str(info.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


def test_bad_experiment_file_through_the_cli_exits_2_with_one_line(write_experiment):
    path = write_experiment(GOOD.replace("runs: 1", "runs: -3"))
    result = run("bench", path)
    assert result.exit_code == 2
    assert result.output.strip().count("\n") == 0 and "`runs` must be a positive integer" in result.output
    assert "Traceback" not in result.output


def test_unknown_experiment_name_lists_the_known_ones():
    result = run("bench", "Z9")
    assert result.exit_code == 2 and "no experiment of that name" in result.output and "D2.1" in result.output


@pytest.mark.parametrize("args, message", [
    (["--runs", "0"], "--runs"), (["--jobs", "0"], "--jobs"), (["--timeout", "-1"], "--timeout"),
    (["--peer", "moveit"], "--peer"), (["--ompl-range", "0"], "--ompl-range"),
])
def test_bad_options_exit_2(args, message):
    result = run("bench", "D2.1", *args)
    assert result.exit_code == 2 and message in result.output
