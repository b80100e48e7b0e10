"""The grip: a hand picking up an object closes each finger until it touches the object.

A plan's grasp is geometric: the planner closes the fingers to where its model puts them,
at or short of the object's faces. A hand executing it must close further until each
finger presses on the object (a real hand's grasp force); closing every finger on to a
position past the plan (a position squeeze) makes the first finger that meets the object
shove it aside at full effort before the others arrive, and leaves the fingers' efforts
unbalanced (two fingers against one push the object towards the one), so the grip
settles millimetres away from where the plan put it. A :class:`Grip` does what a
grasp controller does (the Barrett hand's fingers stop when they meet resistance):

- from the start of the arc along which the hand picks the object up (``Squeeze.begins``,
  the last node before the pick-up; without it :data:`CLOSING_LOOKBACK` s before the
  pick-up), a flexion joint (a joint that moves its fingertips towards the hand's axis)
  whose finger (the links it moves) touches the object with more than :data:`TOUCH_FORCE`
  stops there: its target becomes its position then plus :data:`PRESS` in the closing
  direction — a light, nearly balanced press (the fingers' efforts then differ by what
  :data:`PRESS` times the servo's stiffness gives, a fraction of the effort limit);
- a finger whose object moved away from it (its force below :data:`LOST` of the touch)
  does not take the plan's closure again: it holds where it lost the object until every
  other finger has met the object too, then closes at :data:`CLOSING_SPEED` until it
  touches again. (Taking the plan's closure again, a finger that met the box long before
  the others hit it again and again, each hit shoving the light box a few millimetres
  further out of the hand's region about it.)
- from the squeeze's start, a flexion joint whose finger has not touched the object yet
  closes on past the plan at :data:`CLOSING_SPEED` until it does (at most as far as the
  squeeze allowed: never within a joint limit's margin);
- once a finger has touched, the hand's other joints (a spread) hold still: turning the
  fingers about the palm would sweep the object sideways;
- the grip is *formed* when every flexion joint's finger has touched; the executor holds
  the plan at its pick-up until then (:data:`GRIP_TIMEOUT` s at most, and not past the
  node's time window less a reserve: ``waiting(t, deadline)``), so the lift starts from a
  formed grip; once the plan goes on from the pick-up (the lift), a finger pressing with
  less than :data:`TOUCH_FORCE` presses again, :data:`HOLD` past where it is now (the
  fingers hold a position, not a force: a box that settles deeper into the grip as the
  fingers close their last 0.03 rad is then held by 0.3-0.6 N and slides down through
  them when lifted); :meth:`Grip.news` says when the grip was met, formed, or given up on (the
  execution's events).

The object is held by these contacts and friction only (nothing welds it).
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.execute.paths import GRIP_DWELL

TOUCH_FORCE = 0.5  #: N: a finger pressing on the object with more than this touches it
LOST = 0.2  #: a touching finger pressing with less than this share of TOUCH_FORCE has lost the object
PRESS = 0.004  #: rad (or m) past the touching position: a finger's press until the grip forms
#: (the servos reach their full effort 0.01 past their target)
HOLD = 0.03  #: rad (or m) past the touching position once every finger touches: the grip
CLOSING_SPEED = 0.3  #: rad/s (or m/s) past the plan while a finger has not touched yet
CLOSING_LOOKBACK = 1.0  #: s before the pick-up from which a finger stops on touching
GRIP_TIMEOUT = 1.5  #: s the plan is held at its pick-up, at most, for the grip to form


class Grip:
    """The contact-gated closing of ``squeeze`` (a :class:`~stratgraph_cli.execute.paths.Squeeze`)
    in the simulation ``sim``."""

    def __init__(self, sim, squeeze) -> None:
        import mujoco

        self._mujoco = mujoco
        self.squeeze = squeeze
        model = sim.model
        self.object_body = sim.objects.get(squeeze.object, -2)
        self.flexion = [int(k) for k in np.flatnonzero(squeeze.closing)]
        self.others = [k for k in squeeze.hand if k not in self.flexion]
        self.bodies = {}
        for k in self.flexion:
            joint = model.actuator_trnid[sim.actuators[k], 0]
            root = int(model.jnt_bodyid[joint])
            self.bodies[k] = {b for b in range(model.nbody) if _below(model, b, root)}
        self.touched: dict[int, float] = {}  #: flexion joint → its position when its finger last touched
        self._goal: dict[int, float] = {}  #: flexion joint → its target while the grip closes or holds
        self.held: dict[int, float] | None = None
        self.delay = 0.0  #: s the plan has been held for the grip to form
        self._model, self._geom_bodies = model, model.geom_bodyid
        self._force6 = np.zeros(6)
        self._said: set[str] = set()
        self.carried = None  #: the hand's correction (m, world) that carries the held object on its planned path
        self.gave_up = False  #: the plan went on at the pick-up without the grip formed
        self.lost: set[int] = set()  #: flexion joints whose finger touched the object, then lost it

    @property
    def met(self) -> bool:
        """Whether a finger has touched the object (since the grip began closing)."""
        return self.held is not None

    @property
    def formed(self) -> bool:
        return all(k in self.touched for k in self.flexion)

    def forces(self, data) -> dict[int, float]:
        """Normal contact force (N) between the object and the finger of each flexion joint."""
        out = {k: 0.0 for k in self.flexion}
        body_of_geom = self._geom_bodies
        for c in range(data.ncon):
            contact = data.contact[c]
            a, b = int(body_of_geom[contact.geom1]), int(body_of_geom[contact.geom2])
            if self.object_body not in (a, b):
                continue
            other = b if a == self.object_body else a
            for k, bodies in self.bodies.items():
                if other in bodies:
                    self._mujoco.mj_contactForce(self._model, data, c, self._force6)
                    out[k] += abs(float(self._force6[0]))
        return out

    def active(self, t: float) -> bool:
        begins = self.squeeze.begins
        return t >= (self.squeeze.at - CLOSING_LOOKBACK if begins is None else min(begins, self.squeeze.at)) \
            + self.delay

    def apply(self, t: float, target: np.ndarray, q: np.ndarray, data, dt: float) -> np.ndarray:
        """The joint targets at ``t`` with the grip's closing applied (``q``: measured joints,
        ``dt``: the control period)."""
        if not self.active(t):
            return target
        out = target.copy()
        since = self.squeeze.since + self.delay
        if not self.formed:
            forces = self.forces(data)
            for k in self.flexion:
                sign = self.squeeze.closing[k]
                if k not in self.touched and forces[k] > TOUCH_FORCE:  # a light press where it meets the object
                    self.touched[k] = float(q[k])
                    self._goal[k] = float(q[k]) + sign * PRESS
                elif k in self.touched and forces[k] < LOST * TOUCH_FORCE:  # the object moved away
                    del self.touched[k]
                    self._goal[k] = float(q[k]) + sign * PRESS
                    self.lost.add(k)
                elif k in self.lost and not all(j in self.touched or j in self.lost for j in self.flexion):
                    pass  # the object pushed away from it: held until the other fingers meet it
                elif k not in self.touched and (t >= since or k in self.lost):  # closing on past the plan
                    start = self._goal.get(k, float(target[k]))
                    if k not in self.lost:  # never behind the plan
                        start = max(start, float(target[k])) if sign > 0 else min(start, float(target[k]))
                    limit = float(target[k]) + sign * self.squeeze.room[k]
                    step = start + sign * CLOSING_SPEED * dt
                    self._goal[k] = min(step, limit) if sign > 0 else max(step, limit)
            if self.formed:
                self._goal = {k: float(q[k]) + self.squeeze.closing[k] * HOLD for k in self.flexion}
        elif t >= self.squeeze.at + self.delay + GRIP_DWELL:  # lifting: a slack finger presses again
            forces = self.forces(data)
            for k in self.flexion:
                if forces[k] < TOUCH_FORCE:
                    sign = self.squeeze.closing[k]
                    limit = float(target[k]) + sign * self.squeeze.room[k]
                    wanted = float(q[k]) + sign * HOLD
                    wanted = min(wanted, limit) if sign > 0 else max(wanted, limit)
                    self._goal[k] = max(self._goal[k], wanted) if sign > 0 else min(self._goal[k], wanted)
        if self.touched and self.held is None:
            self.held = {k: float(target[k]) for k in self.others}
        for k in self.flexion:
            if k in self.touched or (self.formed and k in self._goal):  # stopped on the object
                out[k] = self._goal[k]
            elif k in self.lost and k in self._goal:  # feeling for the object again, slowly
                out[k] = self._goal[k]
            elif k in self._goal:  # closing on past the plan, never less closed than it
                sign = self.squeeze.closing[k]
                out[k] = max(self._goal[k], target[k]) if sign > 0 else min(self._goal[k], target[k])
        for k, value in (self.held or {}).items():
            out[k] = value
        return out

    def news(self, t: float) -> str:
        """What changed in the grip since the last call, for the events: its first touch, its
        forming, the plan going on at the pick-up without it ("" when nothing)."""
        said = self._said
        if self.formed and "formed" not in said:
            said.add("formed")
            return f"grip on {self.squeeze.object} formed (every finger touches it)"
        if self.met and "met" not in said:
            said.add("met")
            return f"a finger met {self.squeeze.object}"
        if not self.formed and "timeout" not in said and self.gave_up:
            said.add("timeout")
            missing = ", ".join(str(k) for k in self.flexion if k not in self.touched)
            return f"grip on {self.squeeze.object} not formed after {self.delay:.2f} s at the pick-up " \
                   f"(joints {missing} not touching): the plan goes on"
        return ""

    def waiting(self, t: float, deadline: float | None = None) -> bool:
        """True while the plan should be held at its pick-up for the grip to form: at most
        :data:`GRIP_TIMEOUT` s, and not past ``deadline`` (s: when the node the plan is in
        must be left, less the rest of the way to the pick-up's node)."""
        due = self.squeeze.at + self.delay
        return (not self.formed and due <= t and self.delay < GRIP_TIMEOUT
                and (deadline is None or t < deadline))


def _below(model, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return False
