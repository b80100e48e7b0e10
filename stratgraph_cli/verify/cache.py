"""What verify reuses between calls on the same strategy, robot and scene.

The planner's gate verifies every planned piece against the same TDCSP, robot and
scene objects; compiling the constraints (the planning space, the evaluators) and
building the scenes after pick-ups each time cost as much as evaluating them.
:class:`IdentityCache` keeps such results for objects compared by identity, with a
content stamp compared by equality (so an object changed in place is not served a
stale result), and at most ``size`` entries (least recently used dropped first).
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Callable, TypeVar

T = TypeVar("T")


class IdentityCache:
    """A bounded least-recently-used cache keyed by the identity of objects.

    An entry holds its key objects, so their ids are not reused while it is cached.
    """

    def __init__(self, size: int = 16) -> None:
        self.size = size
        self._entries: OrderedDict[tuple[int, ...], tuple[tuple, object, object]] = OrderedDict()

    def get(self, objects: tuple, stamp: object, build: Callable[[], T]) -> T:
        """The value cached for ``objects`` (by identity) and ``stamp`` (by equality), or
        ``build()``, cached; an exception of ``build`` is not cached."""
        key = tuple(id(o) for o in objects)
        entry = self._entries.get(key)
        if entry is not None and all(a is b for a, b in zip(entry[0], objects)) and entry[1] == stamp:
            self._entries.move_to_end(key)
            return entry[2]
        value = build()
        self._entries[key] = (objects, stamp, value)
        self._entries.move_to_end(key)
        while len(self._entries) > self.size:
            self._entries.popitem(last=False)
        return value
