"""The words a highlighter colours, read from their single sources.

Keywords are the string terminals of ``grammar/stratgraph.lark`` (``_USE: "use"``,
``WORLD: "world"``); region kinds, quantities and units come from the language's own
tables, so the Pygments lexer and the TextMate grammar cannot drift from the compiler.
"""

from __future__ import annotations

import re
from functools import lru_cache

from stratgraph_cli.model.units import UNITS
from stratgraph_cli.model.constraints import Quantity, RegionKind
from stratgraph_cli.resources import grammar_path

#: A terminal defined by one quoted word: ``_STRATEGY: "strategy"``.
_WORD_TERMINAL = re.compile(r'^\s*(_?[A-Z][A-Z_]*)\s*:\s*"([A-Za-z]+)"\s*$', re.MULTILINE)
#: Keywords that stand for a value rather than start a construct.
CONSTANT_KEYWORDS = frozenset({"world", "inf"})
#: The call that composes a frame with an offset (``at cup * Pose(xyz = [...])``).
POSE = "Pose"
#: Patterns of the grammar's other terminals, as the grammar writes them.
NAME_PATTERN = r"[A-Za-z_][A-Za-z0-9_]*"
NUMBER_PATTERN = r"[+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?"
STRING_PATTERN = r'"[^"\n]*"'
COMMENT_PATTERN = r"#[^\n]*"


@lru_cache(maxsize=1)
def keywords() -> tuple[str, ...]:
    """Every reserved word of the grammar, sorted."""
    return tuple(sorted(word for _name, word in _WORD_TERMINAL.findall(grammar_path().read_text(encoding="utf-8"))))


def declaration_keywords() -> tuple[str, ...]:
    """Keywords that start or shape a construct (all but the constant ones)."""
    return tuple(k for k in keywords() if k not in CONSTANT_KEYWORDS)


def constant_keywords() -> tuple[str, ...]:
    return tuple(k for k in keywords() if k in CONSTANT_KEYWORDS)


def region_kinds() -> tuple[str, ...]:
    """Region types: Table I's (``Sphere``, ``Cube``, ``Cone``, ``Cylinder``) and ``Clearance``."""
    return tuple(k.value for k in RegionKind)


def quantities() -> tuple[str, ...]:
    """Quantities a constrained object ends with (``r``, ``q``, ``v``, ``f``, ``theta``)."""
    return tuple(q.value for q in Quantity)


def units() -> tuple[str, ...]:
    """Units the compiler accepts, longest first (so ``mm/s`` wins over ``mm``)."""
    return tuple(sorted(UNITS, key=lambda u: (-len(u), u)))


def alternation(words) -> str:
    """A regular expression matching any of ``words`` as a whole word."""
    return r"\b(?:" + "|".join(re.escape(w) for w in words) + r")\b"
