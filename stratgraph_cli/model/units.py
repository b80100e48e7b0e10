"""Units of quantities: their dimensions, SI factors, and the two ways of writing a value.

Every dimensioned literal in a ``.sg`` file carries a unit; the compiler converts it to
SI (m, rad, s, N, m/s, rad/s). :func:`format_quantity` writes a value back as source
text (the emitter): mm, deg, ms, mm/s and N, unless the value is not exact in that unit
and another unit is. :func:`format_reading` writes it for people (figures, hovers):
rounded, in the unit that suits its size, angles with ``°`` and open bounds as ``∞``.
"""

from __future__ import annotations

import math
from enum import Enum


class Dimension(str, Enum):
    LENGTH = "length"
    ANGLE = "angle"
    TIME = "time"
    FORCE = "force"
    VELOCITY = "velocity"
    ANGULAR_VELOCITY = "angular velocity"
    NONE = "dimensionless"


#: unit → (dimension, factor to SI)
UNITS: dict[str, tuple[Dimension, float]] = {
    "mm": (Dimension.LENGTH, 1e-3),
    "cm": (Dimension.LENGTH, 1e-2),
    "m": (Dimension.LENGTH, 1.0),
    "deg": (Dimension.ANGLE, math.pi / 180.0),
    "rad": (Dimension.ANGLE, 1.0),
    "ms": (Dimension.TIME, 1e-3),
    "s": (Dimension.TIME, 1.0),
    "N": (Dimension.FORCE, 1.0),
    "mm/s": (Dimension.VELOCITY, 1e-3),
    "cm/s": (Dimension.VELOCITY, 1e-2),
    "m/s": (Dimension.VELOCITY, 1.0),
    "deg/s": (Dimension.ANGULAR_VELOCITY, math.pi / 180.0),
    "rad/s": (Dimension.ANGULAR_VELOCITY, 1.0),
}

#: Example units per dimension, for messages ("a length such as 20 mm").
EXAMPLES: dict[Dimension, str] = {
    Dimension.LENGTH: "a length such as 20 mm",
    Dimension.ANGLE: "an angle such as 30 deg",
    Dimension.TIME: "a time such as 500 ms",
    Dimension.FORCE: "a force such as 5 N",
    Dimension.VELOCITY: "a velocity such as 100 mm/s",
    Dimension.ANGULAR_VELOCITY: "an angular velocity such as 90 deg/s",
    Dimension.NONE: "a plain number such as 1",
}

#: Units tried in order when writing a value: the canonical one first.
WRITING_ORDER: dict[Dimension, tuple[str, ...]] = {
    Dimension.LENGTH: ("mm", "m", "cm"),
    Dimension.ANGLE: ("deg", "rad"),
    Dimension.TIME: ("ms", "s"),
    Dimension.FORCE: ("N",),
    Dimension.VELOCITY: ("mm/s", "m/s", "cm/s"),
    Dimension.ANGULAR_VELOCITY: ("deg/s", "rad/s"),
}


#: Units a value is read in: (below 1 in the larger unit, from 1 on, for zero).
READING_UNITS: dict[Dimension, tuple[str, str, str]] = {
    Dimension.LENGTH: ("mm", "m", "mm"),
    Dimension.ANGLE: ("deg", "deg", "deg"),
    Dimension.TIME: ("ms", "s", "s"),
    Dimension.FORCE: ("N", "N", "N"),
    Dimension.VELOCITY: ("m/s", "m/s", "m/s"),
    Dimension.ANGULAR_VELOCITY: ("deg/s", "deg/s", "deg/s"),
}


def unit_dimension(unit: str) -> Dimension | None:
    """The dimension of ``unit``, or None if the language does not know it."""
    entry = UNITS.get(unit)
    return entry[0] if entry else None


def to_si(number: float, unit: str | None) -> float:
    """``number`` written in ``unit`` (None: dimensionless) as an SI value."""
    if unit is None:
        return number
    return number * UNITS[unit][1]


def describe(dimensions) -> str:
    """Words for a set of admissible dimensions: 'a length such as 20 mm or ...'."""
    return " or ".join(EXAMPLES[d] for d in dimensions)


def _shortest_exact(value: float, factor: float) -> str | None:
    """The shortest decimal d with float(d) * factor == value, if one of ≤ 17 digits exists."""
    scaled = value / factor
    for digits in range(1, 18):
        text = f"{scaled:.{digits}g}"
        if float(text) * factor == value:
            return _plain(text)
    return None


def _plain(text: str) -> str:
    """Decimal text without exponent where that is short (1e-05 → 0.00001), no '.0'."""
    if "e" in text or "E" in text:
        number = float(text)
        plain = f"{number:.20f}".rstrip("0").rstrip(".")
        if float(plain) == number and len(plain) <= 24:
            text = plain
    if "." in text and "e" not in text:
        text = text.rstrip("0").rstrip(".")
    if text in ("-0", "+0"):
        text = "0"
    return text


def format_number(value: float) -> str:
    """A dimensionless number in its shortest exact decimal form."""
    return _shortest_exact(value, 1.0) or repr(value)


def format_quantity(value: float, dimension: Dimension) -> str:
    """``value`` (SI) written with a unit: canonical unit if exact there, else another exact one.

    A dimensionless value is written without a unit. Falls back to the SI unit, which
    is always exact.
    """
    if dimension is Dimension.NONE:
        return format_number(value)
    order = WRITING_ORDER[dimension]
    for unit in order:
        text = _shortest_exact(value, UNITS[unit][1])
        if text is not None and len(text) <= 12:
            return f"{text} {unit}"
    for unit in order:
        text = _shortest_exact(value, UNITS[unit][1])
        if text is not None:
            return f"{text} {unit}"
    si_unit = next(u for u in order if UNITS[u][1] == 1.0)
    return f"{repr(value)} {si_unit}"


def _rounded(value: float) -> str:
    return f"{round(value, 6) + 0.0:g}"  # + 0.0 turns -0.0 into 0


def format_reading(value: float, dimension: Dimension) -> str:
    """``value`` (SI) for people to read: ``500 ms``, ``1.5 s``, ``250 mm``, ``2 m``, ``30°``, ``∞``.

    Rounded to 6 decimals in the unit of :data:`READING_UNITS` (milli- below 1 s or
    1 m); dimensionless values without a unit. Not source text: see :func:`format_quantity`.
    """
    if math.isinf(value):
        return "∞" if value > 0 else "-∞"
    if dimension is Dimension.NONE:
        return _rounded(value)
    small, large, zero = READING_UNITS[dimension]
    unit = zero if value == 0 else small if abs(value) < 1 else large
    text = _rounded(value / UNITS[unit][1])
    return f"{text}°" if unit == "deg" else f"{text} {unit}"
