"""Generated problem families (stratgraph_cli.bench.generate): reproducible from the seed,
feasible by the judge's reckoning, and solvable end to end as a user would (plan, verify)."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.bench.families import FAMILIES
from stratgraph_cli.bench.generate import generate, generate_problem, load_problem
from stratgraph_cli.errors import InputError

from bench_data import run

FILES = ("problem.sg", "scene.yaml", "experiment.yaml", "problem.json")


def test_the_same_family_and_seed_give_the_same_files(tmp_path):
    for family in ("slab", "two-arc"):
        a = generate_problem(family, 31, tmp_path / "a")
        b = generate_problem(family, 31, tmp_path / "b")
        for name in FILES:
            assert (a.folder / name).read_bytes() == (b.folder / name).read_bytes(), name
    assert (tmp_path / "a" / "slab-31" / "problem.sg").read_text() != \
        generate_problem("slab", 32, tmp_path / "c").strategy_file.read_text()


def test_generate_cycles_the_families_and_robots(tmp_path):
    problems = generate("all", 6, 40, tmp_path)
    assert [p.family for p in problems] == [*FAMILIES, FAMILIES[0]]
    assert {p.robot for p in problems} == {"panda", "ur5-barrett", "baxter"}
    assert load_problem(problems[4].folder) == problems[4]


def test_an_unknown_family_is_a_one_line_input_error(tmp_path):
    with pytest.raises(InputError, match="unknown family 'plane'.*cone, slab, box"):
        generate_problem("plane", 0, tmp_path)


def _judge_configurations(problem):
    """Per witness configuration (start, via, goal): colliding pairs and the constraints
    (of the arcs and nodes that meet there) violated, all as verify computes them."""
    from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
    from stratgraph_cli.pipeline import Strategy, Task
    from stratgraph_cli.verify.robot_checks import collision_sweep, colliding_pairs
    from stratgraph_cli.verify.robot_values import RobotConstraints

    task = Task.create(Strategy.load(problem.strategy_file, problem.name), problem.robot, problem.scene_file)
    robot, scene = task.robot, task.scene
    configs = np.tile(scene.start, (len(problem.configurations), 1))
    columns = [robot.q_index(j) for j in problem.joints]
    configs[:, columns] = np.array(problem.configurations)
    constraints = RobotConstraints(task.tdcsp, robot, scene)
    world = scene.collision_world()
    _, tracks = collision_sweep(world, configs, sorted(constraints.frames))
    traces = constraints.traces(np.arange(len(configs), dtype=float), configs, tracks)
    ends = {a.index: {a.source.removesuffix(SPLIT_SUFFIX), a.target.removesuffix(SPLIT_SUFFIX)}
            for a in task.tdcsp.arcs}
    nodes = ["s"] + [f"m{k}" for k in range(1, len(configs) - 1)] + ["t"]
    out = []
    for k, node in enumerate(nodes):
        violated = [str(t.constraint) for t in traces if node in ends[t.arc] and not t.holds(len(configs))[k]]
        out.append((colliding_pairs(world, configs[k]), violated))
    return out


@pytest.mark.parametrize("family", FAMILIES)
def test_start_via_and_goal_meet_their_constraints_free_of_collision_by_the_judge(tmp_path, family):
    for seed in (3, 4):
        problem = generate_problem(family, seed, tmp_path)
        checks = _judge_configurations(problem)
        assert len(checks) == (3 if family == "two-arc" else 2)
        for pairs, violated in checks:
            assert pairs == [] and violated == [], (problem.folder, pairs, violated)


def test_the_judge_sees_a_moved_goal_violate_the_slab(tmp_path):
    problem = generate_problem("slab", 5, tmp_path)
    goal = np.array(problem.configurations[-1])
    goal[1] += 0.2  # the shoulder: the hand leaves the 2 mm slab
    moved = type(problem)(problem.family, problem.seed, problem.robot, problem.name, problem.folder,
                          problem.joints, (problem.configurations[0], tuple(goal)))
    _, violated = _judge_configurations(moved)[-1]
    assert any("Cube" in c for c in violated)


def test_five_generated_problems_plan_and_verify_through_the_cli(tmp_path):
    for problem in generate("all", 5, 1, tmp_path):
        trajectory = tmp_path / f"{problem.family}.traj.json"
        planned = run("plan", problem.strategy_file, "--scene", problem.scene_file, "--timeout", 30,
                      "--seed", 0, "-o", trajectory)
        assert planned.exit_code == 0, (problem.folder, planned.output)
        verified = run("verify", trajectory, "--strategy", problem.strategy_file)
        assert verified.exit_code == 0 and "consistent" in verified.output, (problem.folder, verified.output)


def test_an_experiment_of_kind_generated_is_its_problems(tmp_path):
    from stratgraph_cli.bench.experiment import resolve_experiments

    spec = tmp_path / "families.yaml"
    spec.write_text("name: families\nkind: generated\nfamily: all\ncount: 3\nseed: 60\ntimeout: 7\n")
    experiments = resolve_experiments([str(spec)])
    assert [e.name for e in experiments] == ["cone-60", "slab-61", "box-62"]
    assert all(e.kind == "peer" and e.timeout == 7 and e.runs == 1 for e in experiments)
    assert experiments[1].strategy_file == tmp_path / "families" / "slab-61" / "problem.sg"
    spec.write_text("name: families\nkind: generated\nfamily: all\ncount: 0\n")
    with pytest.raises(InputError, match="families.yaml: `count` must be a positive integer, got 0"):
        resolve_experiments([str(spec)])
