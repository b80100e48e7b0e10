"""The check, fmt and lower commands through typer's runner: output and exit codes."""

from __future__ import annotations

import json

import pytest

from stratgraph_cli.cli.app import app
from stratgraph_cli.resources import strategies_dir

GOOD = "strategy A() {\n    start s\n    target t\n    s -> t [0 s, 5 s]\n}\n"
BAD = "strategy A() {\n    start s\n    target t\n    s -> x [0 s, 5 s]\n}\n"


def test_check_clean_library_exits_0(runner):
    result = runner.invoke(app, ["check", str(strategies_dir().parent)])
    assert result.exit_code == 0, result.output
    assert "0 error(s)" in result.output


def test_check_of_a_folder_without_strategies_warns_and_exits_0(runner, tmp_path):
    result = runner.invoke(app, ["check", str(tmp_path)])
    assert result.exit_code == 0
    assert f"warning: no strategy (.sg) or object (.yaml) files in {tmp_path}" in result.output


def test_check_reports_errors_with_source_and_caret_and_exits_1(runner, write):
    path = write("bad.sg", BAD)
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert f"{path}:4:10: error[E108]: node 'x' is not declared" in result.output
    assert "   4 |     s -> x [0 s, 5 s]" in result.output
    assert "\n" + " " * 16 + "^\n" in result.output


def _excerpt_and_caret(output: str, path) -> tuple[str, str]:
    """The source line and the caret line under the first diagnostic of ``path``."""
    lines = output.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith(f"{path}:"))
    return lines[at + 1], lines[at + 2]


def test_check_cuts_a_long_line_to_a_window_with_the_caret_under_the_error(runner, write):
    pad = "a" * 3000
    line = "strategy A() { start s target t node " + pad + " s -> x [0 s, 5 s] node b" + pad + " }"
    path = write("long.sg", line + "\n")
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert f"{path}:1:{line.index(' x ') + 2}: error[E108]: node 'x' is not declared" in result.output
    source, caret = _excerpt_and_caret(result.output, path)
    assert source.startswith("   1 | …") and source.endswith("…")
    assert len(source) <= 130 and len(caret) <= 130
    assert caret.strip() == "^" and source[caret.index("^")] == "x"
    assert source[:caret.index("^") + 1].endswith("a s -> x")
    assert len(result.output) < 1000


def test_check_a_long_token_at_the_end_of_a_line_keeps_the_caret_inside_the_window(runner, write):
    path = write("long.sg", "strategy A() { start s target t {" + "x" * 200_000 + "} }\n")
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1 and "error[E001]" in result.output
    source, caret = _excerpt_and_caret(result.output, path)
    assert source.startswith("   1 | …") and not source.endswith("…")
    assert source[caret.index("^")] == "}" and caret.count("^") == 1
    assert len(result.output) < 1000


def test_check_a_short_line_is_shown_whole(runner, write):
    line = "strategy A() { start s target t s -> x [0 s, 5 s] }"
    path = write("short.sg", line + "\n")
    source, caret = _excerpt_and_caret(runner.invoke(app, ["check", str(path)]).output, path)
    assert source == "   1 | " + line
    assert caret == " " * (len("   1 | ") + line.index("x")) + "^"


def test_check_walks_folders_for_strategies_and_object_files(runner, write):
    write("lib/a.sg", GOOD)
    write("lib/sub/b.sg", BAD)
    write("lib/objects/broken.yaml", "name: Broken\n")
    write("lib/robot.yaml", "urdf: x.urdf\n")  # not an object file: ignored in a folder walk
    result = runner.invoke(app, ["check", "--format", "json", str(write("lib/a.sg", GOOD).parent)])
    assert result.exit_code == 1
    found = json.loads(result.stdout)
    assert {d["code"] for d in found} >= {"E108"}
    assert any(d["path"].endswith("broken.yaml") and d["code"].startswith("K") for d in found)
    assert not any(d["path"].endswith("robot.yaml") for d in found)


def test_check_github_format_writes_annotations(runner, write):
    path = write("bad.sg", BAD)
    result = runner.invoke(app, ["check", "--format", "github", str(path)])
    assert result.exit_code == 1
    assert result.stdout.strip() == (f"::error file={path},line=4,col=10,endLine=4,endColumn=11,title=E108::"
                                     "[E108] node 'x' is not declared")


def test_warnings_fail_only_with_strict(runner, write):
    path = write("empty.sg", "# nothing here\n")
    assert runner.invoke(app, ["check", str(path)]).exit_code == 0
    assert runner.invoke(app, ["check", "--strict", str(path)]).exit_code == 1


def test_check_missing_path_and_bad_option_exit_2(runner, tmp_path):
    result = runner.invoke(app, ["check", str(tmp_path / "nope.sg")])
    assert result.exit_code == 2 and "no such file" in result.output
    assert runner.invoke(app, ["check", "--format", "xml", str(tmp_path)]).exit_code == 2
    assert runner.invoke(app, ["check"]).exit_code == 2


def test_check_survives_binary_and_non_utf8_files(runner, write):
    write("b/bin.sg", bytes(range(256)))
    write("b/latin.sg", "strategy Ä() {}".encode("latin-1"))
    result = runner.invoke(app, ["check", str(write("b/x.sg", GOOD).parent)])
    assert result.exit_code == 1
    assert "E004" in result.output and "Traceback" not in result.output


def test_fmt_rewrites_in_place_and_check_mode_exits_1(runner, write):
    path = write("a.sg", "strategy A(){start s target t s->t[0 s,5 s]}")
    result = runner.invoke(app, ["fmt", "--check", str(path)])
    assert result.exit_code == 1 and "would reformat" in result.output
    assert path.read_text() == "strategy A(){start s target t s->t[0 s,5 s]}"
    result = runner.invoke(app, ["fmt", str(path)])
    assert result.exit_code == 0
    assert path.read_text() == GOOD
    assert runner.invoke(app, ["fmt", "--check", str(path)]).exit_code == 0


def test_fmt_diff_prints_a_unified_diff_without_writing(runner, write):
    path = write("a.sg", "strategy A(){start s target t s->t[0 s,5 s]}\n")
    result = runner.invoke(app, ["fmt", "--diff", str(path)])
    assert result.exit_code == 0
    assert "-strategy A(){start s" in result.stdout and "+    s -> t [0 s, 5 s]" in result.stdout
    assert path.read_text().startswith("strategy A(){")


def test_fmt_stdin_to_stdout(runner):
    result = runner.invoke(app, ["fmt", "-"], input="strategy A(){start s target t s->t[0 s,5 s]}")
    assert result.exit_code == 0 and result.stdout == GOOD
    assert runner.invoke(app, ["fmt", "--check", "-"], input=GOOD).exit_code == 0
    assert runner.invoke(app, ["fmt", "--check", "-"], input="strategy A(){start s target t s->t}").exit_code == 1


def test_fmt_reports_syntax_errors_and_leaves_the_file(runner, write):
    path = write("a.sg", "strategy A( {\n")
    result = runner.invoke(app, ["fmt", str(path)])
    assert result.exit_code == 1 and "E001" in result.output
    assert path.read_text() == "strategy A( {\n"


def test_fmt_refuses_a_file_over_the_size_limit_formats_the_rest_and_exits_2(runner, write, monkeypatch):
    from stratgraph_cli.lang import compiler
    monkeypatch.setattr(compiler, "MAX_SOURCE_BYTES", 200)
    big, ugly = write("lib/big.sg", GOOD + "// padding\n" * 30), write("lib/ugly.sg", "strategy A(){start s target t s->t[0 s,5 s]}")
    result = runner.invoke(app, ["fmt", str(big.parent)])
    assert result.exit_code == 2, result.output
    assert f"big.sg: {big.stat().st_size} bytes, over the limit of 200 bytes" in result.output
    assert ugly.read_text() == GOOD  # the other file is still formatted
    result = runner.invoke(app, ["fmt", "-"], input=GOOD + " " * 200)
    assert result.exit_code == 2 and "<stdin>: more than 200 bytes" in result.output


def test_lower_json_is_the_tdcsp(runner):
    result = runner.invoke(app, ["lower", str(strategies_dir() / "pour_in.sg"), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["format"] == "stratgraph.tdcsp/1" and data["strategy"] == "PourIn"
    assert "above.out" in data["variables"]
    result = runner.invoke(app, ["lower", str(strategies_dir() / "pour_in.sg"), "-n", "BringOver"])
    assert result.exit_code == 0 and result.stdout.startswith("strategy BringOver:")


def test_lower_writes_json_to_a_file(runner, tmp_path):
    out = tmp_path / "out" / "d1.json"
    result = runner.invoke(app, ["lower", str(strategies_dir() / "d1_two_objects.sg"), "-o", str(out)])
    assert result.exit_code == 0
    assert json.loads(out.read_text())["strategy"] == "D1"


def test_lower_of_a_bad_file_prints_diagnostics_and_exits_2(runner, write):
    result = runner.invoke(app, ["lower", str(write("bad.sg", BAD))])
    assert result.exit_code == 2 and "E108" in result.output
    result = runner.invoke(app, ["lower", str(strategies_dir() / "pour_in.sg"), "-n", "Nope"])
    assert result.exit_code == 2 and "no strategy named 'Nope'" in result.output


def test_pre_commit_hooks_and_ci_example_run_real_commands(runner):
    import re
    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[2]
    hooks = yaml.safe_load((root / ".pre-commit-hooks.yaml").read_text())
    assert {h["id"] for h in hooks} == {"stratgraph-check", "stratgraph-fmt"}
    for hook in hooks:
        args = hook["entry"].split()[1:]
        assert runner.invoke(app, args + [str(strategies_dir() / "pour_in.sg")]).exit_code == 0
        assert re.search(hook["files"], "library/strategies/pour_in.sg")
    assert re.search(hooks[0]["files"], "library/objects/cup.yaml")
    assert not re.search(hooks[0]["files"], "robots/panda/robot.yaml")
    workflow = yaml.safe_load((root / "examples" / "ci" / "stratgraph-check.yml").read_text())
    commands = [step.get("run", "") for step in workflow["jobs"]["check"]["steps"]]
    assert "stratgraph check --format github ." in commands


@pytest.mark.parametrize("command", [["fmt", "-"], ["lsp"]])
def test_a_closed_standard_input_is_one_line_and_exit_2(command):
    import os
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "stratgraph_cli", *command], capture_output=True, timeout=60,
                          preexec_fn=lambda: os.close(0))  # as `stratgraph fmt - <&-` starts it
    assert done.returncode == 2, done.stderr
    assert done.stderr.decode().strip() == "stratgraph: error: <stdin>: no standard input (it is closed)"
