"""The search trees of TDCSP-RRT: nodes with a configuration, a time and restrictions.

A :class:`Tree` holds active-joint configurations (rad or m), times (s; the backward
tree's on the inverted TDCSP) and each node's temporal restrictions; nearest neighbours
are found in the time metric (joint distance over velocity limits, max over joints).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.planning.timeline import Timeline
from stratgraph_cli.temporal.ac3 import Restrictions


@dataclass
class Node:
    q: np.ndarray
    time: float
    restrictions: Restrictions | None
    parent: int
    seen: int  #: bitmask of constrained arcs whose constraints held somewhere on the path


@dataclass
class Statistics:
    """Counts of what happened, for the summary and the failure reason."""

    iterations: int = 0
    extensions: int = 0
    projection_failed: Counter = field(default_factory=Counter)  # arc set → count
    collisions: int = 0
    #: the first :data:`KEPT_COLLISIONS` colliding configurations of extensions (active
    #: joints), whose colliding pairs the reason of a failed search names
    collided: list = field(default_factory=list)
    emptied: Counter = field(default_factory=Counter)  # arc → count
    goal_tests: int = 0
    joins: int = 0
    grown_at: int = 0  #: the iteration that added the latest node to either tree
    late: int = 0  #: extensions dropped for arriving later than the tree's far end may be
    late_roots: int = 0  #: goal roots dropped for being out of reach in time from the start
    goal_samples: int = 0  #: goal configurations drawn for the backward tree's roots
    goal_projected: int = 0  #: of their projections onto the target's constraints, those that converged
    goal_in_collision: int = 0  #: ... and were in collision there
    goal_separated: int = 0  #: ... of which a separating projection made collision free
    #: the first :data:`KEPT_COLLISIONS` of those configurations (active joints), whose
    #: colliding pairs the reason of a search that finds no goal names
    goal_collided: list = field(default_factory=list)


#: Colliding configurations of extensions, and goal configurations in collision, a
#: search keeps (each) for naming what collides there when it fails.
KEPT_COLLISIONS = 20


class Tree:
    """A search tree over active-joint configurations with times and restrictions."""

    def __init__(self, timeline: Timeline | None, dof: int, weights: np.ndarray, backward: bool) -> None:
        self.timeline = timeline
        self.backward = backward
        self.nodes: list[Node] = []
        self.roots: list[int] = []
        self._configs = np.zeros((64, dof))
        self._weights = weights
        self._discarded: set[int] = set()

    def __len__(self) -> int:
        return len(self.nodes)

    def add(self, node: Node) -> int:
        index = len(self.nodes)
        if index == len(self._configs):
            self._configs = np.vstack((self._configs, np.zeros_like(self._configs)))
        self._configs[index] = node.q
        self.nodes.append(node)
        if node.parent < 0:
            self.roots.append(index)
        return index

    def nearest(self, q: np.ndarray) -> int:
        """Index of the node nearest to ``q`` in the time metric (max over joints)."""
        diff = np.abs(self._configs[: len(self.nodes)] - q) * self._weights
        return int(np.argmin(diff.max(axis=1)))

    def discard(self, index: int) -> None:
        """Drop node ``index`` and with it the edge to its parent: it is never nearest
        again, and no path through it is taken (:meth:`discarded`)."""
        self._discarded.add(index)
        self._configs[index] = np.inf

    def discarded(self, ids: list[int]) -> bool:
        """Whether a path of node ``ids`` runs through a dropped node; if so, the path's last
        node is dropped too (its subtree would keep offering the same path)."""
        if not self._discarded.isdisjoint(ids):
            self.discard(ids[-1])
            return True
        return False

    def branch(self, index: int) -> list[int]:
        """Node indices from the root to ``index``."""
        out = []
        while index >= 0:
            out.append(index)
            index = self.nodes[index].parent
        return out[::-1]
