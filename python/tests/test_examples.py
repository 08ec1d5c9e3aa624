"""The examples/ scripts run (on small inputs) and print what they promise."""

import os
import pathlib
import subprocess
import sys

import thrustspace as ts
from conftest import REPO

PACKAGE_PARENT = pathlib.Path(ts.__file__).parents[1]


def run_example(name, *args):
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_PARENT))
    done = subprocess.run([sys.executable, str(REPO / "examples" / name), *map(str, args)],
                          capture_output=True, text=True, cwd=REPO, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_audit_example():
    out = run_example("audit_layout.py", "layouts/ghobadi2020-config3.json")
    assert "  2         28         28         28       0.100399  2,3" in out
    assert "redundancy level: 2" in out
    assert "required max thrust after any 2 failures: 2.78887 N" in out


def test_audit_example_streams_a_bounded_audit():
    out = run_example("audit_layout.py", "layouts/shuttle-rcs-like.json", "--max-failures", 1)
    assert "44 thrusters" in out and "  1         44" in out


def test_compare_example():
    out = run_example("compare_allocators.py", "layouts/ghobadi2020-config3.json", "--demands", 2000,
                      "--samples", 50, "--allocators", "pinv,direct,lp")
    assert "direct  exact (= AMS)    volume ratio 1" in out
    assert "  100.00%" in out


def test_monte_carlo_example():
    out = run_example("monte_carlo.py", "layouts/ghobadi2020-config3.json", "--trials", 200000)
    assert "inside the interval" in out
