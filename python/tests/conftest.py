"""Shared helpers: the repository, the CLI built beside the module, and its --json output."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
LAYOUTS = sorted(p for p in (REPO / "layouts").glob("*.json"))


def cli_path():
    path = os.environ.get("THRUSTSPACE_CLI") or str(REPO / "build" / "cli" / "thrustspace")
    if not os.path.exists(path):
        pytest.skip(f"no CLI at {path} (set THRUSTSPACE_CLI)")
    return path


def run_cli(*args, expect=0):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    done = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, cwd=REPO)
    if expect is not None:
        assert done.returncode == expect, f"{args}: exit {done.returncode}\n{done.stderr}"
    return done.returncode, done.stdout, done.stderr


def cli_json(*args):
    _, out, _ = run_cli(*args, "--json")
    return json.loads(out)


@pytest.fixture(scope="session")
def repo():
    return REPO
