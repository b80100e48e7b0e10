"""Unions of disjoint closed intervals on the real line (times in SI seconds).

:class:`IntervalUnion` is the restriction type of the TDCSP-RRT (§VII): immutable,
hashable and canonical (sorted, disjoint, non-touching closed intervals; ``±inf``
allowed as bounds), so two unions of the same set compare equal. The planner calls
these operations in its inner loop, so the one- and two-interval cases work on plain
tuples of floats without numpy.

Set semantics: every operation returns the exact set result except
:meth:`IntervalUnion.complement`, which returns the *closure* of the complement (the
representation only holds closed intervals); it is an involution on unions without
point intervals that lie inside the bounds.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

INF = math.inf

Interval = tuple[float, float]


def _canonical(intervals: Iterable[Interval]) -> tuple[Interval, ...]:
    """Validate (floats, no NaN), sort, drop empty pieces and merge overlapping or touching ones."""
    pieces = []
    for lo, hi in intervals:
        lo = float(lo)
        hi = float(hi)
        if lo != lo or hi != hi:
            raise ValueError("interval bound is NaN")
        pieces.append((lo, hi))
    return _merged(pieces)


def _merged(pieces: list[Interval]) -> tuple[Interval, ...]:
    """Sorted, merged tuple of float pieces (empty pieces dropped)."""
    pieces = [p for p in pieces if p[0] <= p[1] and p[0] != INF and p[1] != -INF]
    if len(pieces) < 2:
        return tuple(pieces)
    pieces.sort()
    merged = [pieces[0]]
    for lo, hi in pieces[1:]:
        last_lo, last_hi = merged[-1]
        if lo <= last_hi:
            if hi > last_hi:
                merged[-1] = (last_lo, hi)
        else:
            merged.append((lo, hi))
    return tuple(merged)


def _merge(pieces: list[Interval]) -> IntervalUnion:
    """Canonical union of float pieces computed internally (no validation)."""
    return IntervalUnion._from_canonical(_merged(pieces))


class IntervalUnion:
    """A finite union of disjoint closed intervals ``[lo, hi]`` (seconds), canonical form.

    Construct from any iterable of ``(lo, hi)`` pairs (overlapping, unsorted and empty
    pairs are fine); ``intervals`` is the canonical tuple.
    """

    __slots__ = ("intervals", "_hash")

    def __init__(self, intervals: Iterable[Interval] = ()) -> None:
        self.intervals: tuple[Interval, ...] = _canonical(intervals)
        self._hash: int | None = None

    @classmethod
    def _from_canonical(cls, intervals: tuple[Interval, ...]) -> IntervalUnion:
        """Wrap an already canonical tuple (internal fast path, no checks)."""
        obj = object.__new__(cls)
        obj.intervals = intervals
        obj._hash = None
        return obj

    # --- constructors -------------------------------------------------------------
    @classmethod
    def interval(cls, lo: float, hi: float) -> IntervalUnion:
        """The single interval ``[lo, hi]`` (empty when lo > hi)."""
        return cls(((lo, hi),))

    @classmethod
    def point(cls, t: float) -> IntervalUnion:
        """The single time ``t``."""
        return cls(((t, t),))

    @classmethod
    def empty(cls) -> IntervalUnion:
        return EMPTY

    @classmethod
    def everything(cls) -> IntervalUnion:
        """The whole real line ``[-inf, inf]``."""
        return EVERYTHING

    # --- basic protocol -----------------------------------------------------------
    def __iter__(self):
        return iter(self.intervals)

    def __len__(self) -> int:
        return len(self.intervals)

    def __bool__(self) -> bool:
        return bool(self.intervals)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, IntervalUnion):
            return self.intervals == other.intervals
        return NotImplemented

    def __hash__(self) -> int:
        h = self._hash
        if h is None:
            h = self._hash = hash(self.intervals)
        return h

    def __repr__(self) -> str:
        if not self.intervals:
            return "IntervalUnion(∅)"
        return "IntervalUnion(" + " ∪ ".join(f"[{lo:g}, {hi:g}]" for lo, hi in self.intervals) + ")"

    def __contains__(self, t: float) -> bool:
        for lo, hi in self.intervals:
            if t < lo:
                return False
            if t <= hi:
                return True
        return False

    # --- queries ------------------------------------------------------------------
    @property
    def is_empty(self) -> bool:
        return not self.intervals

    @property
    def lo(self) -> float:
        """Smallest element (``inf`` for the empty union)."""
        return self.intervals[0][0] if self.intervals else INF

    @property
    def hi(self) -> float:
        """Largest element (``-inf`` for the empty union)."""
        return self.intervals[-1][1] if self.intervals else -INF

    def measure(self) -> float:
        """Total length (Lebesgue measure), seconds; ``inf`` if unbounded."""
        return sum(hi - lo for lo, hi in self.intervals)

    def to_list(self) -> list[list[float | None]]:
        """JSON form ``[[lo, hi], ...]`` with ``None`` for an infinite bound."""
        return [[None if math.isinf(lo) else lo + 0.0, None if math.isinf(hi) else hi + 0.0] for lo, hi in self.intervals]

    # --- set operations -----------------------------------------------------------
    def intersection(self, other: IntervalUnion) -> IntervalUnion:
        a = self.intervals
        b = other.intervals
        if len(a) == 1 and len(b) == 1:
            (alo, ahi), = a
            (blo, bhi), = b
            lo = alo if alo > blo else blo
            hi = ahi if ahi < bhi else bhi
            if lo > hi:
                return EMPTY
            if lo == alo and hi == ahi:
                return self
            if lo == blo and hi == bhi:
                return other
            return IntervalUnion._from_canonical(((lo, hi),))
        if not a or not b:
            return EMPTY
        out = []
        i = j = 0
        while i < len(a) and j < len(b):
            alo, ahi = a[i]
            blo, bhi = b[j]
            lo = alo if alo > blo else blo
            hi = ahi if ahi < bhi else bhi
            if lo <= hi:
                out.append((lo, hi))
            if ahi < bhi:
                i += 1
            else:
                j += 1
        return IntervalUnion._from_canonical(tuple(out))

    __and__ = intersection

    def clip(self, lo: float, hi: float) -> IntervalUnion:
        """Intersection with the single interval ``[lo, hi]``."""
        a = self.intervals
        if len(a) == 1:
            alo, ahi = a[0]
            nlo = alo if alo > lo else lo
            nhi = ahi if ahi < hi else hi
            if nlo > nhi:
                return EMPTY
            if nlo == alo and nhi == ahi:
                return self
            return IntervalUnion._from_canonical(((nlo, nhi),))
        out = []
        for alo, ahi in a:
            if ahi < lo:
                continue
            if alo > hi:
                break
            out.append((alo if alo > lo else lo, ahi if ahi < hi else hi))
        return IntervalUnion._from_canonical(tuple(out))

    def union(self, other: IntervalUnion) -> IntervalUnion:
        a = self.intervals
        b = other.intervals
        if not b:
            return self
        if not a:
            return other
        if len(a) == 1 and len(b) == 1:  # two intervals: sorted and merged as _merged does
            first, second = (a[0], b[0]) if a[0] <= b[0] else (b[0], a[0])
            if second[0] > first[1]:
                return IntervalUnion._from_canonical((first, second))
            hi = second[1] if second[1] > first[1] else first[1]
            return IntervalUnion._from_canonical(((first[0], hi),))
        return _merge(list(a + b))

    __or__ = union

    def complement(self, lo: float = -INF, hi: float = INF) -> IntervalUnion:
        """Closure of ``[lo, hi] \\ self`` (the gaps of ``self`` within the bounds)."""
        out = []
        cursor = lo
        for alo, ahi in self.intervals:
            if ahi < lo:
                continue
            if alo > hi:
                break
            if alo > cursor:
                out.append((cursor, alo))
            if ahi > cursor:
                cursor = ahi
        if cursor < hi or (cursor == hi and not self.intervals and lo == hi):
            out.append((cursor, hi))
        return IntervalUnion(out)

    def difference(self, other: IntervalUnion) -> IntervalUnion:
        """Closure of ``self \\ other``."""
        return self.intersection(other.complement())

    def issubset(self, other: IntervalUnion) -> bool:
        return self.intersection(other) == self

    # --- translations -------------------------------------------------------------
    def shift(self, dt: float) -> IntervalUnion:
        """``{x + dt}``."""
        return IntervalUnion._from_canonical(tuple((lo + dt, hi + dt) for lo, hi in self.intervals))

    def mirror(self) -> IntervalUnion:
        """``{-x}``."""
        return IntervalUnion._from_canonical(tuple((-hi, -lo) for lo, hi in reversed(self.intervals)))

    def minkowski_sum(self, lo: float, hi: float) -> IntervalUnion:
        """``self ⊕ [lo, hi] = {x + d : x ∈ self, lo ≤ d ≤ hi}`` (dilation)."""
        a = self.intervals
        if lo > hi:
            return EMPTY
        if len(a) == 1:
            alo, ahi = a[0]
            return IntervalUnion._from_canonical(((alo + lo, ahi + hi),))
        return _merge([(alo + lo, ahi + hi) for alo, ahi in a])

    def minkowski_difference(self, lo: float, hi: float) -> IntervalUnion:
        """``self ⊖ [lo, hi] = {x − d : x ∈ self, lo ≤ d ≤ hi}`` = ``self ⊕ [−hi, −lo]``.

        This is the support set used by arc consistency: the values of x_i for which
        some x_j ∈ self satisfies x_j − x_i ∈ [lo, hi]. (For the morphological
        "erosion" see :meth:`erosion`.)
        """
        return self.minkowski_sum(-hi, -lo)

    def erosion(self, lo: float, hi: float) -> IntervalUnion:
        """``{y : y + [lo, hi] ⊆ self}`` (Pontryagin difference)."""
        if lo > hi:
            return EVERYTHING
        width = hi - lo
        return IntervalUnion((alo - lo, ahi - hi) for alo, ahi in self.intervals if ahi - alo >= width)

    def sum_union(self, other: IntervalUnion) -> IntervalUnion:
        """``{x + y : x ∈ self, y ∈ other}``."""
        if len(other.intervals) == 1:
            return self.minkowski_sum(*other.intervals[0])
        return _merge([(alo + blo, ahi + bhi) for alo, ahi in self.intervals for blo, bhi in other.intervals])

    def difference_union(self, other: IntervalUnion) -> IntervalUnion:
        """``{x − y : x ∈ self, y ∈ other}``."""
        if len(other.intervals) == 1:
            return self.minkowski_difference(*other.intervals[0])
        return _merge([(alo - bhi, ahi - blo) for alo, ahi in self.intervals for blo, bhi in other.intervals])


EMPTY = IntervalUnion._from_canonical(())
EVERYTHING = IntervalUnion._from_canonical(((-INF, INF),))
NONNEGATIVE = IntervalUnion._from_canonical(((0.0, INF),))
