"""``stratgraph simulate FILE.sg -r ROBOT``: execute a strategy's plan in MuJoCo, perturbed, many times.

The strategy is planned once on the model (or ``--trajectory`` gives the plan), then
executed ``--trials`` times in worlds perturbed as ``--perturb`` says, each trial with
its own seed; the report gives the success rate, how often each conditional arc fired
(and whether it fired in every success), the failures' reasons and the simulation's
speed. One trial writes its recording (MCAP) to ``--record`` (default
``<Strategy>.sim.mcap``); with several, ``--record DIR`` writes ``trial_<seed>.mcap``.
The plan is made with the strategy's position and orientation regions drawn in by
``--margin`` and ``--angle-margin`` (room for the arm's tracking error; the execution is
monitored and judged on the regions as written), and ``--touch OBJECT=MANIPULATOR`` lets
a hand touch an object (e.g. the table its force condition is felt on) in the execution
and the judge.

Exit 0 when the success rate reaches ``--require`` (default: every trial), 1 when it
does not (or planning failed), 2 bad input.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import typer

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.options import Format, emit, format_option, name_option, output_option, quiet_option, \
    refuse_stdout, report_format, robot_option, scene_option, seed_option, timeout_option, verbose_option
from stratgraph_cli.errors import InputError


def _plan(task, seed: int, timeout: float, out: Path, margin: float, angle: float):
    """Plan the task with its regions drawn in by ``margin`` (m) and ``angle`` (rad)
    (TDCSP-RRT, judged by verify as ``plan`` does), planned again while its approach passes
    a hand through the object it is to grasp (``clear_approach``), and save it to ``out``."""
    from stratgraph_cli.cli.progress import Status, say
    from stratgraph_cli.formats.trajectory import save_trajectory
    from stratgraph_cli.pipeline.jobs.plan import plan_task
    from stratgraph_cli.pipeline.jobs.simulate import APPROACH_SEED_STEP, clear_approach, inset

    def planned(tried: int):
        return plan_task(task, seed=tried, timeout=timeout, draw_in=lambda t: inset(t, margin, angle),
                         warn=lambda m: say(f"warning: {m}"))

    with Status(f"planning {task.tdcsp.strategy}"):
        trajectory, seed, refused = clear_approach(task, seed, planned)
    for tried, (t, link, obj) in refused:
        say(f"the plan of seed {tried} passes {link} through {obj} at {t:.2f} s on its approach"
            + ("" if tried == seed else f": planned again with seed {tried + APPROACH_SEED_STEP}"))
    if refused and refused[-1][0] == seed:
        say(f"warning: no plan of the {len(refused)} seeds tried approaches clear of {refused[-1][1][2]}; "
            f"executing the one of seed {seed}")
    save_trajectory(trajectory, out)
    say(f"planned {task.tdcsp.strategy} (seed {seed}): {trajectory.duration:.2f} s, "
        f"{len(trajectory.branches)} branch(es); wrote {out}")
    return out


def _contacts(specs: list[str]) -> dict[str, list[str]]:
    """``--touch OBJECT=MANIPULATOR`` options → {object: [manipulators]}; InputError for a bad one."""
    contacts: dict[str, list[str]] = {}
    for spec in specs:
        obj, sep, manipulator = spec.partition("=")
        if not sep or not obj.strip() or not manipulator.strip():
            raise InputError(f"--touch {spec!r}: expected OBJECT=MANIPULATOR, e.g. table=G1")
        contacts.setdefault(obj.strip(), []).append(manipulator.strip())
    return contacts


def _text(summary, results, perturbations, trajectory: Path) -> str:
    lines = [f"simulated {summary.trials} trial(s) of {trajectory}",
             "perturbations: " + ("; ".join(p.describe() for p in perturbations) or "none"),
             f"success: {summary.successes}/{summary.trials} ({100 * summary.success_rate:.1f} %)"]
    for arc, count in sorted(summary.firings.items()):
        every = "in every success" if summary.fired_in_every_success[arc] else "not in every success"
        lines.append(f"fired: {arc} in {count} trial(s) ({every})")
    for reason, count in sorted(summary.failures.items(), key=lambda item: -item[1]):
        lines.append(f"failed {count}x: {reason}")
    if summary.verdicts:
        lines.append("verify: " + ", ".join(f"{v} {n}" for v, n in sorted(summary.verdicts.items())))
    lines.append(f"simulated {summary.sim_time:.1f} s in {summary.wall_time:.1f} s of control loop "
                 f"({summary.real_time_factor:.1f}x real time; {summary.cpu_time:.1f} s CPU)")
    for r in results:
        if r.recording:
            lines.append(f"recording: {r.recording}")
    return "\n".join(lines)


def _github(summary, results) -> str:
    lines = [f"::notice title=stratgraph simulate::{summary.successes}/{summary.trials} trials succeeded"]
    lines += [f"::error title=stratgraph simulate::trial {r.seed}: {r.reason}" for r in results if not r.success]
    return "\n".join(lines)


@app.command()
def simulate(
    file: Path = typer.Argument(..., help="Strategy source (.sg)."),
    name: str | None = name_option("Strategy in the file (default: the file's last)."),
    robot: str | None = robot_option("Robot name or robot.yaml (default: the scene's robot: key)."),
    scene: Path | None = scene_option("Scene YAML (default: the robot's default scene)."),
    trajectory: Path | None = typer.Option(None, "--trajectory", metavar="FILE",
                                           help="The plan to execute (default: plan it now, --seed, --timeout)."),
    perturb: list[str] = typer.Option([], "--perturb", metavar="SPEC",
                                      help="object=NAME,sigma=20mm[,range=..][,axes=xy][,yaw=5deg][,mass=20%]"
                                           "[,friction=30%] (repeatable)."),
    trials: int = typer.Option(1, "--trials", help="Number of perturbed executions."),
    seed: int = seed_option("Seed of the plan and of the first trial (trial k draws seed + k)."),
    timeout: float = timeout_option(60.0, "Wall-time limit (s) of planning, and of each execution."),
    jobs: int = typer.Option(1, "--jobs", help="Local worker processes for the trials."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Run the trials on a Dask cluster (tcp://HOST:8786)."),
    cluster: str | None = typer.Option(None, "--cluster", help="Start a local Dask cluster for the trials (local:N)."),
    record: Path | None = typer.Option(None, "--record", metavar="PATH",
                                       help="MCAP of the trial (one trial; default <Strategy>.sim.mcap) or folder "
                                            "for trial_<seed>.mcap (several)."),
    require: float = typer.Option(1.0, "--require", help="Success rate (0-1) for exit 0."),
    judge: bool = typer.Option(False, "--judge", help="Verify every trial's recording (verify's verdict per trial)."),
    replan: bool = typer.Option(False, "--replan",
                                help="When a conditional arc fires, plan the rest from the sensed state on the spot "
                                     "(default: the branch planned ahead)."),
    margin: str = typer.Option("3 mm", "--margin", metavar="LENGTH",
                               help="Position regions drawn in by this for planning (0: as written)."),
    angle_margin: str = typer.Option("8 deg", "--angle-margin", metavar="ANGLE",
                                     help="Orientation regions drawn in by this for planning (0: as written)."),
    touch: list[str] = typer.Option([], "--touch", metavar="OBJECT=MANIPULATOR",
                                    help="Let MANIPULATOR touch OBJECT in the execution and the judge, "
                                         "e.g. table=G1 (repeatable)."),
    output_format: Format | None = format_option(),
    output: Path | None = output_option("Write the report to this file instead of stdout."),
    quiet: bool = quiet_option(),
    verbose: bool = verbose_option("Print every trial's events on stderr."),
) -> None:
    """Execute a strategy's plan in MuJoCo under perturbations: success rate, arc firings, speed.

    Exit 0 when the success rate reaches --require, 1 when not (or no plan), 2 bad input.
    """
    from stratgraph_cli.cli.progress import set_verbosity, say
    from stratgraph_cli.pipeline import Strategy, Task, quantity
    from stratgraph_cli.pipeline.jobs.simulate import TrialJob, check_executable, check_simulator, make_executor, \
        parse_perturbation, run_trials, summarise

    set_verbosity(quiet, verbose)
    refuse_stdout(record, "--record", "a trial's recording is an MCAP file (several: a folder of them)")
    check_simulator()
    if trials < 1:
        raise InputError(f"--trials: expected at least 1, got {trials}")
    if not timeout > 0:
        raise InputError(f"--timeout: expected a positive number of seconds, got {timeout}")
    if not 0.0 <= require <= 1.0:
        raise InputError(f"--require: expected a success rate between 0 and 1, got {require}")
    chosen = report_format(output_format, output)
    perturbations = tuple(parse_perturbation(p) for p in perturb)
    planning_margin = quantity(margin, "length", "--margin")
    planning_angle = quantity(angle_margin, "angle", "--angle-margin")
    contacts = _contacts(touch)
    scratch = None
    loaded = Strategy.load(file, name, check_time=True)
    task = Task.create(loaded, robot, scene)
    if contacts:
        from stratgraph_cli.pipeline.jobs.simulate import touchable

        hands = task.robot.manipulators
        for obj, manipulators in contacts.items():
            for m in manipulators:
                if m not in hands:
                    raise InputError(f"--touch {obj}={m}: robot {task.robot.name} has no manipulator {m!r} "
                                     f"(has {', '.join(hands)})")
        # the scene copy lives as long as this command: removed at its end, however it ends
        scratch = tempfile.TemporaryDirectory(prefix="stratgraph-simulate-")
        touched = Path(scratch.name) / f"{task.scene.path.stem}.touch.yaml"
        task = Task.create(loaded, robot, touchable(task.scene.path, contacts, touched))
    for p in perturbations:
        if p.object not in task.scene.objects:
            raise InputError(f"--perturb: no object {p.object!r} in {task.scene.path} "
                             f"(has {', '.join(task.scene.objects)})")
    check_executable(task)
    strategy = task.tdcsp.strategy
    if trajectory is None:
        trajectory = _plan(task, seed, timeout, Path.cwd() / f"{strategy}.traj.json", planning_margin, planning_angle)
    elif not trajectory.is_file():
        raise InputError(f"--trajectory: {trajectory} not found")
    if trials == 1:
        records = [str(record if record is not None else Path.cwd() / f"{strategy}.sim.mcap")]
    elif record is not None:
        record.mkdir(parents=True, exist_ok=True)
        records = [str(record / f"trial_{seed + k}.mcap") for k in range(trials)]
    else:
        records = [None] * trials
    jobs_list = [TrialJob(str(file), name, str(robot) if robot is not None else task.robot.name,
                          str(task.scene.path), str(trajectory), perturbations, seed + k, records[k], timeout, judge,
                          replan)
                 for k in range(trials)]
    executor = make_executor(jobs, scheduler, cluster)
    done = [0]

    def progress(index: int, result) -> None:
        done[0] += 1
        verdict = "ok" if result.success else f"failed: {result.reason}"
        if result.verdict is not None:
            verdict += f"; verify: {result.verdict}" + (f" ({result.refuted_by})" if result.refuted_by else "")
        say(f"trial {done[0]}/{trials} (seed {result.seed}): {verdict}; fired: {', '.join(result.firings) or 'none'}")
        for event in result.events if verbose else ():
            say(f"  {event['t']:8.3f} s  {event['kind']:<8} {event['node']}: {event['detail']}")

    try:
        results = run_trials(executor, jobs_list, progress)
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()
        if scratch is not None:
            scratch.cleanup()
    summary = summarise(results)
    if chosen == "json":
        document = {"strategy": strategy, "robot": task.robot.name, "scene": str(task.scene.path),
                    "trajectory": str(trajectory), "perturbations": [p.describe() for p in perturbations],
                    "summary": summary.to_dict(), "trials": [r.to_dict() for r in results]}
        emit(json.dumps(document, indent=1), output)
    elif chosen == "github":
        emit(_github(summary, results), output)
    else:
        emit(_text(summary, results, perturbations, trajectory), output)
    raise typer.Exit(0 if summary.success_rate >= require - 1e-12 else 1)
