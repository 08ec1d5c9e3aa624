"""Layouts: loading, building from arrays and the matrices, against the CLI's `info --json`."""

import numpy as np
import pytest

import thrustspace as ts
from conftest import LAYOUTS, REPO, cli_json, run_cli


@pytest.mark.parametrize("path", LAYOUTS, ids=lambda p: p.name)
def test_loaded_layout_matches_info(path):
    layout = ts.load_layout(str(path))
    info = cli_json("info", path)
    assert layout.name == info["name"]
    assert layout.ids == info["ids"]
    assert len(layout) == len(info["ids"])
    np.testing.assert_array_equal(layout.torque_matrix(), np.array(info["torque_matrix"]))
    np.testing.assert_array_equal(layout.effectiveness_matrix("torque"), layout.torque_matrix())
    if layout.has_force_directions:
        wrench = layout.wrench_matrix()
        np.testing.assert_array_equal(wrench[:3], layout.force_matrix())
        np.testing.assert_array_equal(wrench[3:], layout.torque_matrix())
    else:
        with pytest.raises(ts.InputError):
            layout.force_matrix()


def test_from_arrays_equals_the_json_layout():
    """A geometric layout built from numpy arrays has the same matrices as its layout file."""
    path = REPO / "layouts" / "example-bus-geometric.json"
    original = ts.load_layout(str(path))
    built = ts.Layout.from_arrays(original.positions, original.directions, original.max_thrust,
                                  original.min_thrust, ids=original.ids,
                                  center_of_mass=original.center_of_mass)
    np.testing.assert_allclose(built.wrench_matrix(), original.wrench_matrix(), rtol=0, atol=1e-15)
    assert ts.attainable_set(built).volume == pytest.approx(ts.attainable_set(original).volume, rel=1e-12)


def test_from_arrays_by_hand():
    """Two opposed pairs of jets on the x axis at +-1 m pushing +-y: torque columns about z only."""
    positions = [[1, 0, 0], [1, 0, 0], [-1, 0, 0], [-1, 0, 0]]
    directions = [[0, 2, 0], [0, -1, 0], [0, 1, 0], [0, -1, 0]]  # normalised by the loader
    layout = ts.Layout.from_arrays(positions, directions, 2.0)
    assert layout.ids == ["1", "2", "3", "4"]
    np.testing.assert_array_equal(layout.torque_matrix(),
                                  [[0, 0, 0, 0], [0, 0, 0, 0], [1, -1, -1, 1]])
    np.testing.assert_array_equal(layout.force_matrix(),
                                  [[0, 0, 0, 0], [1, -1, 1, -1], [0, 0, 0, 0]])
    shifted = ts.Layout.from_arrays(positions, directions, 2.0, center_of_mass=[0.5, 0, 0])
    np.testing.assert_array_equal(shifted.torque_matrix()[2], [0.5, -0.5, -1.5, 1.5])


def test_min_on_time_from_arrays_reaches_the_layout():
    """min_on_time (a number or n values) is each thruster's minimum on-time, as in a layout
    file; a bad value is named by its parameter."""
    positions = [[1, 0, 0], [1, 0, 0], [-1, 0, 0], [-1, 0, 0]]
    directions = [[0, 1, 0], [0, -1, 0], [0, 1, 0], [0, -1, 0]]
    assert ts.Layout.from_arrays(positions, directions, 2.0).min_on_time == [None] * 4
    layout = ts.Layout.from_arrays(positions, directions, 2.0, min_on_time=[0.02, 0.02, 0.05, 0.05])
    assert layout.min_on_time == [0.02, 0.02, 0.05, 0.05]
    columns = ts.Layout.from_torque_columns(layout.torque_matrix(), 0.0, 2.0, min_on_time=0.1)
    assert columns.min_on_time == [0.1] * 4
    with pytest.raises(ts.InputError, match=r"min_on_time\[2\]"):
        ts.Layout.from_arrays(positions, directions, 2.0, min_on_time=[0.02, 0.02, -1.0, 0.05])


def test_from_torque_columns_equals_config3():
    original = ts.load_layout(str(REPO / "layouts" / "ghobadi2020-config3.json"))
    built = ts.Layout.from_torque_columns(original.torque_matrix(), 0.0, 2.8, ids=original.ids,
                                          mission={"required_torque_Nm": 0.1})
    np.testing.assert_array_equal(built.torque_matrix(), original.torque_matrix())
    assert built.mission == {"required_torque_Nm": 0.1}
    assert ts.attainable_set(built).volume == ts.attainable_set(original).volume


def test_from_json_dict_and_text():
    document = {"format": "thrustspace-layout/1", "name": "pair",
                "thrusters": [{"id": "a", "torque_arm_m": [1, 0, 0], "max_thrust_N": 1, "min_thrust_N": -1},
                              {"id": "b", "torque_arm_m": [0, 1, 0], "max_thrust_N": 1, "min_thrust_N": -1},
                              {"id": "c", "torque_arm_m": [0, 0, 1], "max_thrust_N": 1, "min_thrust_N": -1}]}
    layout = ts.Layout.from_json(document)
    assert ts.attainable_set(layout).volume == pytest.approx(8.0, rel=1e-15)
    import json
    assert ts.Layout.from_json(json.dumps(document)).ids == ["a", "b", "c"]


def test_errors_name_the_file_field_and_expectation_like_the_cli(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "thrustspace-layout/1", "name": "x", "thrusters": ['
                   '{"id": "1", "torque_arm_m": [1, 0, 0], "max_thrust_N": -1}]}')
    with pytest.raises(ts.InputError) as caught:
        ts.load_layout(str(bad))
    error = caught.value
    assert isinstance(error, ValueError)
    assert error.source == str(bad)
    assert error.field == "thrusters[0].max_thrust_N"
    assert str(error).startswith(f"{bad}: thrusters[0].max_thrust_N: expected ")
    code, out, err = run_cli("ams", bad, expect=None)
    assert code == 3 and out == ""
    assert str(error) in err  # the same message


def test_factory_errors_name_the_parameter():
    with pytest.raises(ts.InputError, match=r"^Layout.from_arrays: max_thrust\[1\]: expected a thrust"):
        ts.Layout.from_arrays(np.zeros((2, 3)), [[1, 0, 0], [0, 1, 0]], [1, -1])
    with pytest.raises(ts.InputError, match=r"directions\[1\]: expected a direction of non-zero length"):
        ts.Layout.from_arrays(np.zeros((2, 3)), [[1, 0, 0], [0, 0, 0]], 1)
    with pytest.raises(ts.InputError, match=r"expected an array of shape \(2, 3\), found shape \(2, 2\)"):
        ts.Layout.from_arrays(np.zeros((2, 3)), np.ones((2, 2)), 1)
    with pytest.raises(ts.InputError, match=r"positions\[0, 1\]: expected a finite number, found nan"):
        ts.Layout.from_arrays([[0, np.nan, 0]], [[1, 0, 0]], 1)
    with pytest.raises(ts.InputError, match=r"ids\[1\]: expected "):
        ts.Layout.from_arrays(np.zeros((2, 3)), np.eye(3)[:2], 1, ids=["a", "a"])
    with pytest.raises(ts.InputError, match=r"Layout.from_torque_columns\(B\): expected an array of shape \(3, n\)"):
        ts.Layout.from_torque_columns(np.ones((2, 4)), 0, 1)
    with pytest.raises(ts.InputError, match=r"umin\[0\]"):
        ts.Layout.from_torque_columns(np.eye(3), [2, 0, 0], 1)


@pytest.mark.parametrize("fmt", ["sdf", "urdf", "px4", "ardupilot", "basilisk-json", "basilisk", "42"])
def test_export_and_import_other_formats_like_the_cli(tmp_path, fmt):
    layout = ts.load_layout(str(REPO / "layouts" / "example-bus-geometric.json"))
    text, dropped = ts.export_layout(layout, fmt)
    extension = {"sdf": ".sdf", "urdf": ".urdf", "px4": ".params", "ardupilot": ".lua",
                 "basilisk-json": ".json", "basilisk": ".py", "42": ".42"}[fmt]
    path = tmp_path / ("bus" + extension)
    path.write_text(text)
    back = ts.import_layout(str(path), fmt)
    np.testing.assert_allclose(back.wrench_matrix(), layout.wrench_matrix(), rtol=0, atol=1e-12)
    assert all(isinstance(d, str) for d in dropped)
    cli_out = tmp_path / ("cli" + extension)
    run_cli("convert", REPO / "layouts" / "example-bus-geometric.json", cli_out, "--to", fmt)
    assert cli_out.read_text() == text  # the same bytes as the CLI writes


def test_hand_written_px4_airframe_imports():
    layout = ts.import_layout(str(REPO / "tests" / "data" / "formats" / "quad_x_airframe"), "px4")
    np.testing.assert_allclose(layout.torque_matrix()[2], [0.05, 0.05, -0.05, -0.05])
    assert "PX4 defaults used" in layout.warnings[0]
    with pytest.raises(ts.InputError, match=r"import_layout\(format\)"):
        ts.import_layout("x", "gazebo")
