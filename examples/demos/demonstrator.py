"""A scripted noisy human demonstrator: six tasks, waypoints → poses, joints, wrenches → MCAP.

A task (:mod:`tasks`) scripts, for each hand-held or hand-moved subject, a start pose
and a list of :class:`Move` s between waypoints; this module turns the script into what
a motion-capture system, a data glove and a wrist force sensor would record:

- every motion follows a minimum-jerk velocity profile (10s³ − 15s⁴ + 6s⁵) between
  its waypoints, optionally along a path (an arc over the table, a circle); between
  motions the subject pauses;
- physiological tremor (three 6–11 Hz sines of random phase per axis, 0.6 mm),
  tracker noise (0.3 mm, 0.15° per sample) and a little grip slip of the hands;
- hand joints of the data glove (closed on a held object, open otherwise, 0.01 rad noise);
- the wrist force (sensor frame of H1): the weight of a held bottle and its water, the
  table's reaction while the hand presses on it, 0.08 N noise;
- MCAP at 100 Hz in one of the bundled encodings (ROS 2 CDR, Foxglove protobuf or
  JSON), one pose topic per subject or all poses on ``/tf``.

Frames and sizes (grasp frames, openings) come from the shipped knowledge base; all
coordinates are those of the bundled kitchen scene (``examples/scenes/kitchen_pour.yaml``:
table top at z = 0.75 m, the robot's torso at the world origin).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from stratgraph_cli.formats.mcap_writer import McapWriter

RATE = 100.0  # Hz
EPOCH = 1_767_000_000.0  # s: recordings start at a fixed wall-clock time (deterministic)
GRAVITY = 9.81
HAND_JOINTS = ("G1_thumb", "G1_index", "G1_middle", "G1_ring", "G1_little")
HAND_CLOSED = np.array([0.65, 1.05, 1.10, 1.00, 0.90])  # rad, closed around the bottle
HAND_OPEN = np.array([0.20, 0.10, 0.10, 0.12, 0.15])    # rad, a flat hand (wiping)
POSED = ("bottle", "cup", "tray", "H1", "H2")


def min_jerk(s: np.ndarray) -> np.ndarray:
    """Minimum-jerk profile 10s³ − 15s⁴ + 6s⁵ on s ∈ [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


@dataclass
class Move:
    """A minimum-jerk motion of a controlled point from ``p0``/``r0`` to ``p1``/``r1``
    during [t0, t1] s; ``lift`` (m) raises the middle of the motion (an arc), ``path``
    (progress m ∈ [0, 1] → offset (N, 3) m, zero at both ends) bends it further."""

    t0: float
    t1: float
    p0: np.ndarray
    p1: np.ndarray
    r0: Rotation
    r1: Rotation
    lift: float = 0.0
    path: Callable[[np.ndarray], np.ndarray] | None = None


@dataclass
class Script:
    """One demonstration: per subject its start pose and moves, schedules, duration (s).

    ``holds`` says which hand holds which object (the hand follows the object's grasp
    frame); ``water`` (kg, function of time) is the liquid in a held bottle, ``press``
    (N, function of time) the table's reaction on H1; ``nodes`` the ends of the motions
    (s, for the log only: learning finds its own)."""

    start: dict[str, tuple[np.ndarray, Rotation]]
    moves: dict[str, list[Move]]
    duration: float
    holds: dict[str, str] = field(default_factory=dict)
    water: Callable[[np.ndarray], np.ndarray] | None = None
    press: Callable[[np.ndarray], np.ndarray] | None = None
    support: Callable[[np.ndarray], np.ndarray] | None = None  # share (0–1) of the bottle's weight on a support
    nodes: list[float] = field(default_factory=list)


def sample_moves(moves: list[Move], times: np.ndarray, p_start: np.ndarray, r_start: Rotation):
    """Position (N, 3) and rotation of a point following ``moves`` (still between them)."""
    pos = np.repeat(np.asarray(p_start, dtype=float)[None, :], len(times), axis=0)
    quat = np.repeat(r_start.as_quat()[None, :], len(times), axis=0)
    for move in moves:
        after = times >= move.t1
        pos[after] = move.p1
        quat[after] = move.r1.as_quat()
        during = (times >= move.t0) & (times < move.t1)
        if not np.any(during):
            continue
        m = min_jerk((times[during] - move.t0) / (move.t1 - move.t0))
        pos[during] = move.p0 + np.outer(m, move.p1 - move.p0)
        pos[during, 2] += move.lift * np.sin(math.pi * m)
        if move.path is not None:
            pos[during] += move.path(m)
        slerp = Slerp([0.0, 1.0], Rotation.concatenate([move.r0, move.r1]))
        quat[during] = slerp(m).as_quat()
    return pos, Rotation.from_quat(quat)


def tremor(rng: np.random.Generator, times: np.ndarray, amplitude: float) -> np.ndarray:
    """Physiological tremor: a few 6–11 Hz sines of random phase per axis, (N, 3) m."""
    out = np.zeros((len(times), 3))
    for _ in range(3):
        f = rng.uniform(6.0, 11.0)
        phase = rng.uniform(0.0, 2 * math.pi, 3)
        out += amplitude / 3 * np.sin(2 * math.pi * f * times[:, None] + phase)
    return out


def simulate(script: Script, rng: np.random.Generator, kb) -> dict:
    """Sampled world poses of :data:`POSED`, glove joints G1 and wrist wrench F1, with noise."""
    times = np.arange(0.0, script.duration, 1.0 / RATE)
    clean: dict[str, tuple[np.ndarray, Rotation]] = {}
    for name, (p0, r0) in script.start.items():
        clean[name] = sample_moves(script.moves.get(name, []), times, p0, r0)
    out: dict = {"times": times, "nodes": script.nodes}
    for name, (p, r) in clean.items():
        p = p + tremor(rng, times, 0.0006) + rng.normal(0.0, 0.0003, p.shape)
        r = Rotation.from_rotvec(rng.normal(0.0, math.radians(0.15), (len(times), 3))) * r
        out[name] = (p, r)
    types = {"bottle": "Bottle", "cup": "Cup"}
    for hand, obj in script.holds.items():  # the hand's TCP is the object's grasp frame, plus grip slip
        p, r = out[obj]
        grasp = kb.get(types[obj]).frames["grasp"]
        slip = rng.normal(0.0, 0.0004, p.shape)
        out[hand] = (p + r.apply(np.array(grasp.xyz)) + slip, r * Rotation.from_euler("xyz", grasp.rpy))
    holding = "H1" in script.holds
    out["G1"] = (HAND_CLOSED if holding else HAND_OPEN) + rng.normal(0.0, 0.01, (len(times), len(HAND_JOINTS)))
    force = np.zeros((len(times), 3))
    if holding:
        mass = float(kb.get("Bottle").properties.get("mass", 1.2)) * 0.4
        water = script.water(times) if script.water is not None else np.full(len(times), 0.5)
        carried = 1.0 - (script.support(times) if script.support is not None else 0.0)
        force[:, 2] = -(mass + water) * GRAVITY * carried
    if script.press is not None:
        force[:, 2] += script.press(times)
    out["F1"] = out["H1"][1].inv().apply(force) + rng.normal(0.0, 0.08, force.shape)
    return out


def write(path: Path, data: dict, encoding: str, style: str) -> None:
    """Write ``data`` as MCAP: ``style`` ``topics`` (one pose topic per subject) or ``tf``."""
    posed = [name for name in POSED if name in data]
    rounded = {name: (np.round(data[name][0], 4), data[name][1]) for name in posed}
    joints, forces = np.round(data["G1"], 4), np.round(data["F1"], 3)
    with McapWriter(path, encoding) as w:
        for i, t in enumerate(data["times"]):
            stamp = EPOCH + t
            for name in posed:
                p, r = rounded[name]
                q = np.round(r[i].as_quat(), 5)  # a tracker's resolution: 0.1 mm, 1e-5
                if style == "tf":
                    w.write_transform("/tf", stamp, "world", name, p[i], q)
                else:
                    w.write_pose(f"/{name}/pose", stamp, "world", p[i], q)
            w.write_joint_state("/G1/joint_states", stamp, HAND_JOINTS, joints[i])
            w.write_wrench("/F1/wrench", stamp, "F1", forces[i])


# --- the tasks ---------------------------------------------------------------------------
# Six tasks of the scripted demonstrator, in the bundled kitchen scene (world frame, m).
#
# Every task records the same subjects (bottle, cup, tray, hands H1/H2, glove G1, wrist
# sensor F1), so a strategy of one task can be checked against a demonstration of any
# other. Object poses vary per demonstration (bottle ±2 cm, cup ±2 cm and ±0.3 rad yaw,
# tray ±3 cm and ±0.2 rad), and so do the waypoints, the durations (×0.85–1.2) and the
# pauses (0.35–0.7 s). Pairs that differ in one motion:
#
# ========== ======================================================================
# pour_in    the cup (H2) to a pouring pose; the bottle (H1) above the cup, tilted
#            with its opening in the cup's opening region, poured, erected, back
# pour_out   the same, but the tilt takes the opening 12–14 cm past the cup (pouring
#            out into the sink behind it), the erection back above the cup
# place_on   the bottle lifted, carried and set down on the tray's surface
# place_beside  the same, set down on the table 26 cm beside the tray
# wipe_circle   the empty hand H1 down onto the table, two circles of 6–8 cm radius
#               pressing on it, back up (no object to relate to)
# wipe_line     the same, but strokes back and forth along a line of the same length
# ========== ======================================================================
#
# One more task, not among the evaluation's six (Table II's row B-learned learns it):
#
# ============== ==================================================================
# powerful_pour  §VIII-B, Fig. 9: the pour-in with its tilt replaced: the bottle above
#                the cup is placed 18-22 cm from the cup opening on the side it came
#                from, tilted there, moved very fast (0.2-0.3 s) and straight to the
#                cup keeping its orientation, moved backwards 5-6 cm, erected, back
# ============== ==================================================================



TASKS = ("pour_in", "pour_out", "place_on", "place_beside", "wipe_circle", "wipe_line")
EXTRA_TASKS = ("powerful_pour",)
TABLE_TOP = 0.75  # m


def _tilt(angle: float, yaw: float = 0.0) -> Rotation:
    """Bottle orientation tilted by ``angle`` towards +y (its axis (0, sin a, cos a))."""
    return Rotation.from_euler("z", yaw) * Rotation.from_euler("x", -angle)


class _Layout:
    """The varied object poses of one demonstration and its timing."""

    def __init__(self, rng: np.random.Generator, tempo: float) -> None:
        u = rng.uniform
        self.rng, self.tempo = rng, tempo
        self.scale = u(0.85, 1.2) * tempo
        self.bottle = np.array([0.70, -0.22, 0.90]) + u(-0.02, 0.02, 3) * (1, 1, 0.5)
        self.bottle_yaw = u(-0.15, 0.15)
        self.cup = np.array([0.70, 0.22, 0.87]) + u(-0.02, 0.02, 3) * (1, 1, 0.5)
        self.cup_rot = Rotation.from_euler("z", u(-0.3, 0.3))
        self.tray = (np.array([0.95, 0.25, TABLE_TOP]) + u(-0.03, 0.03, 3) * (1, 1, 0),
                     Rotation.from_euler("z", u(-0.2, 0.2)))
        self.t = u(0.35, 0.7) * tempo + 0.3
        self.nodes = [0.0]

    def pause(self) -> None:
        self.t += self.rng.uniform(0.35, 0.7) * self.tempo

    def move(self, moves: list, duration: float, p0, p1, r0, r1, **kw) -> None:
        d = duration * self.scale
        moves.append(Move(self.t, self.t + d, np.asarray(p0), np.asarray(p1), r0, r1, **kw))
        self.t += d
        self.nodes.append(self.t)

    def still(self) -> dict:
        return {"tray": self.tray, "cup": (self.cup, self.cup_rot)}


def _pour_start(rng: np.random.Generator, kb, tempo: float):
    """What every pour draws first, in this order: the layout, where the cup is poured
    into (position, rotation, its opening), the bottle upright, above the cup, turned
    and erect (rotations about its yaw), its opening at the start and above the cup (m)."""
    opening = np.array(kb.get("Bottle").frames["opening"].xyz)
    cup_opening = np.array(kb.get("Cup").frames["opening"].xyz)
    lay, u = _Layout(rng, tempo), rng.uniform
    cup_pour = np.array([0.74, 0.04, 0.95]) + u(-0.02, 0.02, 3)
    cup_rot1 = lay.cup_rot * Rotation.from_euler("x", u(0.03, 0.12))
    yaw = lay.bottle_yaw
    r_up = _tilt(0.0, yaw)
    turns = tuple(_tilt(math.radians(u(*a)), yaw) for a in ((25, 28), (96, 106), (25, 28)))
    cup_open = cup_pour + cup_rot1.apply(cup_opening)
    p0 = lay.bottle + r_up.apply(opening)  # the bottle's opening is scripted, the hand follows
    p_above = cup_open + np.array([u(-0.005, 0.005), u(-0.03, -0.022), u(0.13, 0.145)])
    return opening, lay, u, cup_pour, cup_rot1, cup_open, r_up, turns, p0, p_above


def _bring_over(lay: "_Layout", u, cup_open, cup_pour, cup_rot1, p0, p_above, r_up, r_above):
    """Where the bottle is erected (above the cup) and put back (near its start), then the
    first two motions: the cup to where it is poured into, the bottle over it. Returns
    (erect position, back position, the cup's moves, the bottle's moves)."""
    p_erect = cup_open + np.array([u(-0.005, 0.005), u(-0.03, -0.022), u(0.13, 0.145)])
    p_back = p0 + u(-0.03, 0.03, 3) * (1, 1, 0.3)
    cup, bottle = [], []
    lay.move(cup, 1.5, lay.cup, cup_pour, lay.cup_rot, cup_rot1, lift=0.03)
    lay.pause()
    lay.move(bottle, 1.9, p0, p_above, r_up, r_above, lift=0.05)
    lay.pause()
    return p_erect, p_back, cup, bottle


def pour(rng: np.random.Generator, kb, out: bool = False, tempo: float = 1.0) -> Script:
    """Pour in (``out`` False) or pour out past the cup (see the module docstring)."""
    opening, lay, u, cup_pour, cup_rot1, cup_open, r_up, (r_above, r_poured, r_erect), p0, p_above = \
        _pour_start(rng, kb, tempo)
    if out:
        p_poured = cup_open + np.array([u(0.12, 0.14), u(-0.01, 0.01), u(0.04, 0.06)])
    else:
        p_poured = cup_open + np.array([0.0, u(0.0, 0.01), u(0.04, 0.05)])
    p_erect, p_back, cup, bottle = _bring_over(lay, u, cup_open, cup_pour, cup_rot1, p0, p_above, r_up, r_above)
    lay.move(bottle, 1.4, p_above, p_poured, r_above, r_poured)
    t0, t1 = lay.t, lay.t + u(1.6, 2.4) * tempo
    lay.t = t1
    lay.move(bottle, 1.2, p_poured, p_erect, r_poured, r_erect)
    lay.pause()
    lay.move(bottle, 1.8, p_erect, p_back, r_erect, r_up, lift=0.04)
    lay.pause()
    return _pour_script(lay, opening, p0, r_up, cup, bottle, t0, t1)


def powerful_pour(rng: np.random.Generator, kb, tempo: float = 1.0) -> Script:
    """The pour-in with the powerful pouring of §VIII-B in place of its tilt (see above)."""
    opening, lay, u, cup_pour, cup_rot1, cup_open, r_up, (r_above, r_aimed, r_erect), p0, p_above = \
        _pour_start(rng, kb, tempo)
    p_away = cup_open + np.array([u(-0.01, 0.01), -u(0.18, 0.22), u(0.05, 0.07)])  # the side it came from
    p_struck = cup_open + np.array([u(-0.005, 0.005), u(-0.005, 0.005), u(0.04, 0.05)])
    p_backed = p_struck + np.array([0.0, -u(0.05, 0.06), u(0.0, 0.01)])
    p_erect, p_back, cup, bottle = _bring_over(lay, u, cup_open, cup_pour, cup_rot1, p0, p_above, r_up, r_above)
    lay.move(bottle, 1.0, p_above, p_away, r_above, r_above)  # placed at a greater distance
    lay.pause()
    lay.move(bottle, 1.1, p_away, p_away, r_above, r_aimed)  # tilted there
    lay.pause()
    t0 = lay.t
    strike = u(0.2, 0.3) * tempo / lay.scale  # very fast: not slowed with the demonstration's tempo
    lay.move(bottle, strike, p_away, p_struck, r_aimed, r_aimed)  # straight to the cup
    t1 = lay.t + u(0.4, 0.6) * tempo
    lay.t = t1
    lay.move(bottle, 0.6, p_struck, p_backed, r_aimed, r_aimed)  # and backwards
    lay.pause()
    lay.move(bottle, 1.2, p_backed, p_erect, r_aimed, r_erect)
    lay.pause()
    lay.move(bottle, 1.8, p_erect, p_back, r_erect, r_up, lift=0.04)
    lay.pause()
    return _pour_script(lay, opening, p0, r_up, cup, bottle, t0, t1)



def _pour_script(lay: "_Layout", opening: np.ndarray, p0: np.ndarray, r_up: Rotation, cup: list, bottle: list,
                 t0: float, t1: float) -> Script:
    """A pour's script: the bottle's opening moves as ``bottle`` says (the bottle origin,
    what is tracked, follows it), the water (kg) runs out between ``t0`` and ``t1`` s."""
    water = lambda t: np.clip(0.5 - 0.25 * (t - t0) / (t1 - t0), 0.25, 0.5)  # noqa: E731 - kg
    start = {**lay.still(), "bottle": (p0 - r_up.apply(opening), r_up)}
    origin = [Move(m.t0, m.t1, m.p0 - m.r0.apply(opening), m.p1 - m.r1.apply(opening), m.r0, m.r1, m.lift,
                   _origin_path(m, opening)) for m in bottle]
    return Script(start, {"cup": cup, "bottle": origin}, lay.t + 0.3, {"H1": "bottle", "H2": "cup"},
                  water=water, nodes=lay.nodes)

def _origin_path(move: Move, opening: np.ndarray):
    """Path offset of the bottle origin when its opening moves on a straight line while
    the bottle turns: the origin is the opening minus the rotated opening offset."""
    slerp = Slerp([0.0, 1.0], Rotation.concatenate([move.r0, move.r1]))
    a, b = move.r0.apply(opening), move.r1.apply(opening)

    def path(m: np.ndarray) -> np.ndarray:
        return -(slerp(m).apply(opening) - (a + np.outer(m, b - a)))
    return path


def place(rng: np.random.Generator, kb, beside: bool = False, tempo: float = 1.0) -> Script:
    """Put the bottle down on the tray's surface, or on the table beside the tray."""
    lay, u = _Layout(rng, tempo), rng.uniform
    r = _tilt(0.0, lay.bottle_yaw)
    tray_p, tray_r = lay.tray
    if beside:
        target = tray_p + tray_r.apply([u(-0.03, 0.03), -0.26 + u(-0.02, 0.02), 0.0])
        target[2] = TABLE_TOP + 0.001
    else:
        target = tray_p + tray_r.apply([u(-0.04, 0.04), u(-0.03, 0.03), 0.008 + 0.001])
    p_lift = lay.bottle + np.array([0.0, 0.0, 0.10])
    p_over = target + np.array([0.0, 0.0, u(0.08, 0.10)])
    bottle = []
    lay.move(bottle, 1.0, lay.bottle, p_lift, r, r)
    lay.pause()
    lay.move(bottle, 2.0, p_lift, p_over, r, r, lift=0.04)
    lay.pause()
    lay.move(bottle, 1.1, p_over, target, r, r)
    down = lay.t
    lay.pause()
    support = lambda t: np.clip((t - down) / 0.3, 0.0, 1.0)  # noqa: E731 - the table takes the weight
    start = {**lay.still(), "bottle": (lay.bottle, r)}
    return Script(start, {"bottle": bottle}, lay.t + 0.3, {"H1": "bottle", "H2": "cup"},
                  support=support, nodes=lay.nodes)


def wipe(rng: np.random.Generator, kb, line: bool = False, tempo: float = 1.0) -> Script:
    """The empty hand wipes the table: two circles, or strokes along a line."""
    lay, u = _Layout(rng, tempo), rng.uniform
    palm_down = Rotation.from_euler("xyz", [math.pi, 0.0, u(-0.2, 0.2)])
    h0 = np.array([0.55, -0.05, 1.0]) + u(-0.02, 0.02, 3)
    centre = np.array([0.80, -0.05, TABLE_TOP + 0.02]) + u(-0.03, 0.03, 3) * (1, 1, 0.1)
    radius, laps = u(0.06, 0.08), 2
    contact = centre + np.array([radius, 0.0, 0.0])
    if line:
        def path(m):
            return np.column_stack([radius * (np.cos(2 * math.pi * laps * m) - 1.0), np.zeros_like(m), np.zeros_like(m)])
    else:
        def path(m):
            a = 2 * math.pi * laps * m
            return np.column_stack([radius * (np.cos(a) - 1.0), radius * np.sin(a), np.zeros_like(m)])
    hand = []
    lay.move(hand, 1.4, h0, contact, palm_down, palm_down, lift=0.03)
    lay.pause()
    pressing = (lay.t - 0.2, 0.0)
    lay.move(hand, u(3.0, 3.6) / lay.scale * tempo, contact, contact, palm_down, palm_down, path=path)
    pressing = (pressing[0], lay.t + 0.1)
    lay.pause()
    lay.move(hand, 1.4, contact, h0 + u(-0.02, 0.02, 3), palm_down, palm_down, lift=0.03)
    lay.pause()
    push = u(5.0, 8.0)
    lo, hi = pressing
    press = lambda t: push * np.clip(np.minimum((t - lo) / 0.2, (hi + 0.2 - t) / 0.2), 0.0, 1.0)  # noqa: E731 - N
    bottle = np.array([0.62, -0.42, TABLE_TOP]) + u(-0.02, 0.02, 3) * (1, 1, 0)
    start = {**lay.still(), "bottle": (bottle, _tilt(0.0, lay.bottle_yaw)), "H1": (h0, palm_down)}
    return Script(start, {"H1": hand}, lay.t + 0.3, {"H2": "cup"}, press=press, nodes=lay.nodes)


def script(task: str, rng: np.random.Generator, kb, tempo: float = 1.0) -> Script:
    """The script of one demonstration of ``task`` (one of :data:`TASKS` or :data:`EXTRA_TASKS`)."""
    makers = {"pour_in": lambda: pour(rng, kb, False, tempo), "pour_out": lambda: pour(rng, kb, True, tempo),
              "place_on": lambda: place(rng, kb, False, tempo), "place_beside": lambda: place(rng, kb, True, tempo),
              "wipe_circle": lambda: wipe(rng, kb, False, tempo), "wipe_line": lambda: wipe(rng, kb, True, tempo),
              "powerful_pour": lambda: powerful_pour(rng, kb, tempo)}
    if task not in makers:
        raise ValueError(f"unknown task {task!r} (one of {', '.join(TASKS + EXTRA_TASKS)})")
    return makers[task]()
