#!/usr/bin/env python3
"""Monte Carlo over thruster failures with numpy, checked against the exact reliability.

    PYTHONPATH=build/python python3 examples/monte_carlo.py layouts/ghobadi2020-config3.json

Each trial draws every thruster's exponential life (its layout failure rate), marks those dead by
the end of the mission, and looks the resulting failure subset up in the exact audit table (one
record per subset, indexed by its bit mask): is the layout still active, and does it still cover
the required-torque sphere? The estimate comes with its Clopper-Pearson 95 % interval (an
estimate, labelled so) beside the exact reliability of `ts.reliability` (a BDD of the minimal cut
sets), which the interval should contain.
"""

import argparse
import math
import sys

import numpy as np

import thrustspace as ts


def beta_quantile(q, a, b):
    """The q-quantile of Beta(a, b) by bisection on its regularised incomplete integral (numpy)."""
    if a <= 0:
        return 0.0
    if b <= 0:
        return 1.0
    x = np.linspace(0.0, 1.0, 200001)[1:-1]
    log_pdf = (a - 1) * np.log(x) + (b - 1) * np.log1p(-x) - (math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b))
    cdf = np.cumsum(np.exp(log_pdf)) * (x[1] - x[0])
    return float(x[min(np.searchsorted(cdf, q), len(x) - 1)])


def clopper_pearson(successes, trials, confidence=0.95):
    alpha = 1.0 - confidence
    lower = beta_quantile(alpha / 2, successes, trials - successes + 1) if successes > 0 else 0.0
    upper = beta_quantile(1 - alpha / 2, successes + 1, trials - successes) if successes < trials else 1.0
    return lower, upper


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("layout")
    parser.add_argument("--trials", type=int, default=1000000)
    parser.add_argument("--duration", type=float, default=None, help="[s] default: the mission's")
    parser.add_argument("--rate-scale", type=float, default=1000.0,
                        help="failure rates multiplied by this so that failures happen often enough "
                             "to see (default 1000)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)

    layout = ts.load_layout(args.layout)
    duration = args.duration or layout.mission["duration_s"]
    sphere = layout.mission.get("required_torque_Nm")
    # The exact audit table: one record per failure subset, looked up by mask.
    audit = ts.audit(layout, sphere=sphere)
    records = np.sort(audit.records, order="failed")
    lookup_active = np.zeros(1 << len(layout), dtype=bool)
    lookup_active[records["failed"]] = records["active"]
    lookup_covered = np.zeros(1 << len(layout), dtype=bool)
    lookup_covered[records["failed"]] = records["covered"] == 1

    # Per-thruster failure rates, scaled (a faster-failing copy of the layout for the exact value).
    base = ts.reliability(layout, duration=1.0, curve_points=0)
    rates = -np.log(base["thruster_reliability"]) * args.rate_scale
    rng = np.random.default_rng(args.seed)
    lives = rng.exponential(1.0 / rates, size=(args.trials, len(layout)))
    dead = lives < duration
    masks = (dead.astype(np.uint64) << np.arange(len(layout), dtype=np.uint64)).sum(axis=1)
    alive = lookup_active[masks]
    covered = lookup_covered[masks]

    scaled = ts.Layout.from_torque_columns(layout.torque_matrix(), layout.min_thrust, layout.max_thrust,
                                           ids=layout.ids, failure_rate=rates, name=layout.name)
    exact = ts.reliability(scaled, duration=duration, curve_points=0)["layout_reliability"]
    p = alive.mean()
    lower, upper = clopper_pearson(int(alive.sum()), args.trials)
    print(f"{layout.name}: {args.trials} trials of {duration} s at {args.rate_scale} x the failure rates")
    print(f"P(active)  estimate {p:.6f}, 95 % interval [{lower:.6f}, {upper:.6f}] (Clopper-Pearson)")
    print(f"P(active)  exact    {exact:.6f}  {'inside' if lower <= exact <= upper else 'OUTSIDE'} the interval")
    if sphere:
        lc, uc = clopper_pearson(int(covered.sum()), args.trials)
        print(f"P(covers the {sphere} N·m sphere) estimate {covered.mean():.6f}, 95 % interval [{lc:.6f}, {uc:.6f}]")
    return 0 if lower <= exact <= upper else 1


if __name__ == "__main__":
    sys.exit(main())
