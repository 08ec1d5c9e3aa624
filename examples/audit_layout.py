#!/usr/bin/env python3
"""Audit a thruster layout: what survives every failure subset, and the thrust it needs.

    PYTHONPATH=build/python python3 examples/audit_layout.py layouts/ghobadi2020-config3.json

Prints, per number of failed thrusters, how many subsets keep the layout active (able to produce a
torque in every direction) and cover the mission's required-torque sphere, the worst inscribed
radius and the subset attaining it; then the minimal cut sets and the smallest common max thrust
that covers the sphere after any `--tolerate` failures. Large layouts stream their records
(`--max-failures` bounds the subsets), so memory stays flat.
"""

import argparse
import sys

import numpy as np

import thrustspace as ts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("layout")
    parser.add_argument("--space", default="torque", choices=["torque", "force", "wrench"])
    parser.add_argument("--max-failures", type=int, default=None)
    parser.add_argument("--sphere", type=float, default=None,
                        help="required sphere radius (default: the mission's required torque)")
    parser.add_argument("--tolerate", type=int, default=None)
    args = parser.parse_args(argv)

    try:
        layout = ts.load_layout(args.layout)
    except ts.InputError as error:
        print(error, file=sys.stderr)
        return 3
    sphere = args.sphere
    if sphere is None:
        key = "required_force_N" if args.space == "force" else "required_torque_Nm"
        sphere = layout.mission.get(key)

    # Stream the records: per size k, count active / covered subsets and keep the worst radius.
    n = len(layout)
    active = np.zeros(n + 1, dtype=np.int64)
    covered = np.zeros(n + 1, dtype=np.int64)
    total = np.zeros(n + 1, dtype=np.int64)
    worst = np.full(n + 1, np.inf)
    worst_mask = np.zeros(n + 1, dtype=np.uint64)
    with ts.audit_records(layout, space=args.space, max_failures=args.max_failures, sphere=sphere,
                          tolerate=args.tolerate) as stream:
        for batch in stream:
            k = batch["failures"]
            np.add.at(total, k, 1)
            np.add.at(active, k, batch["active"].astype(np.int64))
            np.add.at(covered, k, (batch["covered"] == 1).astype(np.int64))
            for size in np.unique(k):
                rows = batch[k == size]
                i = int(np.argmin(rows["inscribed_radius"]))
                if rows["inscribed_radius"][i] < worst[size]:
                    worst[size] = rows["inscribed_radius"][i]
                    worst_mask[size] = rows["failed"][i]
        summary = stream.summary

    print(f"{layout.name}: {n} thrusters, {args.space} space, sphere {sphere}")
    print(f"{'k':>3} {'subsets':>10} {'active':>10} {'covered':>10} {'worst radius':>14}  worst subset")
    for k in range(n + 1):
        if total[k] == 0:
            continue
        cov = str(covered[k]) if sphere else "-"
        ids = ",".join(ts.mask_ids(layout, int(worst_mask[k]))) or "(none)"
        print(f"{k:>3} {total[k]:>10} {active[k]:>10} {cov:>10} {worst[k]:>14.6g}  {ids}")
    print("redundancy level:", summary.redundancy_level)
    cuts = ts.redundancy(layout, space=args.space).minimal_cut_sets
    print("minimal cut sets:", " ".join("{" + ",".join(c) + "}" for c in cuts[:12]),
          "..." if len(cuts) > 12 else "")
    if summary.required_thrust is not None:
        print(f"required max thrust after any {summary.tolerate} failures: "
              f"{summary.required_thrust:.6g} N")
    return 0


if __name__ == "__main__":
    sys.exit(main())
