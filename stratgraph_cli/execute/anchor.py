"""The plan re-anchored to the objects as perceived: the arm's motion moved with the object.

The plan is made on the modelled scene; the simulated object may lie elsewhere
(``--perturb``). At the start of an execution the executor perceives the objects (their
simulated poses, as a camera would see them; noise-free in this simulation) and, when
exactly one object bound to a strategy parameter lies away from its model by more than
:data:`MIN_OFFSET` (or turned by more than :data:`MIN_TURN`), moves the arms' motion with
it: every sample's tip pose ``T`` becomes ``Δ(w) · T`` with ``Δ = T_real · T_model⁻¹``,
``w`` rising from 0 at the path's start to 1 at ``full_from`` (the first node after the
start), each arm's joints solved for it by damped least squares from the previous
sample's correction (its solution less its plan) added to the sample's own configuration;
a sample the solver cannot move so — it does not converge, or would turn a joint by more
than :data:`MAX_TURN` — keeps the plan's configuration (an arm stretched out, its elbow
straight, cannot reach 15 mm further: solved from the previous solution, a plan swinging
the UR5 up to 1 m went on 5-6 rad away from its own configurations from the top of the
swing on, its hand driven through the table). Hands' joints are unchanged. What the plan does *relative to the
object* is what it did in the model, so the strategy's regions about the object hold as
planned. Once the object is picked up (``back_from``: the pick-up's time), ``w`` falls back
to 0 at the path's end: the lift ends where the plan ends it in the world, so that a
world-fixed region (the lift's target, a cube whose edge the plan may end 3 mm inside)
sees the plan's motion, not the motion moved by the offset (a box lifted 20 mm off its
planned end in y had ended 3 mm outside the target's cube).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.world.kinematics import damped_least_squares

MIN_OFFSET = 1e-3  #: m: an object nearer its model is left as modelled
MIN_TURN = np.radians(0.2)  #: rad
ITERATIONS = 30  #: damped-least-squares steps per sample, at most
TOLERANCE = 1e-5  #: m (and rad): a sample's tip pose solved to this
REACHED = 1e-3  #: m (and rad): a sample not solved to this after the iterations keeps its plan
DAMPING = 1e-3
MAX_TURN = 0.5  #: rad: a sample whose solution turns a joint further from its plan keeps the plan


def displacement(scene, bindings: dict[str, str], sensed: dict[str, np.ndarray]) -> tuple[str, np.ndarray] | None:
    """The one bound object that lies away from its model and ``Δ`` (4×4, world), or None."""
    moved = []
    for name in sorted(set(bindings.values())):
        if name not in sensed or name not in scene.objects or scene.objects[name].held_by is not None:
            continue
        model = scene.objects[name].pose.matrix()
        delta = sensed[name] @ np.linalg.inv(model)
        turn = float(np.linalg.norm(Rotation.from_matrix(delta[:3, :3]).as_rotvec()))
        if np.linalg.norm(sensed[name][:3, 3] - model[:3, 3]) > MIN_OFFSET or turn > MIN_TURN:
            moved.append((name, delta))
    return moved[0] if len(moved) == 1 else None


def _partial(delta: np.ndarray, w: float) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = Rotation.from_rotvec(w * Rotation.from_matrix(delta[:3, :3]).as_rotvec()).as_matrix()
    out[:3, 3] = w * delta[:3, 3]
    return out


def _solve(robot, arm, q: np.ndarray, goal: np.ndarray) -> np.ndarray | None:
    """``q`` with ``arm``'s joints solved for its tip at ``goal``, or None when it does not
    converge (its tip still :data:`REACHED` or more from ``goal`` after the iterations)."""
    q = q.copy()
    for k in range(ITERATIONS + 1):
        pose = robot.frame_pose(arm.tip_id, q)
        linear = goal[:3, 3] - pose[:3, 3]
        angular = Rotation.from_matrix(goal[:3, :3] @ pose[:3, :3].T).as_rotvec()
        error = np.concatenate([linear, angular])
        if np.max(np.abs(error)) < TOLERANCE:
            return q
        if k == ITERATIONS:
            return q if np.max(np.abs(error)) < REACHED else None
        jacobian = robot.frame_jacobian(arm.tip_id, q)[:, arm.v_indices]
        step = damped_least_squares(jacobian, error, DAMPING)
        q[arm.q_indices] = np.clip(q[arm.q_indices] + step, robot.lower[arm.q_indices], robot.upper[arm.q_indices])
    return None  # not reached: the loop returns


def anchored(robot, times, configs, delta: np.ndarray, full_from: float | None = None,
             back_from: float | None = None) -> np.ndarray:
    """``configs`` (full configurations at ``times``, s) with every arm's tip moved by ``Δ``,
    blended in from the first sample to ``full_from`` (None: ``Δ`` throughout) and, from
    ``back_from`` on (the object picked up), blended out again to the last sample."""
    times, configs = np.asarray(times, dtype=float), np.asarray(configs, dtype=float)
    arms = [m for m in robot.manipulators.values() if m.is_arm and m.tip_id >= 0]
    out = configs.copy()
    for arm in arms:
        correction = np.zeros(len(arm.q_indices))  # the previous sample's solution less its plan
        for k, q in enumerate(configs):
            if full_from is None or full_from <= times[0]:
                w = 1.0
            else:
                w = float(np.clip((times[k] - times[0]) / (full_from - times[0]), 0.0, 1.0))
            if back_from is not None and times[-1] > back_from and times[k] > back_from:
                w *= float(np.clip((times[-1] - times[k]) / (times[-1] - back_from), 0.0, 1.0))
            if w == 0.0:
                continue
            goal = _partial(delta, w) @ robot.frame_pose(arm.tip_id, q)
            start = q.copy()
            start[arm.q_indices] = np.clip(q[arm.q_indices] + correction, robot.lower[arm.q_indices],
                                           robot.upper[arm.q_indices])
            solved = _solve(robot, arm, start, goal)
            if solved is None or np.max(np.abs(solved[arm.q_indices] - q[arm.q_indices])) > MAX_TURN:
                solved = None if np.array_equal(start, q) else _solve(robot, arm, q, goal)
            if solved is None or np.max(np.abs(solved[arm.q_indices] - q[arm.q_indices])) > MAX_TURN:
                correction = np.zeros(len(arm.q_indices))  # out of reach here: the plan's configuration
                continue
            out[k][arm.q_indices] = solved[arm.q_indices]
            correction = solved[arm.q_indices] - q[arm.q_indices]
    return out
