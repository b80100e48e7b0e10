"""``stratgraph robot info|check``: describe and validate a robot (a shipped name or a robot.yaml)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import Format, TextOrJson, emit, format_option, hidden_option, output_option, \
    report_format, rich_report
from stratgraph_cli.cli.validation import report_problems

robot_app = typer.Typer(help="Describe and validate robots (robots/<name>/robot.yaml).", no_args_is_help=True)
app.add_typer(robot_app, name="robot")

ROBOT_ARGUMENT = typer.Argument(..., metavar="NAME|PATH", help="A shipped robot name (panda) or a robot.yaml path.")


def _limits(joint: dict) -> str:
    return f"[{joint['lower']:.4g}, {joint['upper']:.4g}]"


def _joint_list(joints: list[str]) -> str:
    return ", ".join(joints) if len(joints) <= 3 else f"{len(joints)}: {joints[0]} … {joints[-1]}"


def _draw_info(data: dict, console) -> None:
    """The robot's description as rich tables."""
    from rich.markup import escape
    from rich.table import Table

    console.print(f"[bold]{escape(data['name'])}[/bold]  {escape(str(data['path']))}", soft_wrap=True)
    console.print(f"URDF {escape(str(data['urdf']))}\nSRDF {escape(str(data['srdf'] or '-'))}", soft_wrap=True)
    console.print(f"{data['nq']} joints in q, {len(data['mimic_joints'])} mimic joints, "
                  f"{data['collision_geometries']} collision geometries, "
                  f"{data['active_collision_pairs']} active self-collision pairs, "
                  f"default scene {data['default_scene'] or '-'}", markup=False)
    joints = Table(title="Joints (rad or m; velocity rad/s or m/s)")
    for column in ("#", "joint", "limits", "velocity", "manipulator", "locked"):
        joints.add_column(column, overflow="fold")  # names are never cut short
    for j in data["joints"]:
        joints.add_row(str(j["index"]), escape(j["name"]), _limits(j), f"{j['velocity']:.4g}", j["manipulator"] or "",
                       "" if j["locked"] is None else f"{j['locked']:.4g}")
    console.print(joints)
    manipulators = Table(title="Manipulators")
    for column in ("name", "tip", "joints", "fingertips"):
        manipulators.add_column(column, overflow="fold")
    for name, m in data["manipulators"].items():
        manipulators.add_row(name, m["tip"] or "", _joint_list(m["joints"]), ", ".join(m["fingertips"]))
    console.print(manipulators)
    if data["sensors"]:
        sensors = Table(title="Sensors")
        for column in ("name", "type", "frame"):
            sensors.add_column(column, overflow="fold")
        for name, s in data["sensors"].items():
            sensors.add_row(name, s["type"], s["frame"])
        console.print(sensors)
    if data["configurations"]:
        console.print("Configurations: " + ", ".join(data["configurations"]))


@robot_app.command("info")
def info(robot: str = ROBOT_ARGUMENT,
         output_format: TextOrJson | None = format_option("text (tables) or json; default: json when -o names "
                                                          "a .json file, else text."),
         output: Path | None = output_option("Write the description to this file instead of stdout."),
         old_json: bool = hidden_option("--json", flag=True)) -> None:
    """Joints, limits, manipulators, sensors and active collision pairs of a robot."""
    from stratgraph_cli.pipeline import load_robot, robot_description

    chosen = report_format(output_format, output, old_json)
    data = robot_description(load_robot(robot))
    if chosen == "json":
        emit(json.dumps(data, indent=2), output)
    else:
        rich_report(output, lambda console: _draw_info(data, console))


@robot_app.command("check")
def check(robot: str = ROBOT_ARGUMENT,
          output_format: Format | None = format_option(),
          output: Path | None = output_option("Write the report to this file instead of stdout.")) -> None:
    """Load and validate a robot: named configurations within limits and collision-free."""
    from stratgraph_cli.pipeline import load_robot, robot_problems
    chosen = report_format(output_format, output)
    loaded = load_robot(robot)
    summary = (f"robot {loaded.name}: ok ({loaded.nq} joint(s), {len(loaded.manipulators)} manipulator(s), "
               f"{len(loaded.configurations)} configuration(s), {loaded.active_collision_pairs} collision pair(s))")
    report_problems("robot", loaded.path, robot_problems(loaded), summary, chosen, output)
