"""The package itself: the issue's one-liner, the typing stubs in step with the module, the install."""

import ast
import inspect
import os
import pathlib
import subprocess
import sys

import pytest

import thrustspace as ts
from conftest import REPO, cli_json

PACKAGE = pathlib.Path(ts.__file__).parent


def test_the_one_liner_equals_the_cli():
    env = dict(os.environ, PYTHONPATH=str(PACKAGE.parent))
    out = subprocess.run(
        [sys.executable, "-c",
         "import thrustspace as ts; print(ts.attainable_set(ts.load_layout('layouts/ghobadi2020-config3.json')).volume)"],
        capture_output=True, text=True, cwd=REPO, env=env, check=True).stdout
    assert float(out) == cli_json("ams", "layouts/ghobadi2020-config3.json")["volume"]
    assert repr(float(out)) == out.strip()


def stub_names(path):
    tree = ast.parse(path.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names, {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}


def test_stubs_name_every_binding_and_nothing_else():
    from thrustspace import _thrustspace as module

    names, classes = stub_names(PACKAGE / "_thrustspace.pyi")
    public = {n for n in dir(module) if not n.startswith("__") or n == "__version__"}
    public -= {"Numbers", "Thrusters"}
    assert public == names - {"Numbers", "Thrusters"}, public ^ (names - {"Numbers", "Thrusters"})
    for name, node in classes.items():
        stubbed = {m.name for m in node.body if isinstance(m, ast.FunctionDef)} | {
            m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        bound = {n for n in dir(getattr(module, name)) if not n.startswith("_")} | (
            {"__len__", "__iter__", "__next__", "__enter__", "__exit__"} & set(dir(getattr(module, name))))
        bound -= set(dir(ValueError)) if name == "InputError" else set()
        if name == "InputError":
            continue  # attributes set per instance
        assert bound == stubbed - {"__init__"}, (name, bound ^ (stubbed - {"__init__"}))


def test_stub_signatures_match_the_bindings():
    """Every function's parameter names, in order, as pybind11 reports them."""
    from thrustspace import _thrustspace as module

    tree = ast.parse((PACKAGE / "_thrustspace.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            signature = getattr(module, node.name).__doc__.splitlines()[0]
            parsed = ast.parse("def " + signature.split(" -> ")[0] + ": pass").body[0]
            assert [a.arg for a in parsed.args.args] == [a.arg for a in node.args.args], node.name


def test_every_binding_has_a_docstring():
    from thrustspace import _thrustspace as module

    for name in dir(module):
        obj = getattr(module, name)
        if callable(obj) and not name.startswith("_") and not isinstance(obj, type(ValueError)):
            assert obj.__doc__ and len(obj.__doc__.splitlines()) > 1, name


def test_the_module_loads_without_numpy_until_an_array_is_needed():
    """Only calls that return arrays import numpy (an interpreter without it still gets volumes)."""
    env = dict(os.environ, PYTHONPATH=str(PACKAGE.parent))
    code = ("import sys; sys.modules['numpy'] = None\n"
            "import thrustspace as ts\n"
            "print(ts.attainable_set(ts.load_layout('layouts/ghobadi2020-config3.json')).volume)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, env=env)
    assert done.returncode == 0, done.stderr


def test_installed_package_imports_from_the_site_path(tmp_path):
    build = pathlib.Path(os.environ.get("THRUSTSPACE_BUILD_DIR", PACKAGE.parents[1]))
    if not (build / "cmake_install.cmake").exists():
        pytest.skip("no build tree to install")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix)], check=True,
                   capture_output=True)
    sites = list(prefix.glob("lib/python3*/*-packages/thrustspace/__init__.py"))
    assert len(sites) == 1, list(prefix.rglob("thrustspace"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(sites[0].parents[1])
    out = subprocess.run([sys.executable, "-c",
                          "import thrustspace as ts; print(ts.__file__); "
                          "print(ts.attainable_set(ts.load_layout('layouts/ghobadi2020-config3.json')).volume)"],
                         capture_output=True, text=True, cwd=REPO, env=env, check=True).stdout.split()
    assert out[0].startswith(str(prefix))
    assert float(out[1]) == cli_json("ams", "layouts/ghobadi2020-config3.json")["volume"]
