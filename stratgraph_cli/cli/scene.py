"""``stratgraph scene check``: a scene loads, its objects resolve, its start is collision-free."""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import Format, format_option, output_option, report_format, robot_option
from stratgraph_cli.cli.validation import report_problems

scene_app = typer.Typer(help="Validate scenes (objects, obstacles, start configuration).", no_args_is_help=True)
app.add_typer(scene_app, name="scene")


@scene_app.command("check")
def check(
    file: Path = typer.Argument(..., help="Scene YAML file."),
    robot: str | None = robot_option("Robot name or robot.yaml (default: the scene's robot)."),
    output_format: Format | None = format_option(),
    output: Path | None = output_option("Write the report to this file instead of stdout."),
) -> None:
    """Load a scene for a robot; exit 1 if its start configuration is out of limits or in collision."""
    from stratgraph_cli.pipeline import load_scene_for, scene_problems
    chosen = report_format(output_format, output)
    scene = load_scene_for(file, robot)
    summary = (f"scene {file}: ok ({len(scene.objects)} object(s), {len(scene.obstacles)} obstacle(s), "
               f"robot {scene.robot.name}, start {scene.start_name or 'joint map'})")
    report_problems("scene", scene.path, scene_problems(scene), summary, chosen, output)
