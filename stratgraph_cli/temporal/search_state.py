"""Constants shared by the Python and the compiled searches: atom states, restart and
forgetting schedules, the Luby sequence."""

from __future__ import annotations


#: Conflicts before the first restart; later restarts follow the Luby sequence.
RESTART_BASE = 64
#: Conflicts before the first forgetting of the worse half of the learned nogoods,
#: and the growth of that interval per forgetting.
REDUCE_FIRST = 2000
REDUCE_GROWTH = 300
#: Growth of the activity bump per conflict (VSIDS-style decay of older conflicts).
ACTIVITY_GROWTH = 1.1

UNKNOWN, TRUE, NEGATED, REFUTED = 0, 1, 2, 3  # atom states


class SearchTimeout(Exception):
    """The deadline passed during a search."""


def luby_term(i: int) -> int:
    """The i-th term (1-based) of the Luby sequence 1 1 2 1 1 2 4 …"""
    k = 1
    while (1 << k) - 1 < i:
        k += 1
    while True:
        if i == (1 << k) - 1:
            return 1 << (k - 1)
        i -= (1 << (k - 1)) - 1
        k = 1
        while (1 << k) - 1 < i:
            k += 1


def mask_bits(mask: int) -> int:
    """A constraint mask as a bit set: a negative ``mask`` is the single constraint ~mask
    (kept unexpanded so that 50,000 unit constraints do not hold 50,000 big integers)."""
    return 1 << ~mask if mask < 0 else mask
