"""``stratgraph learn DEMO.mcap [DEMO2.mcap ...]``: a strategy learned from demonstrations.

Writes a ``.sg`` file (``-o``, default: the first input with the suffix ``.sg``) that
passes ``stratgraph check``, prints a summary of what was learned on stderr and, with
``--explain``, the segmentation and every candidate constraint with its volume ratio.
Progress (reading, segmenting, fitting) is a rich display on a terminal and plain lines
elsewhere. Exit 0 on success, 2 for unreadable input or bad options.
"""

from __future__ import annotations

import math
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import name_option, output_option, quiet_option, robot_option, write_output, wrote
from stratgraph_cli.errors import InputError


@app.command()
def learn(
    demos: list[Path] = typer.Argument(..., help="Demonstration recordings (.mcap) of one task."),
    output: Path | None = output_option("Output .sg (default: next to the first input; -: stdout)."),
    name: str | None = name_option("Strategy name (default: from the first file name)."),
    maps: list[str] = typer.Option([], "--map", help="TOPIC=OBJECT or FRAME=OBJECT (OBJECT '-' ignores it); repeatable."),
    map_file: Path | None = typer.Option(None, "--map-file", help="YAML mapping of topics/frames to objects."),
    objects: list[Path] = typer.Option([], "--objects", help="Knowledge-base object files or folders (default: shipped)."),
    robot: str | None = robot_option("The robot whose joints the recordings hold (/joint_states): learn its arms' "
                                     "tip poses (forward kinematics) and its hands' joints."),
    explain: bool = typer.Option(False, "--explain", help="Explain the segmentation and every candidate on stderr."),
    margin: str = typer.Option("5mm", "--margin", help="Margin added to learned position regions."),
    angle_margin: str = typer.Option("3deg", "--angle-margin", help="Margin added to learned cone angles."),
    force_margin: str = typer.Option("0.5N", "--force-margin", help="Margin added to learned force regions."),
    time_margin: float = typer.Option(0.3, "--time-margin", help="Arc intervals: observed durations × (1 ∓ this)."),
    keep_ratio: float = typer.Option(0.25, "--keep-ratio", help="Keep a constraint if its volume ≤ this × reference."),
    proximity: str = typer.Option("300mm", "--proximity", help="Relative positions only between objects this close."),
    world_positions: bool = typer.Option(False, "--world-positions", help="Also learn positions in the world frame."),
    velocities: bool = typer.Option(False, "--velocities", help="Also learn velocity regions."),
    forces: bool = typer.Option(True, "--forces/--no-forces", help="Learn force regions of sensors (F1..)."),
    joints: bool = typer.Option(True, "--joints/--no-joints", help="Learn joint-value regions (G1.theta ...)."),
    still_speed: str = typer.Option("30mm/s", "--still-speed", help="Segmentation: still below this activity."),
    move_speed: str = typer.Option("60mm/s", "--move-speed", help="Segmentation: moving above this activity."),
    min_pause: str = typer.Option("120ms", "--min-pause", help="Segmentation: shortest pause that is a node."),
    min_segment: str = typer.Option("400ms", "--min-segment", help="Segmentation: shortest motion between nodes."),
    force_jump: str = typer.Option("2N", "--force-jump", help="Segmentation: force change that is a contact event."),
    optimizer: str = typer.Option("rosenbrock", "--optimizer", help="Frame search of eq. 2: nelder-mead or rosenbrock."),
    evaluate: bool = typer.Option(False, "--evaluate", help="Leave-one-out over <task>_<k>.mcap files: print acceptance/rejection."),
    quiet: bool = quiet_option(),
) -> None:
    """Learn a strategy from demonstrations: segment into nodes, fit regions (eq. 2), write .sg."""
    from stratgraph_cli.cli.progress import Status, say, set_verbosity
    from stratgraph_cli.formats.mcap_reader import read_recording
    from stratgraph_cli.formats.subjects import IGNORE, ROBOT_JOINT_STATES_TOPIC, parse_mapping
    from stratgraph_cli.pipeline.jobs.learn import (OPTIMIZERS, ROBOT_SUBJECT, FitOptions, LearnOptions,
                                                    SegmentationParams, with_manipulators)
    from stratgraph_cli.pipeline.jobs.learn import learn as learn_strategy
    from stratgraph_cli.pipeline import check_strategy_name, knowledge_base, load_robot, quantity, strategy_source

    set_verbosity(quiet)
    if name is not None:
        check_strategy_name(name)
    if optimizer not in OPTIMIZERS:
        raise InputError(f"--optimizer {optimizer!r}: use one of {', '.join(OPTIMIZERS)}")
    for value, option in ((time_margin, "--time-margin"), (keep_ratio, "--keep-ratio")):
        if not (value >= 0 and math.isfinite(value)):
            raise InputError(f"{option} {value}: must be a number ≥ 0")
    # a strategy is learned from the objects' poses: the whole robot's joint states (an
    # exported plan, a simulated run, kinesthetic teaching) name no object and are left
    # out, unless --robot says whose joints they are (then its manipulators are learned)
    model = load_robot(robot) if robot is not None else None
    whole_robot = IGNORE if model is None else ROBOT_SUBJECT
    mapping = {ROBOT_JOINT_STATES_TOPIC: whole_robot, **parse_mapping(maps, map_file)}

    notes: list[str] = []  # of the robot's joints, said once reading is done

    def read(path: Path):
        recording = read_recording(path, mapping)
        if model is None:
            return recording
        recording, said = with_manipulators(recording, model)
        notes.extend(note for note in said if note not in notes)
        return recording
    kb = knowledge_base(objects)
    seg = SegmentationParams(
        still_speed=quantity(still_speed, "velocity", "--still-speed"),
        move_speed=quantity(move_speed, "velocity", "--move-speed"),
        min_pause=quantity(min_pause, "time", "--min-pause"),
        min_segment=quantity(min_segment, "time", "--min-segment"),
        force_jump=quantity(force_jump, "force", "--force-jump"),
    )
    if seg.move_speed < seg.still_speed:
        raise InputError("--move-speed must be at least --still-speed (hysteresis)")
    options = LearnOptions(
        segmentation=seg,
        fit=FitOptions(margin=quantity(margin, "length", "--margin"),
                       angle_margin=quantity(angle_margin, "angle", "--angle-margin"),
                       force_margin=quantity(force_margin, "force", "--force-margin"),
                       method=optimizer),
        time_margin=time_margin, keep_ratio=keep_ratio,
        proximity=quantity(proximity, "length", "--proximity"),
        world_positions=world_positions, velocities=velocities, forces=forces, joints=joints,
    )
    if evaluate:
        from stratgraph_cli.pipeline.jobs.learn import evaluate_demonstrations, evaluation_table, group_by_task

        groups = {task: [read(p) for p in paths] for task, paths in group_by_task(list(demos)).items()}
        for line in evaluation_table(evaluate_demonstrations(groups, kb, options)):
            typer.echo(line)
        return
    with Status(f"learning from {len(demos)} demonstration(s)") as status:
        recordings = []
        for number, p in enumerate(demos, start=1):
            status.update(f"learning: reading {p.name} ({number}/{len(demos)})")
            recordings.append(read(p))

        def report(what: str, done: int, total: int) -> None:
            status.update(f"learning: {what} ({done}/{total})")

        result = learn_strategy(recordings, kb, name, options, progress=report)
    for note in notes:
        say(f"note: {note}")
    text = strategy_source([result.graph], result.uses, str(demos[0]))
    target = output if output is not None else demos[0].with_suffix(".sg")
    write_output(target, text)
    for problem in result.skipped:
        typer.echo(f"warning: left out: {problem}", err=True)
    if explain:
        for line in result.explanation():
            typer.echo(line, err=True)
    for line in result.summary():
        say(line)
    wrote(target)
