"""End to end: strategies of the library planned on their robots and default scenes; the
result checked independently of the planner (scene kinematics, regions, collisions,
limits); the same seed reproduces the same trajectory; the CLI's exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from stratgraph_cli.cli.main import app
from stratgraph_cli import resources
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.formats.trajectory import load_trajectory, save_trajectory
from stratgraph_cli.model.constraints import FINGERTIPS, Quantity, is_manipulator
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.planning import plan, planning_pieces
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.world.scene import Scene, SceneObject, default_scene, load_scene
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.regions import region_from_spec
from stratgraph_cli.regions.frames import orientation_to_rotvec
from stratgraph_cli.world import load_robot
from stratgraph_cli.verify import verify_branches, verify_trajectory



def _value_distance(scene, constraint, q: np.ndarray) -> float:
    """Signed distance of a constraint at full configuration q, from the scene's own FK."""
    obj, spec = constraint.obj, constraint.region
    frame = np.eye(4) if spec.frame.is_world else scene.frame_pose(spec.frame.subject, spec.frame.frame, q)
    frame = frame @ spec.frame.offset.matrix()
    if obj.quantity is Quantity.JOINTS:
        joints = scene.robot.manipulators[obj.subject].q_indices
        values = q[joints if obj.indices is None else joints[list(obj.indices)]]
        return float(region_from_spec(spec, Quantity.JOINTS, dim=len(values)).distance(values))
    if obj.frame == FINGERTIPS:  # every fingertip of the hand: the worst one
        return max(float(region_from_spec(spec).distance(np.linalg.solve(frame, np.append(
            scene.frame_pose(obj.subject, tip, q)[:3, 3], 1.0))[:3]))
            for tip in scene.robot.manipulators[obj.subject].fingertips)
    pose = scene.frame_pose(obj.subject, obj.frame, q)
    if obj.quantity is Quantity.POSITION:
        local = np.linalg.solve(frame, np.append(pose[:3, 3], 1.0))[:3]
        return float(region_from_spec(spec).distance(local))
    if spec.kind.value == "Cone":
        own = (0.0, 0.0, 1.0) if is_manipulator(obj.subject) else scene.object(obj.subject).type.axis
        axis = pose[:3, :3] @ np.array(own)
        return float(region_from_spec(spec, Quantity.ORIENTATION).distance(frame[:3, :3].T @ axis))
    rotation = frame[:3, :3].T @ pose[:3, :3]
    return float(region_from_spec(spec, Quantity.ORIENTATION).distance(orientation_to_rotvec(rotation)))


def _scene_with(scene, pick_up):
    """The scene with a picked-up object held as the trajectory says (built independently)."""
    obj = scene.objects[pick_up.object]
    objects = dict(scene.objects)
    objects[obj.name] = SceneObject(obj.name, obj.type, None, pick_up.by, pick_up.grasp, obj.allow_contact)
    return Scene(scene.path, scene.robot, scene.kb, objects, scene.obstacles, scene.start, scene.start_name,
                 scene.bindings)


def check_trajectory(trajectory, tdcsp, robot, scene, tolerance=2e-3):
    """Every sample satisfies the constraints active at its time (eq. 3; position,
    orientation and joint constraints), is collision-free and within joint limits;
    consecutive samples respect the velocity limits; node times meet the arcs' intervals.
    Objects picked up are held from their pick-up time on."""
    nodes = trajectory.node_times
    time_of = {v: nodes[v[: -len(SPLIT_SUFFIX)] if v.endswith(SPLIT_SUFFIX) else v] for v in tdcsp.variables}
    for arc in tdcsp.arcs:
        gap = time_of[arc.target] - time_of[arc.source]
        assert any(lo - 1e-6 <= gap <= hi + 1e-6 for lo, hi in arc.intervals), arc.label
    scenes = [(0.0, scene)]
    for p in sorted(trajectory.pick_ups, key=lambda p: p.time):
        scenes.append((p.time, _scene_with(scenes[-1][1], p)))
    worst = 0.0
    for t, q in zip(trajectory.times, trajectory.positions):
        here = [sc for start, sc in scenes if start <= t + 1e-9][-1]
        assert robot.within_limits(q, 1e-6)
        assert not here.in_collision(q), f"collision at t = {t:.3f} s: {here.collisions(q)}"
        for arc in tdcsp.arcs:
            if time_of[arc.source] - 1e-9 <= t <= time_of[arc.target] + 1e-9:
                for c in arc.constraints:
                    if c.obj.quantity in (Quantity.POSITION, Quantity.ORIENTATION, Quantity.JOINTS):
                        worst = max(worst, _value_distance(here, c, q))
    assert worst <= tolerance, f"a constraint is violated by {worst:.4f}"
    dt = np.diff(trajectory.times)
    speed = np.abs(np.diff(trajectory.positions, axis=0)) / np.maximum(dt, 1e-12)[:, None]
    assert np.all(speed <= robot.velocity_limits * 1.05 + 1e-6)


def test_pour_in_on_the_panda(panda, panda_scene, pour_graph, pour_tdcsp, tmp_path):
    trajectory = plan(pour_tdcsp, panda, panda_scene, seed=1, timeout=30, pieces=planning_pieces(pour_graph), gate=refutation)
    check_trajectory(trajectory, pour_tdcsp, panda, panda_scene)
    assert trajectory.node_times["s"] == 0.0
    assert trajectory.node_times["tilted"] - trajectory.node_times["above"] >= 0.5 - 1e-6
    save_trajectory(trajectory, tmp_path / "pour.json")
    assert load_trajectory(tmp_path / "pour.json").to_dict() == trajectory.to_dict()


def test_the_same_seed_gives_the_same_trajectory(panda, panda_scene, pour_graph, pour_tdcsp):
    pieces = planning_pieces(pour_graph)
    a = plan(pour_tdcsp, panda, panda_scene, seed=4, timeout=30, pieces=pieces, gate=refutation)
    b = plan(pour_tdcsp, panda, panda_scene, seed=4, timeout=30, pieces=pieces, gate=refutation)
    c = plan(pour_tdcsp, panda, panda_scene, seed=5, timeout=30, pieces=pieces, gate=refutation)
    assert np.array_equal(a.positions, b.positions) and a.node_times == b.node_times
    assert not (len(a.times) == len(c.times) and np.array_equal(a.positions, c.positions))


def test_an_unreachable_region_fails_with_the_arc_named(panda, panda_scene, tmp_path):
    from stratgraph_cli.lang.compiler import load_tdcsp

    source = tmp_path / "far.sg"
    source.write_text('use Bottle from "objects"\n'
                      "strategy Far(bottle: Bottle) {\n    start s\n    target t {\n"
                      "        bottle.r in Sphere(r0 = 5 m, r1 = 6 m) at world\n    }\n"
                      "    s -> t [0 s, 5 s] { }\n}\n")
    tdcsp = load_tdcsp(source)
    with pytest.raises(PlanningFailed) as info:
        plan(tdcsp, panda, panda_scene, seed=0, timeout=1.0, gate=refutation)
    assert "node t" in info.value.reason
    # what no goal sample could meet is named: here the one region, out of reach
    assert "no configuration met together `bottle.r in Sphere" in str(info.value), str(info.value)


def test_cli_plans_writes_json_and_reports_exit_codes(tmp_path):
    pour_in = resources.strategies_dir() / "pour_in.sg"
    runner = CliRunner()
    out = tmp_path / "pour.traj.json"
    ok = runner.invoke(app, ["plan", str(pour_in), "--robot", "panda", "--seed", "2", "--timeout", "30", "-o", str(out)])
    assert ok.exit_code == 0, ok.output
    data = json.loads(out.read_text())
    assert data["format"] == "stratgraph.trajectory/1" and data["strategy"] == "PourIn"
    assert data["planner"]["name"] == "tdcsp-rrt" and data["planner"]["seed"] == 2
    bad = runner.invoke(app, ["plan", str(pour_in), "--robot", "panda", "--planner", "prm"])
    assert bad.exit_code == 2 and "--planner" in bad.output
    missing = runner.invoke(app, ["plan", str(tmp_path / "nope.sg"), "--robot", "panda"])
    assert missing.exit_code == 2 and "no such file" in missing.output


def test_pour_in_on_kuka_schunk_the_readme_main_job(pour_graph, pour_tdcsp):
    """`stratgraph plan library/strategies/pour_in.sg --robot kuka-schunk`: both arms move
    (bottle in H1, cup in H2, the cup opening region moving with H2)."""
    robot = load_robot("kuka-schunk")
    scene = load_scene(default_scene(robot), robot)
    trajectory = plan(pour_tdcsp, robot, scene, seed=0, timeout=40, pieces=planning_pieces(pour_graph), gate=refutation)
    check_trajectory(trajectory, pour_tdcsp, robot, scene)
    assert verify_trajectory(trajectory, pour_tdcsp, robot, scene).exit_code == 0
    moved = np.ptp(trajectory.positions, axis=0) > 1e-3
    names = np.array(trajectory.joint_names)
    assert any(n.startswith("H1_") for n in names[moved]) and any(n.startswith("H2_") for n in names[moved])


FIG1_SCENE = """robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.75, 0.0, -0.75]}}
  box: {type: Box, pose: {xyz: [0.45, 0.15, 0.0]}, allow_contact: [H1, G1]}
start: home
bind: {box: box, table: table}
"""

#: Library strategies with a force condition (the force grasp's contact arc).
FORCE_CONDITIONED = {"ForceGrasp"}

LIBRARY = [  # (file, strategy, robot, scene file or None for the robot's default, seed)
    ("powerful_pouring.sg", "PowerfulPouring", "kuka-schunk", None, 0),
    ("force_grasp.sg", "ForceGrasp", "ur5-barrett", None, 0),
    ("d1_two_objects.sg", "D1", "kuka-schunk", "d1_two_objects.yaml", 0),
    ("d2_bypass.sg", "D2_1", "kuka-schunk", "d2_table.yaml", 0),
    ("d2_bypass.sg", "D2_2", "kuka-schunk", "d2_table.yaml", 0),
    ("d2_bypass.sg", "D2_3", "kuka-schunk", "d2_table.yaml", 0),
    ("d3_parallel.sg", "D3", "kuka-schunk", "d3_table.yaml", 0),
    # the hand comes down onto the box (node `reached`) before the box moves: picked up there
    ("fig1_example.sg", "PickAndPlace", "panda", FIG1_SCENE, 0),
]


@pytest.mark.parametrize("source, strategy, robot_name, scene_file, seed", LIBRARY,
                         ids=[f"{v[1]}-{v[2]}" for v in (getattr(row, "values", row) for row in LIBRARY)])
def test_library_strategy_plans_on_its_robot(source, strategy, robot_name, scene_file, seed, tmp_path):
    result = compile_file(resources.strategies_dir() / source)
    graph = expand(result.strategies[strategy], result.available)
    tdcsp = lower(graph)
    robot = load_robot(robot_name)
    if scene_file is None:
        scene_path = default_scene(robot)
    elif "\n" in scene_file:
        scene_path = tmp_path / "scene.yaml"
        scene_path.write_text(scene_file)
    else:
        scene_path = resources.scenes_dir() / scene_file
    scene = load_scene(scene_path, robot)
    trajectory = plan(tdcsp, robot, scene, seed=seed, timeout=40, pieces=planning_pieces(graph), gate=refutation)
    check_trajectory(trajectory, tdcsp, robot, scene)
    report = verify_trajectory(trajectory, tdcsp, robot, scene)  # the independent verifier accepts it
    # a strategy with force conditions cannot be judged from a trajectory alone: the judge
    # refutes nothing and says "unverified", naming only those conditions
    expected = "unverified" if strategy in FORCE_CONDITIONED else "consistent"
    assert report.verdict == expected and not report.issues, report.to_dict()
    assert all("force" in reason for reason in report.unchecked), report.unchecked
    assert len(trajectory.branches) == len(tdcsp.conditions)
    for branch in trajectory.branches:  # a branch starts where the nominal path is at the arc's source
        k = int(np.argmin(np.abs(trajectory.times - trajectory.node_times[branch.source])))
        np.testing.assert_allclose(branch.path.positions[0], trajectory.positions[k], atol=1e-9)
    for branch, branch_report in verify_branches(trajectory, graph, robot, scene):  # the judge accepts each branch
        assert branch_report.verdict == "consistent", (branch.source, branch_report.to_dict())


def test_the_plain_rrt_baseline_plans_free_motions_but_not_constrained_ones(tmp_path):
    """Table II's gap: the baseline finds a motion to a goal region, but not one whose
    whole path must stay in corridors (D2.1)."""
    from stratgraph_cli.lang.compiler import load_tdcsp

    robot = load_robot("kuka-schunk")
    scene = load_scene(resources.scenes_dir() / "d2_table.yaml", robot)
    source = tmp_path / "reach.sg"
    source.write_text('use Box from "objects"\n'
                      "strategy Reach(object: Box) {\n    start s\n    target t {\n"
                      "        object.r in Sphere(r0 = 0 m, r1 = 60 mm) at world * Pose(xyz = [700 mm, -100 mm, 1 m], rpy = [0 deg, 0 deg, 0 deg])\n    }\n"
                      "    s -> t [0 s, 10 s] { }\n}\n")
    reach = load_tdcsp(source)
    trajectory = plan(reach, robot, scene, seed=0, timeout=20, planner="rrt", gate=refutation)
    check_trajectory(trajectory, reach, robot, scene)
    assert trajectory.planner.name == "rrt"
    corridors = load_tdcsp(resources.strategies_dir() / "d2_bypass.sg", "D2_1")
    with pytest.raises(PlanningFailed):
        plan(corridors, robot, scene, seed=0, timeout=2, planner="rrt", gate=refutation)


def test_the_same_seed_gives_the_same_file_in_other_processes(tmp_path):
    """No dependence on string hashing (set or dict order) between runs of the command."""
    import os
    import subprocess
    import sys

    outputs = []
    for hash_seed in ("1", "2"):
        out = tmp_path / f"run{hash_seed}.json"
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        subprocess.run([sys.executable, "-m", "stratgraph_cli", "plan", str(resources.strategies_dir() / "pour_in.sg"),
                        "--robot", "panda", "--seed", "7", "-o", str(out)], check=True, env=env, capture_output=True)
        data = json.loads(out.read_text())
        outputs.append((data["positions"], data["node_times"], data["times"]))
    assert outputs[0] == outputs[1]


def _doubling(levels: int) -> str:
    """Strategies S0 … S<levels>, each S<k> calling S<k-1> twice in a row: 2^levels arcs."""
    lines = ["strategy S0() {", "    start s", "    target t", "    s -> t [1 ms, 1 s]", "}"]
    for k in range(1, levels + 1):
        lines += [f"strategy S{k}() {{", "    start s", "    target t", "    node m", f"    s -> m : S{k - 1}()",
                  f"    m -> t : S{k - 1}()", "}"]
    return "\n".join(lines) + "\n"


def test_a_strategy_beyond_the_planned_size_is_refused_at_once_with_exit_2(tmp_path):
    from stratgraph_cli.planning import MAX_PLANNED_VARIABLES

    source = tmp_path / "doubling.sg"
    source.write_text(_doubling(11))  # 2048 arcs in a row: 2049 time points, check accepts it
    assert CliRunner().invoke(app, ["check", str(source)]).exit_code == 0
    result = CliRunner().invoke(app, ["plan", str(source), "-r", "panda", "--timeout", "5",
                                      "-o", str(tmp_path / "d.json")])
    assert result.exit_code == 2, result.output
    assert f"plan takes at most {MAX_PLANNED_VARIABLES} (the limit on planned size)" in result.output
    assert "Traceback" not in result.output and "planning S11" not in result.output
    assert not (tmp_path / "d.json").exists()
