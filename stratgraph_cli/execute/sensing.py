"""What the robot senses in the simulation at one instant: a :class:`SensedState`.

:class:`Senses` reads a ``mujoco.MjData`` of a :class:`~stratgraph_cli.execute.mjcf.SimModel`:
world poses (4×4) of every robot link and robot.yaml frame, of every scene object, the
robot's joint positions, and each wrench sensor's force and torque. A wrench is what a
compensated force/torque sensor reports: the force (N, world axes) and torque (N·m about
the sensor origin, world axes) that the environment exerts on what the sensor carries
(so a hand pressed down onto a table feels a force along +z); the weight and the inertia
of the carried links are taken out (rotational inertia neglected in the torque).
Finger contact forces (N, the magnitude of all contact forces on the finger link) are
read per fingertip frame, and per object whether anything but the robot touches it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.execute.mjcf import SimModel


@dataclass
class SensedState:
    """The simulated world at time ``t`` (s), as the monitor sees it."""

    t: float
    q: np.ndarray  #: the robot's joint positions (rad or m), Robot.joint_names order
    frames: dict[str, np.ndarray]  #: robot link or frame → world pose (4×4)
    objects: dict[str, np.ndarray]  #: scene object → world pose (4×4)
    forces: dict[str, np.ndarray]  #: wrench sensor → force (N, world axes) on what it carries
    torques: dict[str, np.ndarray] = field(default_factory=dict)  #: wrench sensor → torque (N·m, world axes)
    finger_forces: dict[str, float] = field(default_factory=dict)  #: fingertip frame → contact force (N)
    supported: dict[str, bool] = field(default_factory=dict)  #: object → touching anything but the robot


_BOTTOM = np.array([0.0, 0.0, 0.0, 1.0])


def _pose(rotation: np.ndarray, position: np.ndarray) -> np.ndarray:
    m = np.empty((4, 4))
    m[:3, :3] = rotation.reshape(3, 3)
    m[:3, 3] = position
    m[3] = _BOTTOM
    return m


class Senses:
    """Reads :class:`SensedState` from the simulation of ``sim``."""

    def __init__(self, sim: SimModel) -> None:
        import mujoco

        self._mujoco = mujoco
        self.sim = sim
        model = sim.model
        self._masses = {name: model.body_mass[bodies].copy() for name, bodies in sim.sensor_bodies.items()}
        self._acc = {name: np.zeros((len(bodies), 6)) for name, bodies in sim.sensor_bodies.items()}
        self._body = mujoco.mjtObj.mjOBJ_BODY
        self._finger_of_body = {body: tip for tip, body in sim.fingers.items()}
        self._object_of_body = {body: name for name, body in sim.objects.items()}
        self._force6 = np.zeros(6)

    def frame_pose(self, data, name: str) -> np.ndarray:
        """World pose (4×4) of a robot link (a body) or robot.yaml frame (a site)."""
        index = self.sim.frames[name]
        if index >= 0:
            return _pose(data.xmat[index], data.xpos[index])
        site = -1 - index
        return _pose(data.site_xmat[site], data.site_xpos[site])

    def wrench(self, data, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Force (N) and torque (N·m about the sensor origin), world axes, that the
        environment exerts on what sensor ``name`` carries: the sensor's reading less
        what moving the carried links' masses takes (their weight and m·a, the model-based
        compensation a force-controlled arm applies)."""
        force_adr, torque_adr, site = self.sim.sensors[name]
        rotation = data.site_xmat[site].reshape(3, 3)
        # MuJoCo: the force the sensor's parent exerts on the carried bodies, site axes
        measured = rotation @ data.sensordata[force_adr:force_adr + 3]
        torque_measured = rotation @ data.sensordata[torque_adr:torque_adr + 3]
        origin = data.site_xpos[site]
        bodies, masses, acc = self.sim.sensor_bodies[name], self._masses[name], self._acc[name]
        for k, body in enumerate(bodies):
            self._mujoco.mj_objectAcceleration(self.sim.model, data, self._body, int(body), acc[k], 0)
        forces = masses[:, None] * acc[:, 3:]  # each link's m·a; the linear acceleration includes -g
        arms = data.xipos[bodies] - origin
        a, f = arms.T, forces.T
        torque = np.array([(a[1] * f[2] - a[2] * f[1]).sum(), (a[2] * f[0] - a[0] * f[2]).sum(),
                           (a[0] * f[1] - a[1] * f[0]).sum()])
        return forces.sum(axis=0) - measured, torque - torque_measured

    def finger_forces(self, data) -> dict[str, float]:
        """Contact force (N) on each finger link, by fingertip frame."""
        out = {tip: 0.0 for tip in self.sim.fingers}
        body_of_geom = self.sim.model.geom_bodyid
        for k in range(data.ncon):
            contact = data.contact[k]
            for geom in (contact.geom1, contact.geom2):
                tip = self._finger_of_body.get(int(body_of_geom[geom]))
                if tip is not None:
                    self._mujoco.mj_contactForce(self.sim.model, data, k, self._force6)
                    out[tip] += float(np.linalg.norm(self._force6[:3]))
        return out

    def supported(self, data) -> dict[str, bool]:
        """Per object: whether it touches anything other than the robot (the table it rests on,
        an obstacle, another object) — an object the hand has picked up touches only the hand."""
        out = {name: False for name in self.sim.objects}
        body_of_geom = self.sim.model.geom_bodyid
        world = set(self._object_of_body) | {0}
        for k in range(data.ncon):
            contact = data.contact[k]
            a, b = int(body_of_geom[contact.geom1]), int(body_of_geom[contact.geom2])
            for mine, other in ((a, b), (b, a)):
                if mine in self._object_of_body and other in world:
                    out[self._object_of_body[mine]] = True
        return out

    def read(self, data, frames: tuple[str, ...] | None = None, fingers: bool = True) -> SensedState:
        """The state now; ``frames`` limits the robot frames read (default: all), ``fingers``
        False skips the finger contact forces."""
        names = self.sim.frames if frames is None else frames
        forces, torques = {}, {}
        for name in self.sim.sensors:
            forces[name], torques[name] = self.wrench(data, name)
        return SensedState(
            t=float(data.time), q=data.qpos[self.sim.qpos].copy(),
            frames={name: self.frame_pose(data, name) for name in names},
            objects={name: _pose(data.xmat[body], data.xpos[body]) for name, body in self.sim.objects.items()},
            forces=forces, torques=torques, finger_forces=self.finger_forces(data) if fingers else {},
            supported=self.supported(data) if fingers else {})
