"""``stratgraph view``: a self-contained 3-D HTML page of a robot (and scene) at a configuration."""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import deprecated, hidden_option, output_option, robot_option, scene_option, \
    write_output, wrote


@app.command()
def view(
    robot: str | None = robot_option("Robot name or robot.yaml path (default: the scene's robot)."),
    scene_file: Path | None = scene_option("Scene YAML (default: the robot's default scene, if it has one)."),
    config: str | None = typer.Option(None, "-c", "--config", metavar="NAME",
                                      help="Named configuration (default: the scene's start, else home, else zeros)."),
    output: Path = output_option("HTML file to write (-: stdout).", required=True),
    old_config: str | None = hidden_option("-q"),
) -> None:
    """Draw the robot's and the scene's collision primitives in 3-D (drag to orbit)."""
    from stratgraph_cli.pipeline import view_page

    config = deprecated(config, old_config, "-q NAME", "-c/--config NAME")
    write_output(output, view_page(robot, scene_file, config))
    wrote(output)
