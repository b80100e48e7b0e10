"""The judge in a process of its own: ``python -m stratgraph_cli.verify.worker``.

The bench's success column is this process's verdict on the trajectory file a planner
wrote. It reads one request per line on stdin, a JSON object::

    {"trajectory": "run.json", "strategy": "pour_in.sg", "name": "PourIn",
     "robot": "kuka-schunk", "scene": "/…/kitchen_pour.yaml"}

and answers each with one JSON line on stdout: ``verdict`` (``consistent``,
``inconsistent``, ``unverified``, or ``error`` for a request it could not judge),
``why`` (the first issue, of the trajectory or of a branch), ``branches`` (how many were
judged), ``seconds`` (wall time of the judgement) and ``planning_loaded`` (whether any
planning or learning module is loaded in this process: never, unless something is
wrong). Every request loads the strategy, robot and scene from their files anew; no
object of one judgement is reused by the next. The process ends at the end of stdin.
"""

from __future__ import annotations

import json
import sys
import time as wallclock

from stratgraph_cli.errors import InputError

#: Packages whose code the judge must not run (the defendants).
FOREIGN = ("stratgraph_cli.planning", "stratgraph_cli.learning", "stratgraph_cli.bench", "stratgraph_cli.peers")


def foreign_loaded() -> list[str]:
    """The modules of :data:`FOREIGN` loaded in this process."""
    return sorted(m for m in sys.modules if m.startswith(FOREIGN))


def judge_file(request: dict) -> dict:
    """The verdict on one request (see the module documentation); InputError for a bad one."""
    from stratgraph_cli.formats.trajectory import load_trajectory
    from stratgraph_cli.problem import Task
    from stratgraph_cli.verify.branches import verify_branches
    from stratgraph_cli.verify.verifier import verify_trajectory

    started = wallclock.monotonic()
    if not isinstance(request, dict) or not isinstance(request.get("trajectory"), str) \
            or not isinstance(request.get("strategy"), str):
        raise InputError("a judge request is a JSON object with `trajectory` and `strategy` files")
    source = request["trajectory"]
    trajectory = load_trajectory(source)
    task = Task.for_trajectory(trajectory, request["strategy"], name=request.get("name"),
                               robot=request.get("robot"), scene=request.get("scene"), source=source)
    reports = [verify_trajectory(trajectory, task.tdcsp, task.robot, task.scene, source=source)]
    branches = verify_branches(trajectory, task.strategy.graph, task.robot, task.scene, source=source)
    reports += [report for _, report in branches]
    worst = next((r for r in reports if r.verdict == "inconsistent"), None) or \
        next((r for r in reports if r.verdict == "unverified"), reports[0])
    why = worst.first_issue(digits=2)
    if worst is not reports[0] and why:
        why = f"branch {worst.strategy}: {why}"
    return {"verdict": worst.verdict, "why": why, "branches": len(branches),
            "seconds": wallclock.monotonic() - started}


def answer(line: str) -> dict:
    """The reply to one request line; never raises for bad input or a failed judgement."""
    try:
        reply = judge_file(json.loads(line))
    except (InputError, ValueError) as exc:
        reply = {"verdict": "error", "why": f"{type(exc).__name__}: {exc}" if not isinstance(exc, InputError)
                 else str(exc), "branches": 0, "seconds": 0.0}
    except Exception as exc:  # a bug of the judge: say where, keep judging
        reply = {"verdict": "error", "why": f"judge crashed: {type(exc).__name__}: {exc}", "branches": 0,
                 "seconds": 0.0}
    reply["planning_loaded"] = bool(foreign_loaded())
    return reply


def main() -> None:
    """Answer every request line of stdin on stdout, one line each, in order."""
    for line in sys.stdin:
        if line.strip():
            sys.stdout.write(json.dumps(answer(line)) + "\n")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
