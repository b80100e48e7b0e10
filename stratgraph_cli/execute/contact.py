"""A scene in which manipulators may touch more objects than in the given one.

A strategy whose force condition is felt by touching an object the scene does not let the
hand touch (the force grasp's fingertips pressing on the table) cannot be judged
consistent: the judge counts that contact as a collision. :func:`touchable` writes the
scene with ``allow_contact`` extended — the objects and their poses unchanged — for the
execution and its judge. The planner may plan on the scene as given (keeping clear of
what it need not touch).
"""

from __future__ import annotations

import os
from pathlib import Path

import yaml

from stratgraph_cli.errors import InputError
from stratgraph_cli.files import read_yaml, write_atomic


def touchable(scene_file: str | os.PathLike, contacts: dict[str, list[str]], out: str | os.PathLike) -> Path:
    """Write ``scene_file`` to ``out`` with each object of ``contacts`` touchable by its
    manipulators too (added to its ``allow_contact``)."""
    raw = read_yaml(scene_file)
    objects = raw.get("objects") or {}
    for name, manipulators in contacts.items():
        if name not in objects:
            raise InputError(f"{scene_file}: no object {name!r} to make touchable (has {', '.join(objects)})")
        allowed = list(objects[name].get("allow_contact") or [])
        objects[name]["allow_contact"] = allowed + [m for m in manipulators if m not in allowed]
    text = (f"# {Path(scene_file).name}, with "
            + "; ".join(f"{', '.join(m)} allowed to touch {n}" for n, m in contacts.items()) + "\n")
    write_atomic(out, (text + yaml.safe_dump(raw, sort_keys=False)).encode())
    return Path(out)
