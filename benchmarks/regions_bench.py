"""Benchmark of region geometry: scalar hot-loop calls and vectorised batches.

    python benchmarks/regions_bench.py [--repeat N] [--batch N]

Scalar rows time ``distance_one`` / ``distance_and_gradient_one`` / ``project_one`` on one
3-vector given as a tuple (the planner's hot loop) against the NumPy ``distance`` on a
single point; batch rows time ``distance_and_gradient`` and ``sample`` per point on N
points. Times are the best of several runs.
"""

from __future__ import annotations

import argparse
import math
import timeit

import numpy as np

from stratgraph_cli.regions import (
    Cone,
    Cube,
    Cylinder,
    DirectionCone,
    Sphere,
    orientation_to_rotvec,
    orientation_to_rotvec_one,
)

REGIONS = {
    "Sphere": Sphere(0.25, 2.0),
    "Cube": Cube((0.1, 0.2, 0.05)),
    "Cone": Cone(math.radians(10), math.radians(30), 0.5),
    "DirectionCone": DirectionCone(0.0, math.radians(30)),
    "Cylinder": Cylinder(0.0, 0.04, 0.1),
}


def per_call(fn, number: int, repeat: int) -> float:
    """Seconds per call of ``fn``: the best of ``repeat`` runs (the least disturbed by other load)."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="timing runs per row (median reported)")
    parser.add_argument("--batch", type=int, default=100_000, help="points per vectorised call")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    point = (0.03, -0.02, 0.2)
    point_array = np.array(point)
    batch = rng.uniform(-0.5, 0.5, size=(args.batch, 3))

    print(f"{'region':<14} {'dist_one':>9} {'d+g_one':>9} {'proj_one':>9} {'np 1 pt':>9} "
          f"{'d+g/pt':>9} {'sample/pt':>9}   (µs; ns per point for batches)")
    for name, region in REGIONS.items():
        one = per_call(lambda: region.distance_one(point), 20000, args.repeat)
        dg = per_call(lambda: region.distance_and_gradient_one(point), 20000, args.repeat)
        proj = per_call(lambda: region.project_one(point), 20000, args.repeat)
        np_one = per_call(lambda: region.distance(point_array), 2000, args.repeat)
        dg_batch = per_call(lambda: region.distance_and_gradient(batch), 1, args.repeat) / args.batch
        smp = per_call(lambda: region.sample(rng, args.batch), 1, args.repeat) / args.batch
        print(f"{name:<14} {one * 1e6:9.2f} {dg * 1e6:9.2f} {proj * 1e6:9.2f} {np_one * 1e6:9.2f} "
              f"{dg_batch * 1e9:9.1f} {smp * 1e9:9.1f}")

    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    rotations = np.broadcast_to(rotation, (args.batch, 3, 3))
    single = per_call(lambda: orientation_to_rotvec(rotation), 2000, args.repeat)
    rows = rotation.tolist()
    scalar = per_call(lambda: orientation_to_rotvec_one(rows), 20000, args.repeat)
    many = per_call(lambda: orientation_to_rotvec(rotations), 1, args.repeat) / args.batch
    print(f"orientation_to_rotvec: {scalar * 1e6:.2f} µs scalar (_one, nested lists), {single * 1e6:.2f} µs NumPy "
          f"on one matrix, {many * 1e9:.1f} ns per matrix in a batch")


if __name__ == "__main__":
    main()
