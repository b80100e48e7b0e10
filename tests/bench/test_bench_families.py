"""Generated problem families (stratgraph_cli.bench.generate): reproducible from the seed,
feasible by the judge's reckoning, and solvable end to end as a user would (plan, verify)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from stratgraph_cli.bench.families import FAMILIES
from stratgraph_cli.bench.generate import generate, generate_problem
from stratgraph_cli.bench.generated import load_problem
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


def _judge_witness(problem):
    """Verify's own checks along the witness path (its samples and the midpoints of its
    steps): colliding samples, and per arc (node) the samples of its part of the path
    (its sample) where one of its constraints fails."""
    from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
    from stratgraph_cli.pipeline import Strategy, Task
    from stratgraph_cli.verify.robot_checks import collision_sweep
    from stratgraph_cli.verify.robot_values import RobotConstraints

    task = Task.create(Strategy.load(problem.strategy_file, problem.name), problem.robot, problem.scene_file)
    robot, scene = task.robot, task.scene
    walk = np.array(problem.witness)
    dense = np.empty((2 * len(walk) - 1, walk.shape[1]))
    dense[0::2], dense[1::2] = walk, 0.5 * (walk[1:] + walk[:-1])
    times = np.array(problem.witness_times)
    grid = np.empty(len(dense))
    grid[0::2], grid[1::2] = times, 0.5 * (times[1:] + times[:-1])
    configs = np.tile(scene.start, (len(dense), 1))
    configs[:, [robot.q_index(j) for j in problem.joints]] = dense
    constraints = RobotConstraints(task.tdcsp, robot, scene)
    colliding, tracks = collision_sweep(scene.collision_world(), configs, sorted(constraints.frames))
    names = ["s"] + [f"m{k}" for k in range(1, len(problem.witness_nodes) - 1)] + ["t"]
    marks = dict(zip(names, (2 * i for i in problem.witness_nodes)))
    by_index = {a.index: a for a in task.tdcsp.arcs}
    violated = []
    for trace in constraints.traces(grid, configs, tracks):
        arc = by_index[trace.arc]
        a, b = arc.source.removesuffix(SPLIT_SUFFIX), arc.target.removesuffix(SPLIT_SUFFIX)
        part = slice(marks[a], marks[a] + 1) if arc.node is not None else slice(marks[a], marks[b] + 1)
        bad = np.flatnonzero(~trace.holds(len(grid))[part])
        if len(bad):
            violated.append((str(trace.constraint), int(bad[0]) + part.start))
    return np.flatnonzero(colliding).tolist(), violated, grid[[marks[n] for n in names]], robot


@pytest.mark.parametrize("family", FAMILIES)
def test_the_witness_is_a_path_the_judge_accepts(tmp_path, family):
    """Feasible by construction: the witness passes start, via and goal, is free of
    collision and meets every arc's constraints by verify's checks, reaches the via
    within the window at the joint speed limits, and the first obstacle cuts the
    straight line between two consecutive hand positions (the witness goes around)."""
    from stratgraph_cli.bench.generate import _cuts
    from stratgraph_cli.world.scene import load_scene

    for seed in (7, 8):
        problem = generate_problem(family, seed, tmp_path)
        walk = np.array(problem.witness)
        assert [tuple(walk[i]) for i in problem.witness_nodes] == list(problem.configurations)
        colliding, violated, node_times, robot = _judge_witness(problem)
        assert colliding == [] and violated == [], (problem.folder, colliding, violated)
        times = np.array(problem.witness_times)
        columns = [robot.q_index(j) for j in problem.joints]
        speed = np.abs(np.diff(walk, axis=0)) / np.diff(times)[:, None]
        assert np.all(speed <= robot.velocity_limits[columns] + 1e-9)
        assert np.abs(np.diff(walk, axis=0)).max() <= 0.04 + 1e-12
        if family == "two-arc":
            window = problem.strategy_file.read_text().split("s -> m1 [")[1].split("]")[0]
            lo, hi = (float(x.strip().removesuffix(" s")) for x in window.split(","))
            assert lo <= node_times[1] - node_times[0] <= hi
        first = yaml.safe_load(problem.scene_file.read_text())["obstacles"][0]
        box = (np.array(first["size"]), np.array(first["pose"]["xyz"]), first["pose"]["rpy"][2])
        start = load_scene(problem.scene_file, robot).start
        hands = []
        for q in problem.configurations:
            full = start.copy()
            full[columns] = q
            hands.append(robot.frame_pose(robot.manipulators["H1"].tip_id, full)[:3, 3])
        assert any(_cuts(*box, a, b) for a, b in zip(hands, hands[1:])), problem.folder


def test_the_judge_sees_a_bent_witness_leave_the_slab(tmp_path):
    problem = generate_problem("slab", 5, tmp_path)
    walk = [list(q) for q in problem.witness]
    walk[len(walk) // 2][1] += 0.2  # the shoulder, mid-path: the hand leaves the 2 mm slab
    moved = type(problem)(*(getattr(problem, f) for f in ("family", "seed", "robot", "name", "folder", "joints",
                                                          "configurations", "witness_times")),
                          tuple(tuple(q) for q in walk), problem.witness_nodes)
    _, violated, _, _ = _judge_witness(moved)
    assert any("Cube" in c for c, _ in violated)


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
    spec.write_text("name: families\nkind: generated\nfamily: all\ncount: 99999999999\n")
    with pytest.raises(InputError, match="families.yaml: `count` is 99999999999, over the limit of 10000 problems"):
        resolve_experiments([str(spec)])
    assert sorted(p.name for p in (tmp_path / "families").iterdir()) == ["box-62", "cone-60", "slab-61"]  # none more


def test_bench_generate_plans_the_problems_of_a_seed_and_sums_them_up_per_family(tmp_path, monkeypatch):
    # #15's command: `stratgraph bench --generate panda-constrained --count N --seed S`
    monkeypatch.chdir(tmp_path)
    result = run("bench", "--generate", "panda-constrained", "--count", 2, "--seed", 70, "--runs", 1)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (tmp_path / "generated").iterdir()) == ["cone-70", "slab-71"]
    assert (tmp_path / "generated" / "slab-71" / "problem.json").is_file()
    summary = result.output.split("per family:", 1)[1]
    assert "cone (tdcsp-rrt): 1/1 consistent" in summary and "slab (tdcsp-rrt): 1/1 consistent" in summary
    # the same seeds load the same problems again, and the runs done are skipped on --resume
    again = run("bench", "--resume", "bench-results.jsonl")
    assert again.exit_code == 0 and "(2 of 2 runs there already)" in again.output, again.output
    wrong = run("bench", "--generate", "spiral")
    assert wrong.exit_code == 2 and "--generate: expected one of cone, slab" in wrong.output
    alone = run("bench", "--count", 5)
    assert alone.exit_code == 2 and "--count and --into go with --generate FAMILY" in alone.output


def test_bench_generate_refuses_a_bad_request_and_a_damaged_problem_in_one_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    zero = run("bench", "--generate", "cone", "--count", 0)
    assert zero.exit_code == 2 and "--count: expected a positive number" in zero.output
    assert "generating" not in zero.output  # refused before it announces any work
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    nowhere = run("bench", "--generate", "cone", "--count", 1, "--into", blocked / "sub")
    assert nowhere.exit_code == 2 and "cannot write the generated problems there" in nowhere.output
    assert "Traceback" not in nowhere.output
    generate_problem("cone", 0, tmp_path / "generated")
    damaged = tmp_path / "generated" / "cone-0" / "problem.json"
    for text, cause in (('{"family": ', "problem.json:1:12: not valid JSON"),
                        ('{"family": "cone"}', "not a generated problem (no field `seed`"),
                        ("[1]", "not a generated problem (AttributeError")):
        damaged.write_text(text)
        result = run("bench", "--generate", "cone", "--count", 1)
        assert result.exit_code == 2 and cause in result.output, result.output
        assert "Traceback" not in result.output
