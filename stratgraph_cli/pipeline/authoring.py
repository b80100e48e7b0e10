"""Writing strategies as ``learn`` does: option values with units, the names the language
can write, the knowledge base, and ``.sg`` source text of strategy graphs."""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError

if TYPE_CHECKING:
    from stratgraph_cli.kb import KnowledgeBase
    from stratgraph_cli.model.graph import StrategyGraph

_QUANTITY = re.compile(r"^\s*([+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)\s*([A-Za-z]+(?:/[A-Za-z]+)?)?\s*$")

#: The unit shown in the hint when an option's number has none, by dimension.
_EXAMPLE_UNIT = {"length": "mm", "angle": "deg", "time": "ms", "force": "N", "velocity": "mm/s",
                 "angular velocity": "deg/s", "dimensionless": ""}


def quantity(text: str, dimension: str, option: str) -> float:
    """``5mm``, ``3 deg``, ``0.5N``, ``30mm/s`` (or a bare ``0``) → SI float (m, rad, N, m/s, s).

    ``dimension`` is one of length, angle, time, force, velocity, angular velocity. As in
    the strategy language, a number other than 0 needs its unit: ``--margin 5`` would
    otherwise silently mean 5 m. InputError naming ``option`` for anything else, or < 0.
    """
    from stratgraph_cli.model.units import Dimension, to_si, unit_dimension

    wanted = Dimension(dimension)
    m = _QUANTITY.match(text)
    if not m:
        raise InputError(f"{option} {text!r}: expected a number with a unit")
    number, unit = float(m.group(1)), m.group(2)
    if unit is None and number != 0.0:
        raise InputError(f"{option} {text!r}: give the {wanted.value}'s unit (e.g. {option} {text}"
                         f"{_EXAMPLE_UNIT[wanted.value]})")
    if unit is not None and unit_dimension(unit) is not wanted:
        raise InputError(f"{option} {text!r}: expected a {wanted.value} (unit {unit!r} does not fit)")
    value = to_si(number, unit)
    if value < 0 or not math.isfinite(value):
        raise InputError(f"{option} {text!r}: must be ≥ 0")
    return value


def check_strategy_name(name: str, option: str = "--name") -> None:
    """InputError when the language cannot write ``name`` as a strategy's name."""
    from stratgraph_cli.lang.emit import emit_source
    from stratgraph_cli.model.graph import StrategyGraph

    try:
        emit_source([StrategyGraph(name)], [])
    except ValueError as exc:
        raise InputError(f"{option}: {exc}") from None


def strategy_source(graphs: list["StrategyGraph"], uses, source: str) -> str:
    """The ``.sg`` text of ``graphs`` importing ``uses``; InputError (naming ``source``, what
    they came from) when the language cannot write them."""
    from stratgraph_cli.lang.emit import emit_source

    try:
        return emit_source(graphs, uses)
    except ValueError as exc:
        raise InputError(f"{source}: the learned strategy cannot be written: {exc}") from None


def knowledge_base(objects: list | None = None) -> "KnowledgeBase":
    """The knowledge base of the object files or folders ``objects`` (default: the shipped one)."""
    from stratgraph_cli.kb import load_knowledge_base

    return load_knowledge_base(list(objects) if objects else None)
