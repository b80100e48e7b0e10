"""``stratgraph plan FILE.sg -r NAME | -s FILE``: plan a strategy into a trajectory (TDCSP-RRT).

The scene's start configuration is checked first: outside the joint limits or in
collision, the plan is refused at once (exit 2, the cause in one line).
"""

from __future__ import annotations

import time
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import deprecated, hidden_option, is_stdout, name_option, output_option, \
    quiet_option, robot_option, scene_option, seed_option, staged_output, timeout_option, verbose_option
from stratgraph_cli.errors import InputError


def _progress(status):
    """A progress callback showing the current piece, iterations and tree sizes (a line
    with ``-v`` when a piece is started)."""
    from stratgraph_cli.cli.progress import detail

    started: list[tuple[str, str]] = []

    def report(search) -> None:
        forward, backward = search.trees
        piece = (search.tdcsp.start, search.tdcsp.target)
        if not started or started[-1] != piece:
            started.append(piece)
            detail(f"piece {len(started)}: {piece[0]} -> {piece[1]}")
        status.update(f"planning {search.tdcsp.strategy} ({search.tdcsp.start} -> {search.tdcsp.target}): "
                      f"{search.stats.iterations} iterations, trees {len(forward)} / {len(backward)}")

    return report


@app.command()
def plan(
    file: Path = typer.Argument(..., help="Strategy source (.sg)."),
    robot: str | None = robot_option("Shipped robot name or path to a robot.yaml (default: the scene's robot: key)."),
    name: str | None = name_option("Strategy to plan (default: the file's last)."),
    scene: Path | None = scene_option("Scene YAML (default: the robot's default scene; with no --robot, the scene "
                                      "names the robot)."),
    seed: int = seed_option("Seed of the planner's random generator."),
    timeout: float = timeout_option(60.0, "Wall-time limit in seconds, loading the strategy, robot and scene "
                                    "included."),
    planner: str = typer.Option("tdcsp-rrt", "--planner", help="tdcsp-rrt or rrt (the plain baseline)."),
    output: Path | None = output_option("Trajectory JSON (default: <strategy>.traj.json; -: on stdout, the summary "
                                        "stays on stderr)."),
    quiet: bool = quiet_option(),
    verbose: bool = verbose_option("A line as each piece is started; progress every second when not on a terminal."),
    old_strategy: str | None = hidden_option("--strategy"),
) -> None:
    """Plan a strategy for a robot in a scene; write the trajectory JSON.

    Exit 0 solved, 1 not solved within the timeout (with the reason), 2 bad input (a start
    configuration outside the joint limits or in collision too).
    """
    started = time.monotonic()  # --timeout bounds the command: loading counts too
    from rich.console import Console
    from rich.table import Table

    from stratgraph_cli.cli.progress import Status, say, set_verbosity, warn
    from stratgraph_cli.formats.trajectory import save_trajectory
    from stratgraph_cli.pipeline import Strategy, Task
    from stratgraph_cli.pipeline.jobs.plan import PLANNERS, plan_task

    set_verbosity(quiet, verbose)
    name = deprecated(name, old_strategy, "--strategy", "-n/--name")
    if planner not in PLANNERS:
        raise InputError(f"--planner: expected one of {', '.join(PLANNERS)}, got {planner!r}")
    if not timeout > 0:
        raise InputError(f"--timeout: expected a positive number of seconds, got {timeout}")
    task = Task.create(Strategy.load(file, name, check_time=True), robot, scene)
    task.check_start()
    tdcsp, pieces = task.tdcsp, task.pieces  # InputError here for a strategy too large to plan
    say(f"planning {tdcsp.strategy} on {task.robot.name} in {task.scene.path.name} "
        f"({len(pieces)} piece{'s' if len(pieces) != 1 else ''}, {planner}, seed {seed})")
    with Status(f"planning {tdcsp.strategy}") as status:  # PlanningFailed → exit 1 with the reason
        left = max(timeout - (time.monotonic() - started), 1e-3)  # s of the timeout loading left
        trajectory = plan_task(task, seed=seed, timeout=left, planner=planner, progress=_progress(status), warn=warn)
    out = output if output is not None else Path.cwd() / f"{tdcsp.strategy}.traj.json"
    with staged_output(out, ".json") as path:
        save_trajectory(trajectory, path)
    if quiet:
        return
    table = Table(title=f"{tdcsp.strategy}: solved", show_header=False)
    info = trajectory.planner
    table.add_row("planning time", f"{info.wall_time:.2f} s")
    table.add_row("iterations", str(info.iterations))
    table.add_row("tree sizes", " / ".join(str(n) for n in info.tree_sizes) + " (forward / backward)")
    table.add_row("duration", f"{trajectory.duration:.2f} s, {len(trajectory.times)} samples")
    for node, t in sorted(trajectory.node_times.items(), key=lambda item: item[1]):
        table.add_row(f"node {node}", f"{t:.3f} s")
    for b in trajectory.branches:
        table.add_row(f"branch {b.source} -> {b.target}", f"priority {b.priority}, {b.path.duration:.2f} s")
    table.add_row("written", "stdout" if is_stdout(out) else str(out))
    Console(stderr=True).print(table)
