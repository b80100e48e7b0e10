"""A recorded run or demonstration (MCAP) with the strategy it is checked against: the
recording's counterpart of :class:`~stratgraph_cli.problem.task.Task`, for ``verify``.

The strategy name, robot and scene default to those an exported MCAP records in its
``stratgraph`` metadata; a scene given for a demonstration binds the strategy's
parameters to recorded subjects.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError
from stratgraph_cli.files import parse_json
from stratgraph_cli.problem.strategy import Strategy
from stratgraph_cli.problem.task import load_world

if TYPE_CHECKING:
    from stratgraph_cli.formats.recording import Recording
    from stratgraph_cli.kb import KnowledgeBase
    from stratgraph_cli.model.tdcsp import TDCSP
    from stratgraph_cli.world import Robot
    from stratgraph_cli.world.scene import Scene


def pick_ups_from(metadata: dict[str, str], source: str | os.PathLike) -> list:
    """The pick-ups recorded in an exported MCAP's ``stratgraph`` metadata."""
    from stratgraph_cli.formats.trajectory import trajectory_from_dict

    if not metadata.get("pick_ups"):
        return []
    try:
        pick_ups = parse_json(metadata["pick_ups"])
    except ValueError:
        raise InputError(f"{source}: metadata pick_ups: not JSON") from None
    stub = {"format": "stratgraph.trajectory/1", "robot": "-", "strategy": "-", "joint_names": ["-"],
            "times": [0.0], "positions": [[0.0]], "planner": {"name": "-"}, "pick_ups": pick_ups}
    return trajectory_from_dict(stub, f"{source} (metadata)").pick_ups


@dataclass(frozen=True, eq=False)
class RecordedTask:
    """A recording, the TDCSP it is checked against, the knowledge base, and (when known)
    the robot, the scene, parameter bindings and the recorded pick-ups."""

    recording: "Recording"
    tdcsp: "TDCSP"
    kb: "KnowledgeBase"
    robot: "Robot | None" = None
    scene: "Scene | None" = None
    bindings: dict[str, str] | None = None
    pick_ups: list = field(default_factory=list)

    @classmethod
    def load(cls, source: str | os.PathLike, strategy: str | os.PathLike, metadata: dict[str, str],
             mapping: dict[str, str], *, name: str | None = None, robot: str | os.PathLike | None = None,
             scene: str | os.PathLike | None = None) -> "RecordedTask":
        """The recording at ``source`` read with ``mapping`` (topic or frame → subject), the
        strategy ``name`` of the file ``strategy``, the robot and scene; ``metadata`` (the
        MCAP's ``stratgraph`` record) gives the defaults of all three."""
        from stratgraph_cli.formats.mcap_reader import read_recording
        from stratgraph_cli.kb import load_knowledge_base

        recording = read_recording(source, mapping)
        tdcsp = Strategy.load(strategy, Strategy.defined_in(strategy, name, metadata.get("strategy"))).lower()
        robot_name = robot or metadata.get("robot")
        loaded_robot = loaded_scene = bindings = None
        if robot_name is not None:
            loaded_robot, loaded_scene = load_world(robot_name, scene or metadata.get("scene"), source)
        if scene is not None:  # a scene given for a demonstration binds parameters to recorded subjects
            loaded_scene = loaded_scene or load_world(scene=scene)[1]  # and holds a Clearance's obstacles
            bindings = loaded_scene.bindings
        return cls(recording, tdcsp, load_knowledge_base(), loaded_robot, loaded_scene, bindings,
                   pick_ups_from(metadata, Path(source)))

