"""Random, seeded constrained problems written as the files a user has (``problem.sg``,
``scene.yaml`` with the start, ``experiment.yaml`` for ``stratgraph bench``).

Problem ``(family, seed)`` (families: :mod:`stratgraph_cli.bench.families`) is drawn by
a generator seeded with both, on robot ``ROBOTS[seed % 3]``:

1. a start: the arm H1's joints uniform in their limits (the other joints at the
   robot's ``home``), the hand in the robot's workspace box, no self-collision;
2. the regions of the family around the start hand (so the start meets them);
3. a via point (``two-arc``) and a goal: configurations projected onto the arc's
   constraints (Newton, :class:`~stratgraph_cli.planning.projection.Projector`) from
   random ones, the hand 0.25-0.6 m away from the previous one, in the workspace, free
   of collision; the node there constrains the hand to a 20 mm sphere;
4. a witness per arc (:mod:`stratgraph_cli.bench.witness`): a projected walk on the
   arc's constraints from its start through a random bend to its end, checked densely;
   the two-arc window is drawn so the timed witness reaches the via within it;
5. obstacles: a wall, shelf board or box across the straight line between the hand
   positions (one of them must cut it) and up to two more nearby, each shrunk until
   the witness (every sample and step midpoint, start, via and goal among them) is
   free of it, else redrawn.

The written files are loaded again as ``stratgraph plan`` loads them, and the problem
is kept only if start, via, goal and the witness then meet their constraints and are
collision free; else the draw starts over (bounded by :data:`ATTEMPTS`). So every kept
problem is feasible: the witness (in ``problem.json``) solves it. No problem is kept or
dropped by what a planner does. The same seed gives the same files.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from stratgraph_cli.bench.families import FAMILIES, ROBOTS, Region, RobotSetup, box, path_regions, strategy_text
from stratgraph_cli.bench.witness import arc_witness, dense_fault, timed
from stratgraph_cli.errors import InputError
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.files import write_atomic

ATTEMPTS = 400
GOAL_TRIES = 40
DISTANCE = (0.25, 0.6)  # m between consecutive hand positions
TIME_LIMIT = 10.0  # s per run in the experiment file
_ROBOTS: dict[str, object] = {}


@dataclass(frozen=True)
class Problem:
    """A generated problem's files and its witness configurations (arm H1's joints)."""

    family: str
    seed: int
    robot: str
    name: str
    folder: Path
    joints: tuple[str, ...]
    configurations: tuple[tuple[float, ...], ...]  # start, (via,) goal
    #: the witness path: its times (s), samples (H1's joints), and the sample of each node
    witness_times: tuple[float, ...] = ()
    witness: tuple[tuple[float, ...], ...] = ()
    witness_nodes: tuple[int, ...] = ()

    @property
    def strategy_file(self) -> Path:
        return self.folder / "problem.sg"

    @property
    def scene_file(self) -> Path:
        return self.folder / "scene.yaml"

    @property
    def experiment_file(self) -> Path:
        return self.folder / "experiment.yaml"


def _robot(name: str):
    from stratgraph_cli.world import load_robot

    if name not in _ROBOTS:
        _ROBOTS[name] = load_robot(name)
    return _ROBOTS[name]


def _scene_text(robot, q_full: np.ndarray, obstacles: list[tuple[str, str, np.ndarray, np.ndarray, float]],
                title: str) -> str:
    start = ", ".join(f"{j}: {q_full[robot.q_index(j)]:.6f}" for j in robot.joint_names)
    lines = [f"# {title}", f"robot: {robot.name}", f"start: {{{start}}}"]
    if obstacles:
        lines.append("obstacles:")
        for name, shape, size, xyz, yaw in obstacles:
            lines.append(f"  - {{name: {name}, shape: {shape}, size: [{', '.join(f'{s:.4f}' for s in size)}], "
                         f"pose: {{xyz: [{', '.join(f'{x:.4f}' for x in xyz)}], rpy: [0.0, 0.0, {yaw:.4f}]}}}}")
    return "\n".join(lines) + "\n"


class _Draw:
    """One attempt at a problem: the robot, its arm, and a scene of the start."""

    def __init__(self, setup: RobotSetup, rng: np.random.Generator) -> None:
        self.setup, self.rng = setup, rng
        self.robot = _robot(setup.name)
        arm = self.robot.manipulators["H1"]
        self.tip = arm.tip_id
        self.columns = np.array([self.robot.q_index(j) for j in arm.joints])
        self.joints = tuple(arm.joints)
        self.home = self.robot.configuration("home")

    def full(self, q: np.ndarray) -> np.ndarray:
        out = self.home.copy()
        out[self.columns] = q
        return out

    def hand(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        pose = self.robot.frame_pose(self.tip, self.full(q))
        return pose[:3, 3].copy(), pose[:3, 2].copy()

    def start(self) -> np.ndarray | None:
        lower, upper = self.robot.lower[self.columns], self.robot.upper[self.columns]
        for _ in range(200):
            q = self.rng.uniform(lower, upper)
            if self.setup.holds(self.hand(q)[0]) and not self.robot.in_collision(self.full(q)):
                return q
        return None

    def space(self, text: str, q_start: np.ndarray, folder: Path):
        """The planner's space of a strategy text in the scene of ``q_start`` (no obstacles)
        and the evaluators of its arcs' constraints (node constraints left out)."""
        from stratgraph_cli.problem import Strategy, Task
        from stratgraph_cli.planning.space import PlanningSpace

        scene = folder / "draft.yaml"
        write_atomic(scene, _scene_text(self.robot, self.full(q_start), [], "draft"))
        task = Task.create(Strategy.from_text(text, str(folder / "draft.sg")), self.robot, scene)
        space = PlanningSpace(task.tdcsp, task.robot, task.scene)
        path = [c for arc in task.tdcsp.arcs if arc.node is None for c in arc.constraints]
        return space, tuple(e for e in (space.compile(c) for c in path) if e.plannable)

    def next_point(self, space, evaluators, q_from: np.ndarray) -> np.ndarray | None:
        """A configuration meeting ``evaluators``, its hand 0.25-0.6 m from ``q_from``'s."""
        from stratgraph_cli.planning.projection import Projector

        projector = Projector(space.kin, space.lower, space.upper)
        p_from = self.hand(q_from)[0]
        for k in range(GOAL_TRIES):
            seed = (np.clip(q_from + self.rng.normal(0.0, 0.8, len(q_from)), space.lower, space.upper)
                    if k % 2 == 0 else space.random_configuration(self.rng))
            q = projector.project(seed, evaluators)
            if q is None or np.any(q < space.lower) or np.any(q > space.upper):
                continue
            p = self.hand(q)[0]
            if (DISTANCE[0] <= np.linalg.norm(p - p_from) <= DISTANCE[1] and self.setup.holds(p)
                    and not space.in_collision(q)):
                return q
        return None


def _obstacle(rng: np.random.Generator, kind: str, a: np.ndarray, b: np.ndarray, centre: np.ndarray):
    """(shape, size, xyz, yaw) of a wall across a→b, a shelf board, or a box at ``centre``."""
    along = b - a
    yaw = float(np.arctan2(along[1], along[0]))
    if kind == "wall":
        size = np.array([rng.uniform(0.02, 0.04), rng.uniform(0.12, 0.3), rng.uniform(0.12, 0.35)])
    elif kind == "shelf":
        size = np.array([rng.uniform(0.15, 0.3), rng.uniform(0.2, 0.4), 0.02])
    else:
        size = rng.uniform(0.06, 0.14, size=3)
    return "box", size, centre, yaw


def _cuts(size: np.ndarray, xyz: np.ndarray, yaw: float, a: np.ndarray, b: np.ndarray) -> bool:
    """Does the segment a→b pass through the box (size m, centre xyz, yaw rad)?"""
    c, s = np.cos(yaw), np.sin(yaw)
    for t in np.linspace(0.0, 1.0, 41):
        d = a + t * (b - a) - xyz
        local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])
        if np.all(np.abs(local) <= size / 2):
            return True
    return False


def _obstacles(draw: _Draw, configs: list[np.ndarray], walk: np.ndarray, folder: Path) -> list | None:
    """Obstacles between consecutive hand positions of ``configs``, clear of the witness
    ``walk`` (its samples and the midpoints of its steps)."""
    from stratgraph_cli.world.scene import load_scene

    rng = draw.rng
    hands = [draw.hand(q)[0] for q in configs]
    dense = np.vstack([walk, 0.5 * (walk[1:] + walk[:-1])])
    chosen: list = []
    wanted = 1 + int(rng.integers(0, 3))
    for k in range(wanted * 6):
        if len(chosen) == wanted:
            break
        leg = int(rng.integers(0, len(hands) - 1))
        a, b = hands[leg], hands[leg + 1]
        blocker = not chosen
        kind = str(rng.choice(("wall", "box")) if blocker else rng.choice(("wall", "shelf", "box")))
        spread = 0.03 if blocker else 0.15
        centre = a + rng.uniform(0.35, 0.65) * (b - a) + rng.normal(0.0, spread, 3)
        if kind == "shelf":
            centre[2] += rng.choice((-1.0, 1.0)) * rng.uniform(0.06, 0.15)
        shape, size, xyz, yaw = _obstacle(rng, kind, a, b, centre)
        for _ in range(4):
            if blocker and not _cuts(size, xyz, yaw, a, b):
                break
            candidate = [*chosen, (f"{kind}{k + 1}", shape, size, xyz, yaw)]
            path = folder / "draft_obstacles.yaml"
            write_atomic(path, _scene_text(draw.robot, draw.full(configs[0]), candidate, "draft"))
            scene = load_scene(path, draw.robot)
            if not any(scene.in_collision(draw.full(q)) for q in dense):
                chosen = candidate
                break
            size = size * 0.7
    return chosen if chosen else None


def _check(problem: Problem) -> str | None:
    """Why the written problem is not valid as ``plan`` loads it (None: it is)."""
    from stratgraph_cli.problem import Strategy, Task
    from stratgraph_cli.planning.space import PlanningSpace

    task = Task.create(Strategy.load(problem.strategy_file, problem.name), problem.robot, problem.scene_file)
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    if list(space.joint_names) != list(problem.joints):
        return f"planned joints {space.joint_names} are not H1's"
    configs = [np.array(c) for c in problem.configurations]
    nodes = ["s"] + [f"m{k}" for k in range(1, len(configs) - 1)] + ["t"]
    for q, node in zip(configs, nodes):
        if space.in_collision(q):
            return f"{node} in collision"
        for arc in task.tdcsp.arcs:
            ends = {arc.source.removesuffix(SPLIT_SUFFIX), arc.target.removesuffix(SPLIT_SUFFIX)}
            if node not in ends:
                continue
            for c in arc.constraints:
                e = space.compile(c)
                space.kin.update(q)
                if e.plannable and not e.satisfied(space.kin):
                    return f"{node} violates {c}"
    return _witness_fault(problem, task, space, nodes)


def _witness_fault(problem: Problem, task, space, nodes: list[str]) -> str | None:
    """Why the witness is no path of the written problem (None: it is one)."""
    walk, marks = np.array(problem.witness), list(problem.witness_nodes)
    if len(marks) != len(nodes) or np.any(walk[marks] != np.array(problem.configurations)):
        return "the witness does not pass through start, via and goal"
    for a, b, i, j in zip(nodes, nodes[1:], marks, marks[1:]):
        arcs = [arc for arc in task.tdcsp.arcs if arc.node is None
                and (arc.source.removesuffix(SPLIT_SUFFIX), arc.target.removesuffix(SPLIT_SUFFIX)) == (a, b)]
        evaluators = tuple(e for e in (space.compile(c) for arc in arcs for c in arc.constraints) if e.plannable)
        fault = dense_fault(space, evaluators, walk[i:j + 1])
        if fault is not None:
            return f"witness {a} -> {b}: {fault}"
    return None


def generate_problem(family: str, seed: int, out: Path) -> Problem:
    """Draw problem ``(family, seed)`` and write it into ``out/<family>-<seed>/``."""
    if family not in FAMILIES:
        raise InputError(f"--generate: unknown family {family!r} (known: {', '.join(FAMILIES)}, all)")
    rng = np.random.default_rng([FAMILIES.index(family), seed])
    setup = ROBOTS[seed % len(ROBOTS)]
    name = f"{family.replace('-', '_').title().replace('_', '')}{seed}"
    folder = Path(out) / f"{family}-{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    title = f"generated problem {family}-{seed} on {setup.name} (stratgraph_cli.bench.generate)"
    for _ in range(ATTEMPTS):
        problem = _attempt(family, seed, setup, rng, name, folder, title)
        if problem is not None and _check(problem) is None:
            for draft in ("draft.yaml", "draft_obstacles.yaml"):
                (folder / draft).unlink(missing_ok=True)
            return problem
    raise InputError(f"--generate: no valid problem {family}-{seed} in {ATTEMPTS} attempts")


def _attempt(family: str, seed: int, setup: RobotSetup, rng, name: str, folder: Path, title: str) -> Problem | None:
    draw = _Draw(setup, rng)
    q_s = draw.start()
    if q_s is None:
        return None
    p_s, axis = draw.hand(q_s)
    first: list[Region] = path_regions(family, p_s, axis, rng)
    wide = (0.0, 30.0)
    space, evaluators = draw.space(strategy_text(name, title, [(first, wide)], [p_s]), q_s, folder)
    q_next = draw.next_point(space, evaluators, q_s)
    if q_next is None:
        return None
    walk = arc_witness(draw, space, evaluators, q_s, q_next)
    if walk is None:
        return None
    configs, legs, arcs = [q_s, q_next], [walk], [(first, wide)]
    if family == "two-arc":
        p_m = draw.hand(q_next)[0]
        lo = round(float(rng.uniform(0.3, 1.0)), 2)
        reach = float(sum(space.motion_time(walk[i - 1], walk[i]) for i in range(1, len(walk))))
        arcs = [(first, (lo, round(lo + max(2.0, 3.0 * reach), 2))), ([box(p_m, rng)], wide)]
        space2, evaluators2 = draw.space(strategy_text(name, title, [arcs[1]], [p_m]), q_next, folder)
        q_goal = draw.next_point(space2, evaluators2, q_next)
        walk2 = None if q_goal is None else arc_witness(draw, space2, evaluators2, q_next, q_goal)
        if walk2 is None:
            return None
        configs.append(q_goal)
        legs.append(walk2)
    witness = timed(space, legs, [window for _, window in arcs])
    if witness is None:
        return None
    times, samples, marks = witness
    obstacles = _obstacles(draw, configs, samples, folder)
    if obstacles is None:
        return None
    targets = [draw.hand(q)[0] for q in configs[1:]]
    write_atomic(folder / "problem.sg", strategy_text(name, title, arcs, targets))
    write_atomic(folder / "scene.yaml", _scene_text(draw.robot, draw.full(q_s), obstacles, title))
    write_atomic(folder / "experiment.yaml", (
        f"# {title}\nname: {family}-{seed}\ntitle: {family} on {setup.name}, seed {seed}\nkind: peer\n"
        f"strategy: {{file: problem.sg, name: {name}}}\nrobot: {setup.name}\nscene: scene.yaml\n"
        f"timeout: {TIME_LIMIT:g}\nruns: 1\nplanners: [tdcsp-rrt]\n"))
    problem = Problem(family, seed, setup.name, name, folder, draw.joints,
                      tuple(tuple(float(x) for x in q) for q in configs), tuple(float(t) for t in times),
                      tuple(tuple(float(x) for x in q) for q in samples), tuple(marks))
    write_atomic(folder / "problem.json", json.dumps({
        "family": family, "seed": seed, "robot": setup.name, "strategy": name, "joints": list(draw.joints),
        "configurations": [list(c) for c in problem.configurations],
        "witness": {"nodes": list(marks), "times": list(problem.witness_times),
                    "configurations": [list(c) for c in problem.witness]}}, indent=1) + "\n")
    return problem


def generate(family: str, count: int, seed: int, out: Path) -> list[Problem]:
    """``count`` problems with seeds ``seed .. seed + count - 1``; family ``all`` cycles
    through every family (problem k: family k mod 5)."""
    if count < 1:
        raise InputError(f"--count must be positive, got {count}")
    families = FAMILIES if family == "all" else (family,)
    return [generate_problem(families[k % len(families)], seed + k, out) for k in range(count)]
