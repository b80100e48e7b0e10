"""``stratgraph scene check``: a scene loads, its objects resolve, its start is collision-free."""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import robot_option
from stratgraph_cli.errors import JobFailed

scene_app = typer.Typer(help="Validate scenes (objects, obstacles, start configuration).", no_args_is_help=True)
app.add_typer(scene_app, name="scene")


@scene_app.command("check")
def check(
    file: Path = typer.Argument(..., help="Scene YAML file."),
    robot: str | None = robot_option("Robot name or robot.yaml (default: the scene's robot)."),
) -> None:
    """Load a scene for a robot; exit 1 if its start configuration is out of limits or in collision."""
    from stratgraph_cli.pipeline import load_scene_for, scene_problems
    scene = load_scene_for(file, robot)
    problems = scene_problems(scene)
    for problem in problems:
        typer.echo(f"{scene.path}: {problem}", err=True)
    if problems:
        raise JobFailed(f"scene {file}: {len(problems)} problem(s)")
    typer.echo(f"scene {file}: ok ({len(scene.objects)} object(s), {len(scene.obstacles)} obstacle(s), "
               f"robot {scene.robot.name}, start {scene.start_name or 'joint map'})")
