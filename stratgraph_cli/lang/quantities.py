"""Unit checking of a strategy's numbers: times, quantities with units, intervals (to SI).

The first layer of :class:`~stratgraph_cli.lang.resolve.StrategyResolver`: every
number is read with its unit, checked against the dimensions its place admits
(a time, a length, an angle, ...) and converted to SI (s, m, rad, N). Findings are
diagnostics with the span of the offending text; nothing stops at the first one.
"""

from __future__ import annotations

import difflib
import math

from stratgraph_cli.diagnostics import Diagnostic, Span, error, warning
from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.model.graph import UNBOUNDED, Interval
from stratgraph_cli.model.units import UNITS, Dimension, describe


def suggest(word: str, candidates) -> tuple[str, ...]:
    """A "did you mean" note for the closest of ``candidates`` to ``word`` (none if nothing is close)."""
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return (f"did you mean '{close[0]}'?",) if close else ()


class Checker:
    """Collects the findings of one strategy block and checks its numbers' units."""

    def __init__(self, decl: syntax.StrategyDecl, diagnostics: list[Diagnostic]) -> None:
        self.decl = decl
        self.diagnostics = diagnostics

    # -- reporting
    def err(self, code: str, message: str, span: Span | None, *notes: str) -> None:
        self.diagnostics.append(error(code, message, span, *notes))

    def warn(self, code: str, message: str, span: Span | None, *notes: str) -> None:
        self.diagnostics.append(warning(code, message, span, *notes))

    # -- time
    def time_value(self, bound: syntax.Quantity | syntax.Infinity, what: str) -> float | None:
        if isinstance(bound, syntax.Infinity):
            return math.inf
        return self.quantity(bound, (Dimension.TIME,), what)

    def intervals(self, ivs: syntax.Intervals, what: str) -> tuple[Interval, ...]:
        out: list[Interval] = []
        for iv in ivs.items:
            lo = self.time_value(iv.lo, what)
            hi = self.time_value(iv.hi, what)
            if lo is None or hi is None:
                continue
            if math.isinf(lo):
                self.err(codes.INFINITE_LOWER_BOUND, "an interval cannot start at inf", iv.lo.span)
                continue
            if lo < 0 or hi < 0:
                bad = iv.lo if lo < 0 else iv.hi
                self.err(codes.NEGATIVE_TIME, f"times are durations or instants and cannot be negative",
                         bad.span)
                continue
            if lo > hi:
                self.err(codes.BAD_INTERVAL, f"empty interval: lower bound is above the upper bound", iv.span,
                         "write the smaller bound first")
                continue
            out.append((lo, hi))
        ordered = sorted(out)
        for (lo1, hi1), (lo2, hi2) in zip(ordered, ordered[1:]):
            if lo2 <= hi1:
                self.warn(codes.OVERLAPPING_INTERVALS, "intervals of this disjunction overlap", ivs.span,
                          "merge them into one interval")
                break
        return tuple(out) if out else UNBOUNDED

    # -- quantities
    def quantity(self, q: syntax.Quantity, dims: tuple[Dimension, ...], what: str) -> float | None:
        """SI value of ``q`` if its unit has one of ``dims``; reports and returns None otherwise."""
        number = q.value
        if not math.isfinite(number):
            self.err(codes.NUMBER_TOO_LARGE, f"{q.number} is too large a number", q.span, "write inf for no bound")
            return None
        if q.unit is None:
            if Dimension.NONE in dims:
                return number
            self.err(codes.MISSING_UNIT, f"{what} needs a unit: expected {describe(dims)}", q.span)
            return None
        entry = UNITS.get(q.unit)
        if entry is None:
            self.err(codes.UNKNOWN_UNIT, f"unknown unit '{q.unit}'", q.unit_span or q.span,
                     "units are mm, cm, m, deg, rad, ms, s, N, mm/s, cm/s, m/s, deg/s, rad/s",
                     *suggest(q.unit, UNITS))
            return None
        dim, factor = entry
        if dim not in dims:
            self.err(codes.WRONG_DIMENSION, f"{what} is {describe(dims)}, but '{q.unit}' is a unit of "
                     f"{dim.value}", q.unit_span or q.span)
            return None
        return number * factor
