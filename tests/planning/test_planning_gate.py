"""The planner returns only what ``stratgraph verify`` accepts: the time parameterisation
keeps every motion within the velocity limits, the final gate is the verifier itself,
the force grasp touches the box before grasping it, and every branch verifies on its own."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.formats.trajectory import load_trajectory, save_trajectory
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.planning import Options, branch_tdcsp, plan, planning_pieces
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.planning.postprocess import PathTools
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.world import load_robot


def _problem(source: str, strategy: str, robot_name: str, scene_file: str | None = None):
    result = compile_file(resources.strategies_dir() / source)
    graph = expand(result.strategies[strategy], result.available)
    robot = load_robot(robot_name)
    path = default_scene(robot) if scene_file is None else resources.scenes_dir() / scene_file
    return graph, lower(graph), robot, load_scene(path, robot)


@pytest.fixture(scope="module")
def force_grasp():
    graph, tdcsp, robot, scene = _problem("force_grasp.sg", "ForceGrasp", "ur5-barrett")
    trajectory = plan(tdcsp, robot, scene, seed=0, timeout=40, pieces=planning_pieces(graph), gate=refutation)
    return graph, tdcsp, robot, scene, trajectory


@pytest.fixture(scope="module")
def d2():
    graph, tdcsp, robot, scene = _problem("d2_bypass.sg", "D2_1", "kuka-schunk", "d2_table.yaml")
    return graph, tdcsp, robot, scene, plan(tdcsp, robot, scene, seed=8, timeout=40, pieces=planning_pieces(graph),
                                            gate=refutation)


def test_retime_keeps_every_motion_within_the_velocity_limits_or_reports_none(d2):
    _, tdcsp, robot, scene, _ = d2
    space = PlanningSpace(tdcsp, robot, scene)
    tools = PathTools(space, {}, {}, None)
    rng = np.random.default_rng(3)
    configs = np.array([space.random_configuration(rng) for _ in range(6)])
    need = sum(space.motion_time(a, b) for a, b in zip(configs, configs[1:]))
    # waypoint times far from the motions' needs: the first motion far too fast
    for span, fits in ((1.3 * need, True), (0.9 * need, False)):
        times = np.array([0.0, 0.01, 0.3, 0.5, 0.7, 1.0]) * span
        retimed = tools.retime(times, configs, {tdcsp.start: 0.0, tdcsp.target: span})
        if not fits:
            assert retimed is None
            continue
        assert retimed[0] == 0.0 and retimed[-1] == pytest.approx(span)
        for k in range(len(configs) - 1):
            assert space.motion_time(configs[k], configs[k + 1]) <= (retimed[k + 1] - retimed[k]) * (1 + 1e-9)


def test_the_gate_is_the_verifier(d2):
    _, tdcsp, robot, scene, trajectory = d2
    args = (tdcsp, robot, scene)
    assert refutation(*args, trajectory.times, trajectory.positions, trajectory.node_times) is None
    fast = trajectory.times * 0.4  # the same path in 40 % of the time
    reason = refutation(*args, fast, trajectory.positions, {k: v * 0.4 for k, v in trajectory.node_times.items()})
    assert reason is not None and "velocity limit" in reason
    # one sample swapped for a configuration in collision: found between the planner's checks
    space = PlanningSpace(tdcsp, robot, scene)
    rng = np.random.default_rng(0)
    bad = next(q for q in (space.random_configuration(rng) for _ in range(500)) if space.in_collision(q))
    positions = trajectory.positions.copy()
    positions[len(positions) // 2, space.active_q] = bad
    reason = refutation(*args, trajectory.times, positions, trajectory.node_times)
    assert reason is not None and reason.startswith("collision")


def test_a_plan_that_verify_refutes_is_never_returned(d2):
    graph, tdcsp, robot, scene, _ = d2
    calls = []

    def refute(*args, **kwargs):
        calls.append(args[0].strategy)
        return "collision link – post at 0.400 s"

    with pytest.raises(PlanningFailed) as failure:
        plan(tdcsp, robot, scene, seed=0, timeout=2.0, pieces=planning_pieces(graph), gate=refute)
    assert len(calls) >= 2  # every candidate was judged and searched again
    assert "verify: collision link – post" in failure.value.reason


def test_the_force_grasp_touches_the_box_before_grasping(force_grasp):
    _, _, robot, scene, trajectory = force_grasp
    t_touch = trajectory.node_times["touched"]
    assert t_touch > trajectory.node_times["descending"] + 0.05  # the descent takes time
    k = int(np.argmin(np.abs(trajectory.times - t_touch)))
    q = np.array(scene.start, dtype=float)
    q[[robot.q_index(n) for n in trajectory.joint_names]] = trajectory.positions[k]
    tip = robot.frame_pose(robot.manipulators["H1"].tip_id, q)[:3, 3]
    top = scene.frame_pose("box", "top", q)
    local = np.linalg.solve(top, np.append(tip, 1.0))[:3]  # the tip in the box's top frame
    assert -1e-3 <= local[2] <= 0.02 + 1e-3
    assert np.hypot(local[0], local[1]) <= 0.01 + 1e-3


def test_every_branch_of_the_force_grasp_verifies_on_its_own(force_grasp, tmp_path):
    from stratgraph_cli.verify import verify_branches

    graph, tdcsp, robot, scene, trajectory = force_grasp
    assert len(trajectory.branches) == len(tdcsp.conditions) == 1
    path = tmp_path / "fg.traj.json"
    save_trajectory(trajectory, path)
    loaded = load_trajectory(path)  # the branch's pick-ups survive the file
    for branch, saved in zip(trajectory.branches, loaded.branches):
        assert branch.pick_ups and [p.object for p in saved.pick_ups] == [p.object for p in branch.pick_ups]
        assert branch_tdcsp(graph, saved.source, saved.target).start == saved.source
    for _, report in verify_branches(loaded, graph, robot, scene):
        assert report.consistent, report.to_dict()
    # without its pick-ups the box would stay on the table and the lift fail
    for branch in loaded.branches:
        branch.pick_ups = []
    assert not any(report.consistent for _, report in verify_branches(loaded, graph, robot, scene))


def test_a_branch_is_judged_on_the_nominal_clock_so_a_window_on_its_nodes_is_the_strategy_s(force_grasp):
    import dataclasses

    from stratgraph_cli.verify import verify_branches

    graph, _, robot, scene, trajectory = force_grasp
    [(branch, report)] = verify_branches(trajectory, graph, robot, scene)
    left = float(branch.path.times[0])
    assert left > 0.1  # the branch leaves after the strategy's start
    # a window on the branch's target around its own time there, on the strategy's clock
    at = report.node_times[branch.target]
    windowed = dataclasses.replace(graph, nodes={**graph.nodes, branch.target: dataclasses.replace(
        graph.nodes[branch.target], window=((at - 0.02, at + 0.02),))})
    [(_, kept)] = verify_branches(trajectory, windowed, robot, scene)
    assert kept.consistent, kept.to_dict()
    # the same window counted from the branch's first time is missed
    early = dataclasses.replace(graph, nodes={**graph.nodes, branch.target: dataclasses.replace(
        graph.nodes[branch.target], window=((at - left - 0.02, at - left + 0.02),))})
    [(_, missed)] = verify_branches(trajectory, early, robot, scene)
    assert not missed.consistent


#: A cut node with a window: the second piece starts where the first ended, at 1-6 s.
WINDOWED = """
strategy Windowed() {
    start s
    node m at [1 s, 6 s] {
        H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at start(H1) * Pose(xyz = [0 mm, 150 mm, 0 mm], rpy = [0 deg, 0 deg, 0 deg])
    }
    target t {
        H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at start(H1) * Pose(xyz = [0 mm, 150 mm, -100 mm], rpy = [0 deg, 0 deg, 0 deg])
    }
    s -> m [500 ms, 6 s]
    m -> t [500 ms, 6 s]
}
"""


def test_a_later_piece_is_judged_on_the_strategy_clock_so_a_window_at_its_start_holds():
    from stratgraph_cli.lang.compiler import compile_text
    from stratgraph_cli.verify import verify_trajectory

    result = compile_text(WINDOWED, "windowed.sg")
    graph = expand(result.strategies["Windowed"], result.available)
    tdcsp, robot = lower(graph), load_robot("panda")
    scene = load_scene(default_scene(robot), robot)
    pieces = planning_pieces(graph)
    assert len(pieces) == 2 and pieces[1].start == "m"
    trajectory = plan(tdcsp, robot, scene, seed=0, timeout=30, pieces=pieces, gate=refutation)
    assert 1.0 <= trajectory.node_times["m"] <= 6.0
    assert verify_trajectory(trajectory, tdcsp, robot, scene).verdict == "consistent"
    # the second piece alone, on the strategy's clock: its start m is in its window
    later = trajectory.times >= trajectory.node_times["m"] - 1e-9
    times, positions = trajectory.times[later], trajectory.positions[later]
    nodes = {k: v for k, v in trajectory.node_times.items() if k in ("m", "t")}
    assert refutation(pieces[1], robot, scene, times, positions, nodes) is None


RISING_FROM_M = Path(__file__).resolve().parents[1] / "data" / "rising_from_m.sg"


def test_a_joined_path_that_verify_refutes_has_its_pieces_planned_again():
    # two pieces (at m); with planner seed 1 and the goal roots drawn as they were when this
    # was found (none pushed out of collision: 1 seed in 12 then, none of 80 now), the first
    # joined path breaks the least speed, which only the gate sees: the pieces are planned
    # again, not the plan failed
    result = compile_file(RISING_FROM_M)
    graph = expand(result.strategies["Floor"], result.available)
    tdcsp, robot = lower(graph), load_robot("panda")
    scene = load_scene(resources.scenes_dir() / "panda_constrained.yaml", robot)
    verdicts = []

    def judge(*args, **kwargs):
        verdict = refutation(*args, **kwargs)
        if args[0].strategy == "Floor":
            verdicts.append(verdict)
        return verdict

    trajectory = plan(tdcsp, robot, scene, seed=1, timeout=30, pieces=planning_pieces(graph), gate=judge,
                      options=Options(goal_separation=False))
    assert len(verdicts) >= 2 and verdicts[0] is not None and verdicts[-1] is None
    assert refutation(tdcsp, robot, scene, trajectory.times, trajectory.positions, trajectory.node_times) is None
    # a joined path refuted every time: the pieces are planned again until the timeout, and
    # the failure says why
    wholes = []

    def refuse_whole(*args, **kwargs):
        if args[0].strategy == "Floor":
            wholes.append(1)
            return "collision link – post at 0.400 s"
        return refutation(*args, **kwargs)

    with pytest.raises(PlanningFailed) as failure:
        plan(tdcsp, robot, scene, seed=1, timeout=3, pieces=planning_pieces(graph), gate=refuse_whole)
    assert len(wholes) >= 2 and failure.value.reason == "refuted by verify: collision link – post at 0.400 s"
