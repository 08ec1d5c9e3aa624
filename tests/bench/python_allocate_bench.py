#!/usr/bin/env python3
"""Vectorised allocation from Python (issue 23): 10^5 torque demands on paper 1's configuration 3.

    PYTHONPATH=build/python python3 tests/bench/python_allocate_bench.py [--demands 100000] [--repeat 7]

Per allocator: one allocate() call on an (N, 3) array on every core (the default), the same on one
thread (threads=1: the C++ loop alone, the baseline measured in the same run), and a Python loop
of single-demand calls (the naive way, timed on 2,000 demands and scaled to N). Best of --repeat
runs; the ratios, not the absolute times, are what carries over between machines.
"""

import argparse
import sys
import time

import numpy as np

import thrustspace as ts


def best_of(repeat, call):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times)


def main(argv=None):
    parser = argparse.ArgumentParser()
    parser.add_argument("--layout", default="layouts/ghobadi2020-config3.json")
    parser.add_argument("--demands", type=int, default=100000)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--allocators", default="pinv,rpi,direct,qp,lp")
    args = parser.parse_args(argv)

    layout = ts.load_layout(args.layout)
    rng = np.random.default_rng(1)
    x = rng.standard_normal((args.demands, 3))
    demands = 0.5 * x / np.linalg.norm(x, axis=1, keepdims=True) * rng.random((args.demands, 1)) ** (1 / 3)
    loop_count = min(2000, args.demands)
    print(f"{layout.name}: {args.demands} demands in the 0.5 N·m ball, best of {args.repeat}")
    print(f"{'allocator':>9} {'vectorised [ms]':>16} {'1 thread [ms]':>14} {'speed-up':>9} "
          f"{'Python loop [ms]':>17} {'vs loop':>8}")
    for name in args.allocators.split(","):
        allocator = ts.make_allocator(name, layout)
        allocator.allocate(demands[:100])  # warm
        vectorised = best_of(args.repeat, lambda: allocator.allocate(demands))
        single = best_of(max(1, args.repeat // 2), lambda: allocator.allocate(demands, threads=1))
        loop = best_of(1, lambda: [allocator.allocate(d) for d in demands[:loop_count]]) * args.demands / loop_count
        print(f"{name:>9} {vectorised * 1e3:>16.1f} {single * 1e3:>14.1f} {single / vectorised:>8.2f}x "
              f"{loop * 1e3:>17.1f} {loop / vectorised:>7.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
