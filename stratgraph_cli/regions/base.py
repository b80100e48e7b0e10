"""The region interface shared by the region types of Table I.

A region lives in its own local frame: callers transform values into that frame first
(:mod:`stratgraph_cli.regions.frames`). Points are arrays of shape ``(..., n)``; results
have shape ``(...)`` (distances, membership) or ``(..., n)`` (gradients, projections).
The ``*_one`` methods take one point as a sequence of floats (a tuple or list is fastest)
and return Python floats and tuples: they are the planner's hot-loop path and avoid
NumPy's per-call overhead.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from stratgraph_cli.model.constraints import WORLD, FrameRef, RegionKind, RegionSpec

#: Default membership tolerance (m, or rad for direction cones).
CONTAINS_TOL = 1e-9

#: Distances below this are treated as "on the boundary" when choosing a gradient.
_ZERO = 1e-15


def ball_volume(n: int) -> float:
    """Volume of the unit ball in Rⁿ (n ≥ 0)."""
    return math.pi ** (n / 2) / math.gamma(n / 2 + 1)


def sphere_area(n: int) -> float:
    """Surface measure of the unit sphere S^{n-1} ⊂ Rⁿ (n ≥ 1)."""
    return 2 * math.pi ** (n / 2) / math.gamma(n / 2)


def uniform_directions(rng: np.random.Generator, count: int, dim: int) -> np.ndarray:
    """``count`` directions uniform on the unit sphere S^{dim-1}, shape (count, dim)."""
    v = rng.standard_normal((count, dim))
    norm = np.linalg.norm(v, axis=1, keepdims=True)
    while np.any(norm == 0.0):  # probability zero; redraw to stay exact
        bad = norm[:, 0] == 0.0
        v[bad] = rng.standard_normal((int(bad.sum()), dim))
        norm = np.linalg.norm(v, axis=1, keepdims=True)
    return v / norm


def as_points(x, dim: int) -> np.ndarray:
    """``x`` as a float array of shape (..., dim); ValueError if its last axis is not dim."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != dim:
        raise ValueError(f"expected points with {dim} coordinates, got an array of shape {arr.shape}")
    return arr


def check_count(n: int) -> int:
    """``n`` as an int if it is a non-negative whole number of samples; ValueError otherwise."""
    if int(n) != n or n < 0:
        raise ValueError(f"sample count must be a non-negative integer, got {n!r}")
    return int(n)


class Region(ABC):
    """A constrained region of Table I in Rⁿ, in its local frame.

    ``distance`` is signed (< 0 inside, 0 on the boundary, > 0 outside) and, unless a
    subclass documents a surrogate, the Euclidean distance to the boundary.
    ``gradient`` is the unit direction in which ``distance`` grows fastest (outward).
    """

    kind: RegionKind
    dim: int
    #: Whether the region is convex, so that its signed distance is a convex function
    #: (the supremum of affine ones): on a straight chord it is at most its larger end value.
    convex: bool = False

    # ---- vectorised API -------------------------------------------------------------
    @abstractmethod
    def distance(self, x) -> np.ndarray:
        """Signed distance of points ``x`` (..., n) to the boundary, shape (...)."""

    @abstractmethod
    def distance_and_gradient(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance (...) and its unit gradient (..., n) at points ``x``."""

    @abstractmethod
    def project(self, x) -> np.ndarray:
        """Closest point of the region to each point of ``x`` (points inside are kept)."""

    @abstractmethod
    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` points drawn exactly uniformly from the region's volume, shape (n, dim)."""

    @abstractmethod
    def volume(self) -> float:
        """Measure μ of the region in Rⁿ (m^n; inf if unbounded)."""

    @abstractmethod
    def spec_params(self) -> tuple[tuple[str, float | tuple[float, ...]], ...]:
        """Parameters in the :class:`RegionSpec` contract format (SI)."""

    def contains(self, x, tol: float = CONTAINS_TOL) -> np.ndarray:
        """Membership of points ``x`` (..., n): ``distance(x) <= tol``, bool array (...)."""
        return self.distance(x) <= tol

    def gradient(self, x) -> np.ndarray:
        """Unit direction of increasing signed distance at points ``x``, shape (..., n)."""
        return self.distance_and_gradient(x)[1]

    # ---- scalar hot-loop API --------------------------------------------------------
    @abstractmethod
    def distance_and_gradient_one(self, x: Sequence[float]) -> tuple[float, tuple[float, ...]]:
        """Signed distance and unit gradient at one point, as Python floats."""

    @abstractmethod
    def project_one(self, x: Sequence[float]) -> tuple[float, ...]:
        """Closest point of the region to one point, as a tuple."""

    def _one(self, x: Sequence[float]) -> Sequence[float]:
        """One point as a sequence of Python floats (arrays and NumPy scalars are
        converted; a tuple or list whose first entry is a float is taken as is)."""
        if type(x) is np.ndarray:
            x = x.tolist()
        elif len(x) and type(x[0]) is not float:
            x = [float(v) for v in x]
        if len(x) != self.dim:
            raise ValueError(f"expected a point with {self.dim} coordinates, got {len(x)}")
        return x

    def distance_one(self, x: Sequence[float]) -> float:
        """Signed distance of one point, a Python float."""
        return self.distance_and_gradient_one(x)[0]

    def contains_one(self, x: Sequence[float], tol: float = CONTAINS_TOL) -> bool:
        """Membership of one point."""
        return self.distance_one(x) <= tol

    # ---- conversions ----------------------------------------------------------------
    def to_spec(self, frame: FrameRef = WORLD, named: str | None = None) -> RegionSpec:
        """This region as a :class:`RegionSpec` placed in ``frame``."""
        return RegionSpec(self.kind, self.spec_params(), frame, named)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.spec_params())
        return f"{type(self).__name__}({args}, dim={self.dim})"

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and other.dim == self.dim and other.spec_params() == self.spec_params()

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.dim, self.spec_params()))


def finite_nonnegative(name: str, value: float) -> float:
    """``value`` as a float; ValueError unless finite and ≥ 0."""
    v = float(value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} must be a finite number ≥ 0, got {value!r}")
    return v
