"""``stratgraph verify TRAJ.json|RUN.mcap FILE.sg``: check a trajectory or a recording
against a strategy (§VII eq. 3, §IX); a planned trajectory's branches (conditional arcs)
are checked too, each on its own.

Exit 0 consistent (the trajectory and every branch), 1 not consistent or unverified (a
constraint the verifier cannot evaluate, e.g. a force; the report says why), 2 bad input.
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import TextOrJson, deprecated, emit, format_option, hidden_option, name_option, \
    output_option, quiet_option, report_format, robot_option, scene_option
from stratgraph_cli.errors import InputError


@app.command()
def verify(
    source: Path = typer.Argument(..., help="Trajectory JSON or recorded run / demonstration (.mcap)."),
    strategy: Path | None = typer.Argument(None, show_default=False,
                                           help="Strategy source (.sg).  [required]"),
    name: str | None = name_option("Strategy in the file (default: the input's, else the last)."),
    robot: str | None = robot_option("Robot name or robot.yaml (default: the input's)."),
    scene: Path | None = scene_option("Scene YAML (default: the input's, else the robot's)."),
    maps: list[str] = typer.Option([], "--map", help="TOPIC=OBJECT or FRAME=OBJECT for MCAP input (as in learn)."),
    map_file: Path | None = typer.Option(None, "--map-file", help="YAML mapping of topics/frames to objects."),
    resolution: float = typer.Option(0.005, "--resolution", help="Grid step in seconds (default 5 ms)."),
    output_format: TextOrJson | None = format_option("text or json; default: json when -o names a .json file, "
                                                     "else text."),
    output: Path | None = output_option("Write the report to this file instead of stdout."),
    quiet: bool = quiet_option(),
    old_strategy: Path | None = hidden_option("--strategy"),
    old_json: bool = hidden_option("--json", flag=True),
) -> None:
    """Verify a trajectory or recording against a strategy: constraints, limits, collisions, node times.

    A planned trajectory's branches (conditional arcs) are verified too, each on its own.
    Exit 0 consistent (trajectory and branches), 1 not consistent or unverified, 2 bad input.
    """
    from stratgraph_cli.cli.options import rich_report
    from stratgraph_cli.cli.progress import set_verbosity
    from stratgraph_cli.pipeline.jobs.verify import judge_recording, judge_trajectory, render

    set_verbosity(quiet)
    strategy = deprecated(strategy, old_strategy, "--strategy FILE", "the STRATEGY argument (verify SOURCE FILE.sg)")
    if strategy is None:
        raise InputError("verify: give the strategy file: stratgraph verify SOURCE FILE.sg")
    chosen = report_format(output_format, output, old_json)
    if not resolution > 0:
        raise InputError(f"--resolution: expected a positive number of seconds, got {resolution}")
    suffix = source.suffix.lower()
    if suffix == ".json":
        judgement = judge_trajectory(source, strategy, name=name, robot=robot, scene=scene, resolution=resolution)
    elif suffix == ".mcap":
        from stratgraph_cli.formats.subjects import parse_mapping

        judgement = judge_recording(source, strategy, parse_mapping(maps, map_file), name=name, robot=robot,
                                    scene=scene, resolution=resolution)
    else:
        raise InputError(f"{source}: expected a trajectory (.json) or a recording (.mcap)")
    report, branches = judgement.report, judgement.branches
    if chosen == "json":
        document = report.to_dict()
        if branches:
            document["branches"] = [{"source": b.source, "target": b.target, "priority": b.priority,
                                     "consistent": r.consistent, "report": r.to_dict()} for b, r in branches]
        emit(json.dumps(document, indent=1), output)
    else:
        def draw(console) -> None:
            render(report, console)
            for _, branch_report in branches:
                render(branch_report, console)

        rich_report(output, draw)
    raise typer.Exit(judgement.exit_code)
