"""simulate() against `thrustspace simulate --json`, and render_ams against `thrustspace render`."""

import json
import pathlib
import struct

import numpy as np
import pytest

import thrustspace as ts
from conftest import REPO, cli_json, run_cli

CONFIG3 = REPO / "layouts" / "ghobadi2020-config3.json"

SUMMARY_KEYS = ["verdict", "reason", "settling_time_s", "final_error_deg", "max_error_deg", "propellant_kg",
                "total_impulse_Ns", "late_error_mean_deg", "max_rate_radps", "allocations", "duration_s",
                "failed", "allocator"]


@pytest.mark.parametrize("fail", [None, "1,4"])
def test_simulate_equals_the_cli(tmp_path, fail):
    args = ["simulate", CONFIG3, "--duration", 60, "--out", tmp_path / "run", "--allocator", "direct"]
    if fail:
        args += ["--fail", fail]
    cli = cli_json(*args)
    ours = ts.simulate(ts.load_layout(str(CONFIG3)), allocator="direct", duration=60, failed=fail)
    for key in SUMMARY_KEYS:
        assert ours[key] == cli[key], key
    for a, b in zip(ours["thrusters"], cli["thrusters"]):
        assert a["id"] == b["id"] and a["pulses"] == b["pulses"] and a["impulse_Ns"] == b["impulse_Ns"]
    history = ours["history"]
    rows = len(history["time_s"])
    assert rows == 601 and history["time_s"][-1] == pytest.approx(60.0)
    assert history["q_NB"].shape == (rows, 4) and history["thrust_N"].shape == (rows, 8)
    np.testing.assert_allclose(np.linalg.norm(history["q_NB"], axis=1), 1.0, atol=1e-9)
    assert history["propellant_kg"][-1] == pytest.approx(ours["propellant_kg"], rel=1e-12)
    if fail:
        assert np.all(history["thrust_N"][:, [0, 3]] == 0.0)


def test_simulate_from_a_scenario_dict_and_file(tmp_path):
    layout = ts.load_layout(str(CONFIG3))
    scenario = {"format": "thrustspace-scenario/1", "target_euler_deg": [5, 0, 0], "duration_s": 30}
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(scenario))
    from_dict = ts.simulate(layout, scenario=scenario)
    from_file = ts.simulate(layout, scenario=str(path))
    assert from_dict["final_error_deg"] == from_file["final_error_deg"]
    cli = cli_json("simulate", CONFIG3, "--scenario", path, "--out", tmp_path / "run")
    assert from_file["final_error_deg"] == cli["final_error_deg"]
    with pytest.raises(ts.InputError, match=r"^simulate\(scenario\): .*step_s"):
        ts.simulate(layout, scenario={"format": "thrustspace-scenario/1", "step_s": -1})
    with pytest.raises(ts.InputError, match=r"simulate: failed\[0\]"):
        ts.simulate(layout, failed=["nine"])


def png_size(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def renderer_available():
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        code, _, _ = run_cli("render", CONFIG3, "--out", pathlib.Path(folder) / "probe.png", "--size", "16x16",
                             expect=None)
    return code == 0


@pytest.mark.skipif(not renderer_available(), reason="built without OSMesa")
@pytest.mark.parametrize("fail", [None, "2,3"])
def test_render_ams_draws_the_cli_figure(tmp_path, fail):
    out = tmp_path / "ams.png"
    args = ["render", CONFIG3, "--out", out, "--size", "320x240"] + (["--fail", fail] if fail else [])
    run_cli(*args)
    png = ts.render_ams(ts.load_layout(str(CONFIG3)), failed=fail, sphere=0.1, size=(320, 240))
    assert png_size(png) == (320, 240)
    assert png == out.read_bytes()  # the same figure, pixel for pixel (render's tests check it)


def test_render_ams_errors():
    layout = ts.load_layout(str(CONFIG3))
    with pytest.raises(ts.InputError, match=r"render_ams\(size\)"):
        ts.render_ams(layout, size=(8, 8))
    with pytest.raises(ts.InputError, match=r"render_ams\(space\)"):
        ts.render_ams(layout, space="wrench")
    with pytest.raises(ts.InputError, match=r"render_ams\(view\)"):
        ts.render_ams(layout, view="sideways")
