"""One set of flags: every command spells an option the same way (docs/cli.md, "Conventions").

The options are read from the real typer app (every command and sub-command, through
typer's own command objects), so a new command or option is checked as soon as it is
registered. Old spellings are hidden, listed in DEPRECATED, and still work with a warning.
"""

from __future__ import annotations

import enum
import json
import types
import typing
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app

runner = CliRunner()
POUR_IN = resources.strategies_dir() / "pour_in.sg"

#: Long option → its one short name (None: it has none), wherever it appears.
SHORT = {"--robot": "-r", "--scene": "-s", "--name": "-n", "--output": "-o", "--quiet": "-q", "--verbose": "-v",
         "--config": "-c", "--format": None, "--seed": None, "--timeout": None}
#: Long option → the type of its value (bool: a flag).
TYPE = {"--robot": str, "--scene": Path, "--name": str, "--output": Path, "--quiet": bool, "--verbose": bool,
        "--config": str, "--seed": int, "--timeout": float}
FORMATS = {"text", "json", "github"}
#: Spellings that no visible option may use any more (they meant different things in different commands).
RETIRED = {"--json", "--strategy"}

#: What each command does, which decides the options it must have: "writes" a file (-o/--output),
#: "reports" a result (--format and -o), "notes" on stderr (-q/--quiet), "details" with -v/--verbose.
ROLES = {
    "check": {"reports", "notes", "details"},
    "fmt": {"notes"},
    "lower": {"reports", "notes"},
    "render": {"writes", "notes"},
    "linearise": {"reports", "notes"},
    "tcsp": {"reports", "notes"},
    "robot info": {"reports"},
    "robot check": {"reports"},
    "scene check": {"reports"},
    "view": {"writes"},  # -q meant --config here: --quiet comes when that spelling has gone
    "plan": {"writes", "notes", "details"},
    "verify": {"reports", "notes"},
    "export": {"writes", "notes"},
    "simulate": {"reports", "notes", "details"},
    "learn": {"writes", "notes"},
    "bench": {"reports", "notes"},
    "ci": {"reports", "notes"},
    "lsp": set(),
    "version": set(),
}

#: Hidden old spellings: (command, option) → the spelling the warning points to.
DEPRECATED = {
    ("lower", "--strategy"): "-n/--name", ("lower", "--json"): "--format json",
    ("linearise", "--strategy"): "-n/--name", ("linearise", "--json"): "--format json",
    ("render", "--strategy"): "-n/--name", ("plan", "--strategy"): "-n/--name",
    ("verify", "--strategy"): "the STRATEGY argument", ("verify", "--json"): "--format json",
    ("export", "--strategy"): "the STRATEGY argument", ("robot info", "--json"): "--format json",
    ("bench", "--json"): "-o/--output FILE", ("view", "-q"): "-c/--config NAME",
}


def _commands(command=None, path: tuple[str, ...] = ()) -> dict[str, object]:
    """Every leaf command of the app by its name (``robot info``)."""
    command = command or typer.main.get_command(app)
    found = {}
    for name, sub in getattr(command, "commands", {}).items():
        if hasattr(sub, "commands"):
            found.update(_commands(sub, (*path, name)))
        else:
            found[" ".join((*path, name))] = sub
    return found


COMMANDS = _commands()


def _callbacks(typer_app: typer.Typer, path: tuple[str, ...] = ()) -> dict[str, object]:
    """Every leaf command's own function by the command's name, as registered on the app."""
    found = {}
    for info in typer_app.registered_commands:
        found[" ".join((*path, info.name or info.callback.__name__.replace("_", "-")))] = info.callback
    for group in typer_app.registered_groups:
        found.update(_callbacks(group.typer_instance, (*path, group.name)))
    return found


def _annotations() -> dict[int, object]:
    """The value type each option is declared with (``X | None`` read as X), by option."""
    found = {}
    callbacks = _callbacks(app)
    for name, command in COMMANDS.items():
        hints = typing.get_type_hints(callbacks[name])
        for param in command.params:
            hint = hints.get(param.name)
            if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
                hint = next(a for a in typing.get_args(hint) if a is not type(None))
            found[id(param)] = hint
    return found


ANNOTATIONS = _annotations()


def _options(name: str, hidden: bool = False) -> list:
    return [p for p in COMMANDS[name].params
            if p.param_type_name == "option" and p.name != "help" and bool(p.hidden) == hidden]


def _long(option) -> str | None:
    return next((o for o in option.opts if o.startswith("--")), None)


def _shorts(option) -> set[str]:
    return {o for o in option.opts if not o.startswith("--")}


def _value_type(option):
    return ANNOTATIONS[id(option)]


def _choices(option) -> set[str]:
    annotation = _value_type(option)
    assert isinstance(annotation, type) and issubclass(annotation, enum.Enum), f"{option.opts}: not a choice"
    return {member.value for member in annotation}


def test_every_command_is_in_the_specification():
    assert set(COMMANDS) == set(ROLES), ("add a new command to ROLES (what it writes, reports, says) and give "
                                         "it the options of its roles")


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_options_of_a_command_follow_the_conventions(name):
    options = _options(name)
    by_long = {_long(o): o for o in options if _long(o)}
    for option in options:
        long, shorts = _long(option), _shorts(option)
        assert long is not None, f"{name}: {option.opts} has no long name"
        assert not (RETIRED & set(option.opts)), f"{name}: {long} is a retired spelling"
        if long in SHORT:
            want = {SHORT[long]} - {None}
            assert shorts == want, f"{name}: {long} has short names {shorts or 'none'}, the convention {want or 'none'}"
        for short in shorts:
            owner = {s: lg for lg, s in SHORT.items() if s}.get(short)
            assert owner == long, f"{name}: {short} means {long} here, {owner or 'nothing'} elsewhere"
        if long in TYPE:
            assert _value_type(option) is TYPE[long], f"{name}: {long} takes {_value_type(option)}, not {TYPE[long]}"
        if long == "--format":
            assert _choices(option) <= FORMATS and "text" in _choices(option) and len(_choices(option)) > 1
    roles = ROLES[name]
    if roles & {"writes", "reports"}:
        assert "--output" in by_long, f"{name} writes a file: it takes -o/--output"
    if "reports" in roles:
        assert "--format" in by_long, f"{name} reports: it takes --format"
    if "notes" in roles:
        assert "--quiet" in by_long, f"{name} prints notes on stderr: it takes -q/--quiet"
    if "details" in roles:
        assert "--verbose" in by_long, f"{name} has details to show: it takes -v/--verbose"


def test_an_option_means_the_same_in_every_command():
    seen: dict[str, tuple] = {}
    for name in COMMANDS:
        for option in _options(name):
            kind = (frozenset(_shorts(option)), _value_type(option) if _long(option) != "--format" else "format",
                    option.is_flag)
            first = seen.setdefault(_long(option), (name, kind))
            assert first[1] == kind, f"{_long(option)}: {first[0]} has {first[1]}, {name} has {kind}"


def test_every_seed_is_a_non_negative_integer():
    # numpy's generators take no negative seed: refused by the option (exit 2), not a traceback
    seeds = [(name, o) for name in COMMANDS for o in _options(name) if _long(o) == "--seed"]
    assert {name for name, _ in seeds} >= {"plan", "bench", "simulate"}
    for name, option in seeds:
        assert option.type.min == 0 and not option.type.min_open, f"{name}: --seed takes {option.type}"
    refused = runner.invoke(app, ["plan", str(POUR_IN), "--robot", "kuka-schunk", "--seed", "-1"])
    assert refused.exit_code == 2 and "-1 is not in the range x>=0" in refused.output


def test_only_the_old_spellings_are_hidden():
    hidden = {(name, o.opts[0]) for name in COMMANDS for o in _options(name, hidden=True)}
    assert hidden == set(DEPRECATED)


def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


@pytest.mark.parametrize("old, new", [
    (("lower", POUR_IN, "--strategy", "BringOver", "--json"), ("lower", POUR_IN, "-n", "BringOver", "--format", "json")),
    (("linearise", POUR_IN, "--strategy", "PourIn", "--json"), ("linearise", POUR_IN, "-n", "PourIn", "--format", "json")),
    (("robot", "info", "panda", "--json"), ("robot", "info", "panda", "--format", "json")),
])
def test_an_old_spelling_works_with_a_deprecation_warning(old, new):
    before, after = _run(*old), _run(*new)
    assert before.exit_code == after.exit_code == 0, before.output
    assert before.stdout == after.stdout and json.loads(after.stdout)
    warnings = [line for line in before.stderr.splitlines() if line.startswith("warning:")]
    assert warnings and all("is deprecated, use" in line for line in warnings)
    assert after.stderr == ""


def test_the_old_strategy_file_option_of_verify_still_names_the_file(tmp_path):
    result = _run("verify", tmp_path / "missing.traj.json", "--strategy", POUR_IN)
    assert "warning: --strategy FILE is deprecated, use the STRATEGY argument" in result.stderr
    assert result.exit_code == 2 and "missing.traj.json" in result.stderr  # the trajectory is what is missing


def test_view_keeps_q_for_a_configuration_for_one_release(tmp_path):
    old, new = tmp_path / "old.html", tmp_path / "new.html"
    before = _run("view", "-r", "panda", "-q", "home", "-o", old)
    after = _run("view", "-r", "panda", "-c", "home", "-o", new)
    assert before.exit_code == after.exit_code == 0, before.output
    assert "warning: -q NAME is deprecated, use -c/--config NAME" in before.stderr
    assert old.read_text() == new.read_text()


def test_an_old_and_a_new_spelling_that_disagree_are_refused():
    result = _run("lower", POUR_IN, "--strategy", "BringOver", "-n", "PourIn")
    assert result.exit_code == 2 and "give only -n/--name" in result.stderr


def test_a_reporter_writes_its_report_with_o_and_says_so(tmp_path):
    out = tmp_path / "pour.json"
    result = _run("lower", POUR_IN, "-o", out)
    assert result.exit_code == 0 and result.stdout == ""
    assert result.stderr.strip() == f"wrote {out}"
    assert json.loads(out.read_text())["format"] == "stratgraph.tdcsp/1"  # a .json file gets JSON
    text = tmp_path / "pieces.txt"
    assert _run("linearise", POUR_IN, "-o", text).exit_code == 0
    assert text.read_text().startswith("PourIn: 5 piece(s)")
    quiet = _run("check", POUR_IN, "--format", "json", "-o", tmp_path / "d.json", "-q")
    assert quiet.exit_code == 0 and quiet.stderr == "" and json.loads((tmp_path / "d.json").read_text()) == []


def test_verify_writes_its_report_with_o(tmp_path):
    demo = Path(__file__).resolve().parents[2] / "examples" / "demos" / "pour_in_4.mcap"
    kitchen = resources.scenes_dir() / "kitchen_pour.yaml"  # where the demonstration was made: the Clearance's obstacles
    result = _run("verify", demo, POUR_IN, "--scene", kitchen, "--map", "cup=mug", "-o", tmp_path / "report.json")
    assert result.exit_code == 0 and result.stdout == "", result.output
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["format"] == "stratgraph.verify/1" and report["strategy"] == "PourIn"
