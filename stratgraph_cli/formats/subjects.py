"""Which subject a recorded topic or frame is: the mapping, else names in the topic.

The ``mapping`` (``--map TOPIC=OBJECT``, ``--map-file``) maps a topic or a frame name to
a subject, ``-`` (:data:`IGNORE`) ignores it; otherwise a topic's subject is its last
component that is not a generic word (``/H1/pose`` → ``H1``) and a transform's the
child frame's name.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from stratgraph_cli.errors import InputError

IGNORE = "-"

#: The topic of a whole robot's joint states, as ``stratgraph export`` and ``simulate``
#: record them (and ROS drivers publish them): no object's name is in it.
ROBOT_JOINT_STATES_TOPIC = "/joint_states"

#: Topic components that say what a topic carries, not whose it is.
GENERIC_TOPIC_WORDS = frozenset({
    "pose", "poses", "tf", "tf_static", "transform", "transforms", "joint_states",
    "joint_state", "joints", "wrench", "ft", "force", "forces", "state", "states", "data",
})
IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def default_subject(topic: str) -> str | None:
    """The subject a topic names by default: its last non-generic component, or None."""
    parts = [p for p in topic.strip("/").split("/") if p]
    while parts and parts[-1].lower() in GENERIC_TOPIC_WORDS:
        parts.pop()
    return parts[-1] if parts else None


def frame_subject(frame: str, mapping: dict[str, str]) -> str | None:
    """The subject a transform's frame is: the mapping's, else the frame's last name."""
    if frame in mapping:
        return mapping[frame]
    name = frame.strip("/").split("/")[-1] if frame else ""
    return name or None


def subject_of_topic(p: Path, topic: str, mapping: dict[str, str]) -> str:
    """The subject of a topic of file ``p``; InputError when it cannot be told or is no identifier."""
    subject = mapping.get(topic) or default_subject(topic)
    if not subject:
        raise InputError(f"{p}: cannot tell which object topic {topic} is; map it with --map {topic}=OBJECT")
    if not IDENTIFIER.match(subject):
        raise InputError(f"{p}: topic {topic} maps to {subject!r}, not an identifier; "
                         f"map it with --map {topic}=OBJECT")
    return subject


def parse_mapping(items: list[str] | None = None, map_file: str | os.PathLike | None = None) -> dict[str, str]:
    """The topic/frame → subject mapping of ``--map TOPIC=OBJECT`` (repeatable) and
    ``--map-file F`` (a YAML mapping ``{"/topic": object, frame: object}``); ``-`` as the
    object ignores the topic or frame. Entries of ``--map`` override the file's."""
    mapping: dict[str, str] = {}
    if map_file is not None:
        from stratgraph_cli.files import read_yaml

        path = Path(map_file)
        data = read_yaml(path)
        if not isinstance(data, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in data.items()):
            raise InputError(f"{path}: expected a YAML mapping of topic or frame names to object names")
        for key, value in data.items():
            mapping[key] = mapped_subject(value, f"{path}: {key}")
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key or not value:
            raise InputError(f"--map {item!r}: expected TOPIC=OBJECT (or TOPIC=- to ignore it)")
        mapping[key] = mapped_subject(value, f"--map {item}")
    return mapping


def mapped_subject(value: str, where: str) -> str:
    """A mapping's object name, checked (an identifier, or ``-`` to ignore)."""
    value = value.strip()
    if value != IGNORE and not IDENTIFIER.match(value):
        raise InputError(f"{where}: {value!r} is not an object name (letters, digits, '_') or '-'")
    return value
