"""The monitor decides conditional arcs by priority, on a recorded wrench stream.

ForceGraspWithBackOff has two conditional arcs leaving ``descending``: priority 1 to
``touched`` when the force is 5-100 N within 30 deg of +z, priority 2 back to ``above``
when it is at least 20 N in any direction.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.execute.monitor import Monitor
from stratgraph_cli.execute.sensing import SensedState
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.formats.mcap_writer import McapWriter


def _recorded(tmp_path, forces: list[tuple[float, float, float]]) -> tuple[np.ndarray, np.ndarray]:
    """Write ``forces`` (N, world, one every 4 ms) as an MCAP wrench stream and read it back."""
    path = tmp_path / "wrench.mcap"
    with McapWriter(path) as writer:
        for k, f in enumerate(forces):
            writer.write_wrench("/F1/wrench", 0.004 * k, "world", f)
    series = read_recording(path).tracks["F1"].wrench
    return series.times, series.forces


def _monitor(task) -> Monitor:
    return Monitor(task.tdcsp, task.robot, task.scene, task.bindings)


def _stream(task, times, forces):
    q = task.scene.start
    return [SensedState(t=float(t), q=q, frames={}, objects={}, forces={"F1": np.asarray(f)})
            for t, f in zip(times, forces)]


def _first_firing(monitor, states, node="descending"):
    for k, state in enumerate(states):
        verdict = monitor.step(node, state, check_arcs=False)
        if verdict.fired is not None:
            return k, verdict.fired
    return None, None


def test_the_lower_priority_fires_when_its_condition_holds_a_step_before_the_higher(tmp_path, back_off_task):
    # 2 N: nothing; 8 N up: only the gentle condition; 30 N up: both would hold
    times, forces = _recorded(tmp_path, [(0, 0, 2), (0, 0, 8), (0, 0, 30), (0, 0, 30)])
    k, fired = _first_firing(_monitor(back_off_task), _stream(back_off_task, times, forces))
    assert k == 1
    assert (fired.source, fired.target, fired.priority) == ("descending", "touched", 1)
    assert fired.also_held == ()
    assert abs(fired.t - times[1]) < 1e-9


def test_the_higher_priority_wins_when_both_hold_at_the_same_step(tmp_path, back_off_task):
    times, forces = _recorded(tmp_path, [(0, 0, 2), (0, 0, 30), (0, 0, 8)])
    k, fired = _first_firing(_monitor(back_off_task), _stream(back_off_task, times, forces))
    assert k == 1
    assert (fired.target, fired.priority) == ("above", 2)
    assert fired.also_held == (("touched", 1),)


def test_a_hard_sideways_push_holds_only_the_back_off(tmp_path, back_off_task):
    times, forces = _recorded(tmp_path, [(30, 0, 0)])
    k, fired = _first_firing(_monitor(back_off_task), _stream(back_off_task, times, forces))
    assert (k, fired.target) == (0, "above")


def test_no_condition_holds_below_the_thresholds_or_at_another_node(tmp_path, back_off_task):
    times, forces = _recorded(tmp_path, [(0, 0, 4.9), (3, 0, 3), (0, 0, -50)])
    monitor = _monitor(back_off_task)
    states = _stream(back_off_task, times, forces)
    assert _first_firing(monitor, states[:2]) == (None, None)
    assert _first_firing(monitor, states[2:])[1].target == "above"  # 50 N pulling down is still >= 20 N
    assert _first_firing(monitor, states, node="touched") == (None, None)
    assert [c.target for c in monitor.conditions_from("descending")] == ["above", "touched"]
