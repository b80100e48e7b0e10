"""Zero-order minimisers for the frame search of eq. 2.

:func:`rosenbrock` is Rosenbrock's method of rotating coordinates (1960), the one the
paper names: a pattern search along n orthogonal directions whose step grows by
``alpha`` after a success and shrinks by ``-beta`` after a failure; when every direction
has had a success and a failure, the directions are rotated (Gram–Schmidt) towards the
total progress. :func:`nelder_mead` wraps SciPy's Nelder–Mead with an initial simplex
of the given steps. ``benchmarks/learning_bench.py`` compares the two on the fits of a
demonstration.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

METHODS = ("nelder-mead", "rosenbrock")


@dataclass(frozen=True)
class Minimum:
    """The best point ``x`` an optimiser found, its ``value`` and the number of ``evaluations``."""

    x: np.ndarray
    value: float
    evaluations: int


def rosenbrock(f: Callable[[np.ndarray], float], x0: np.ndarray, steps: np.ndarray, *,
               alpha: float = 3.0, beta: float = 0.5, tol: float = 1e-3, max_evals: int = 600) -> Minimum:
    """Minimise ``f`` from ``x0``; stops when every step is below ``tol`` × its initial size."""
    x = np.array(x0, dtype=float)
    n = len(x)
    initial = np.abs(np.asarray(steps, dtype=float))
    d = initial.copy()
    basis = np.eye(n)
    fx = f(x)
    evals = 1
    while evals < max_evals:
        progress = np.zeros(n)
        success = np.zeros(n, dtype=bool)
        failure = np.zeros(n, dtype=bool)
        while not np.all(success & failure) and evals < max_evals:
            if np.all(np.abs(d) < tol * initial):
                return Minimum(x, fx, evals)
            for i in range(n):
                y = x + d[i] * basis[i]
                fy = f(y)
                evals += 1
                if fy <= fx:
                    x, fx = y, fy
                    progress[i] += d[i]
                    d[i] *= alpha
                    success[i] = True
                else:
                    d[i] *= -beta
                    if success[i]:
                        failure[i] = True
        basis = _rotate(basis, progress)
        d = np.sign(d) * np.maximum(np.abs(d), tol * initial)
    return Minimum(x, fx, evals)


def _rotate(basis: np.ndarray, progress: np.ndarray) -> np.ndarray:
    """Rosenbrock's rotation: new directions from the accumulated progress (Gram–Schmidt)."""
    n = len(progress)
    a = np.array([sum(progress[j] * basis[j] for j in range(i, n)) for i in range(n)])
    out = np.zeros_like(basis)
    for i in range(n):
        v = a[i] - sum(np.dot(a[i], out[k]) * out[k] for k in range(i))
        norm = np.linalg.norm(v)
        if norm < 1e-12:  # no progress along this and the later directions: keep the old ones
            v = basis[i] - sum(np.dot(basis[i], out[k]) * out[k] for k in range(i))
            norm = np.linalg.norm(v)
        out[i] = v / norm
    return out


def nelder_mead(f: Callable[[np.ndarray], float], x0: np.ndarray, steps: np.ndarray, *,
                tol: float = 1e-3, max_evals: int = 600) -> Minimum:
    """SciPy's Nelder–Mead from the simplex ``x0, x0 + steps_i e_i``."""
    x0 = np.asarray(x0, dtype=float)
    simplex = np.vstack([x0, x0 + np.diag(np.asarray(steps, dtype=float))])
    scale = abs(f(x0))
    scale = scale if np.isfinite(scale) else 0.0
    with np.errstate(invalid="ignore"):  # vertices of infinite volume (no region fits there)
        res = minimize(f, x0, method="Nelder-Mead",
                       options={"initial_simplex": simplex, "maxfev": max_evals,
                                "xatol": tol * float(np.min(np.abs(steps))), "fatol": tol * scale})
    return Minimum(np.asarray(res.x), float(res.fun), int(res.nfev) + 1)


def minimise(method: str, f, x0, steps, **options) -> Minimum:
    """Dispatch to :func:`nelder_mead` or :func:`rosenbrock`."""
    if method == "rosenbrock":
        return rosenbrock(f, x0, steps, **options)
    if method == "nelder-mead":
        return nelder_mead(f, x0, steps, **options)
    raise ValueError(f"unknown optimiser {method!r} (use one of {', '.join(METHODS)})")
