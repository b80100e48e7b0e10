"""``stratgraph export TRAJ.json [FILE.sg] -o OUT``: a trajectory as CSV, MCAP or a 3-D HTML animation.

The format follows the suffix of OUT (``-o -``: CSV on stdout); exit 2 for an unknown
suffix (the message lists the supported ones) or unreadable input.
"""

from __future__ import annotations

from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import deprecated, hidden_option, is_stdout, name_option, output_option, \
    quiet_option, robot_option, scene_option, staged_output, wrote
from stratgraph_cli.errors import InputError

FORMATS = {".csv": "time and one column per joint",
           ".mcap": "joint states and object poses (Foxglove, stratgraph verify)",
           ".html": "self-contained 3-D animation"}


@app.command()
def export(
    source: Path = typer.Argument(..., help="Trajectory JSON (from stratgraph plan)."),
    strategy: Path | None = typer.Argument(None, show_default=False,
                                           help="Strategy source (.sg): draws active regions and the graph (.html)."),
    output: Path = output_option("Output file: .csv, .mcap or .html (-: CSV on stdout).", required=True),
    robot: str | None = robot_option("Robot name or robot.yaml (default: the trajectory's)."),
    scene: Path | None = scene_option("Scene YAML (default: the trajectory's, else the robot's)."),
    name: str | None = name_option("Strategy in that file (default: the trajectory's)."),
    quiet: bool = quiet_option(),
    old_strategy: Path | None = hidden_option("--strategy"),
) -> None:
    """Export a trajectory: .csv (joint columns), .mcap (joint states, object poses), .html (3-D animation)."""
    from stratgraph_cli.cli.progress import set_verbosity
    from stratgraph_cli.formats.trajectory import load_trajectory

    set_verbosity(quiet)
    strategy = deprecated(strategy, old_strategy, "--strategy FILE", "the STRATEGY argument (export SOURCE FILE.sg)")
    suffix = ".csv" if is_stdout(output) else output.suffix.lower()  # stdout has no suffix: CSV, text
    if suffix not in FORMATS:
        supported = "; ".join(f"{s} ({what})" for s, what in FORMATS.items())
        raise InputError(f"{output}: unknown export format {output.suffix or '(no suffix)'!r}; supported: {supported}")
    trajectory = load_trajectory(source)
    with staged_output(output, suffix) as path:
        _export(trajectory, suffix, path, source, strategy, robot, scene, name)
    wrote(output)


def _export(trajectory, suffix: str, output: Path, source: Path, strategy: Path | None, robot: str | None,
            scene: Path | None, name: str | None) -> None:
    """Write ``trajectory`` to ``output`` in the format of ``suffix`` (of :data:`FORMATS`)."""
    if suffix == ".csv":
        from stratgraph_cli.formats.export_csv import export_csv

        export_csv(trajectory, output)
    else:
        from stratgraph_cli.pipeline import Strategy, load_world

        loaded_robot, loaded_scene = load_world(robot or trajectory.robot,
                                                scene if scene is not None else trajectory.scene, source)
        if suffix == ".mcap":
            from stratgraph_cli.formats.export_mcap import export_mcap

            export_mcap(trajectory, loaded_robot, loaded_scene, output)
        else:
            from stratgraph_cli.formats.export_html import export_html

            tdcsp = graph = None
            if strategy is not None:
                loaded = Strategy.load(strategy, Strategy.defined_in(strategy, name, trajectory.strategy))
                tdcsp, graph = loaded.lower(), loaded.graph
            export_html(trajectory, loaded_robot, loaded_scene, output, tdcsp, graph)
