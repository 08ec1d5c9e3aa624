#!/usr/bin/env python3
"""Compare the control allocators over random demands, vectorised.

    PYTHONPATH=build/python python3 examples/compare_allocators.py layouts/ghobadi2020-config3.json

Draws N torque demands uniformly in the ball of the mission's required torque (numpy), allocates
all of them with each allocator in one call, and prints the share each one meets exactly, its
largest residual and its mean total thrust (a fuel proxy); then the exact comparison of what each
allocator reaches (`ts.compare`: exact AMS volumes for lp / direct / qp, pinv's exact polytope,
proven brackets for rpi).
"""

import argparse
import sys
import time

import numpy as np

import thrustspace as ts


def uniform_ball(rng, count, dimension, radius):
    x = rng.standard_normal((count, dimension))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    return x * radius * rng.random((count, 1)) ** (1.0 / dimension)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("layout")
    parser.add_argument("--demands", type=int, default=100000)
    parser.add_argument("--fail", default=None, help="failed thruster ids, e.g. 2,3")
    parser.add_argument("--radius", type=float, default=None,
                        help="demand ball radius (default: the mission's required torque)")
    parser.add_argument("--allocators", default="pinv,rpi,direct,qp,lp")
    parser.add_argument("--samples", type=int, default=500, help="samples of ts.compare's brackets")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)

    layout = ts.load_layout(args.layout)
    radius = args.radius or layout.mission.get("required_torque_Nm") or 0.1
    rng = np.random.default_rng(args.seed)
    demands = uniform_ball(rng, args.demands, 3, radius)

    print(f"{layout.name}: {args.demands} demands in the ball of {radius} N·m, failed: {args.fail or 'none'}")
    print(f"{'allocator':>9} {'exact':>8} {'max |residual|':>15} {'mean sum T [N]':>15} {'time [ms]':>10}")
    for name in args.allocators.split(","):
        allocator = ts.make_allocator(name, layout, failed=args.fail)
        start = time.perf_counter()
        out = allocator.allocate(demands)
        elapsed = (time.perf_counter() - start) * 1e3
        exact = np.mean(out["status_code"] == 0)
        residual = np.linalg.norm(out["residual"], axis=1).max()
        print(f"{name:>9} {exact:>8.2%} {residual:>15.3e} {out['thrust'].sum(axis=1).mean():>15.6g} {elapsed:>10.1f}")

    comparison = ts.compare(layout, failed=args.fail, samples=args.samples)
    print(f"\nreach (AMS volume {comparison['ams_volume']:.6g}, radius {comparison['ams_inscribed_radius']:.6g}):")
    for row in comparison["allocators"]:
        if "skipped" in row:
            print(f"{row['name']:>9}  skipped: {row['skipped']}")
        elif row["exact"]:
            print(f"{row['name']:>9}  {row['method']:<16} volume ratio {row['volume_ratio']:.6g}, "
                  f"radius {row['inscribed_radius']:.6g}")
        else:
            print(f"{row['name']:>9}  {row['method']:<16} volume ratio in [{row['volume_ratio_lower']:.4g}, "
                  f"{row['volume_ratio_upper']:.4g}], radius in [{row['inscribed_radius_lower']:.4g}, "
                  f"{row['inscribed_radius_upper']:.4g}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
