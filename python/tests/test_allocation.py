"""Allocators (one demand and vectorised batches) and the comparison, against the CLI."""

import numpy as np
import pytest

import thrustspace as ts
from conftest import REPO, cli_json

CONFIG3 = REPO / "layouts" / "ghobadi2020-config3.json"


@pytest.fixture(scope="module")
def config3():
    return ts.load_layout(str(CONFIG3))


def demands_in_ball(count, radius, seed=1, dimension=3):
    rng = np.random.default_rng(seed)
    x = rng.standard_normal((count, dimension))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    return x * radius * rng.random((count, 1)) ** (1 / dimension)


@pytest.mark.parametrize("name", ["pinv", "rpi", "direct", "lp", "qp"])
def test_single_allocation_equals_the_cli(config3, name):
    cli = cli_json("alloc", CONFIG3, "--allocator", name, "--torque=0.01,-0.02,0.03", "--fail", "2")
    a = ts.make_allocator(name, config3, failed=["2"]).allocate([0.01, -0.02, 0.03])
    assert a.status == cli["status"]
    np.testing.assert_array_equal(a.thrust, [cli["thrust_N"][i] for i in config3.ids]
                                  if isinstance(cli["thrust_N"], dict) else cli["thrust_N"])
    assert a.thrust[1] == 0.0


@pytest.mark.parametrize("name", ["pinv", "rpi", "direct", "lp", "qp"])
def test_batch_equals_one_at_a_time_and_any_thread_count(config3, name):
    demands = demands_in_ball(3000 if name != "lp" else 600, 0.5)
    allocator = ts.make_allocator(name, config3, failed=[0])
    batch = allocator.allocate(demands)
    assert batch["thrust"].shape == (len(demands), 8) and batch["residual"].shape == (len(demands), 3)
    again = allocator.allocate(demands, threads=1)
    singles = [allocator.allocate(demands[k]) for k in range(0, len(demands), 97)]
    if name == "lp":
        # lp's minimum-fuel optimum is not unique on this layout and GLPK starts each solve from
        # the previous basis: among equal-fuel thrusts the one returned depends on the demand
        # before it. The fuel, the achieved torque and the status do not.
        np.testing.assert_allclose(batch["thrust"].sum(axis=1), again["thrust"].sum(axis=1), rtol=1e-9)
        np.testing.assert_allclose(batch["achieved"], again["achieved"], atol=1e-12)
        for k, one in zip(range(0, len(demands), 97), singles):
            assert batch["thrust"][k].sum() == pytest.approx(one.thrust.sum(), rel=1e-9)
            np.testing.assert_allclose(batch["residual"][k], one.residual, atol=1e-12)
            assert ts.STATUS_NAMES[batch["status_code"][k]] == one.status
    else:
        np.testing.assert_array_equal(batch["thrust"], again["thrust"])
        for k, one in zip(range(0, len(demands), 97), singles):
            np.testing.assert_array_equal(batch["thrust"][k], one.thrust)
            np.testing.assert_array_equal(batch["residual"][k], one.residual)
            assert ts.STATUS_NAMES[batch["status_code"][k]] == one.status
    # Bounds hold and failed thrusters stay off; achieved + residual = demand.
    assert np.all(batch["thrust"] >= config3.min_thrust - 1e-12)
    assert np.all(batch["thrust"] <= config3.max_thrust + 1e-12)
    assert np.all(batch["thrust"][:, 0] == 0.0)
    np.testing.assert_allclose(batch["achieved"] + batch["residual"], demands, atol=1e-12)
    np.testing.assert_allclose(batch["achieved"], batch["thrust"] @ config3.torque_matrix().T, atol=1e-12)
    assert set(ts.status_names(batch["status_code"])) <= set(ts.STATUS_NAMES)


def test_lp_direct_and_qp_reach_the_whole_attainable_set(config3):
    """Demands inside the exact AMS (scaled vertices) are met exactly by lp, direct and qp."""
    ams = ts.attainable_set(config3)
    demands = ams.vertices * 0.999
    for name in ["lp", "direct", "qp"]:
        out = ts.make_allocator(name, config3).allocate(demands)
        assert np.all(out["status_code"] == 0), name
        assert np.abs(out["residual"]).max() < 1e-9


def test_compare_equals_the_cli(config3):
    cli = cli_json("compare", CONFIG3, "--samples", 300)
    ours = ts.compare(config3, samples=300, sphere=cli["sphere_radius"], max_failures=0)
    assert ours["ams_volume"] == cli["ams_volume"]
    assert ours["ams_inscribed_radius"] == cli["ams_inscribed_radius"]
    assert ours["required_thrust_N"] == cli["required_thrust_N"]
    assert ours["tolerate"] == cli["tolerate"]
    for row, theirs in zip(ours["allocators"], cli["allocators"]):
        assert row["name"] == theirs["name"]
        for key in ["method", "attainable_volume", "volume_ratio", "inscribed_radius", "volume_lower",
                    "volume_upper", "inscribed_radius_lower", "inscribed_radius_upper", "skipped"]:
            if key in theirs:
                assert row[key] == theirs[key], (row["name"], key)
    by_name = {r["name"]: r for r in ours["allocators"]}
    assert by_name["lp"]["method"] == "exact (= AMS)" and by_name["lp"]["volume_ratio"] == 1.0
    # direct/lp/qp's required thrust is the audit's, to the last digit.
    assert ours["required_thrust_N"]["direct"] == ts.audit(config3, sphere=0.1, tolerate=2).required_thrust


def test_compare_failure_sweep_equals_the_cli(config3):
    cli = cli_json("compare", CONFIG3, "--samples", 100, "--max-failures", 1, "--sweep-samples", 20)
    ours = ts.compare(config3, samples=100, sphere=0.1, max_failures=1, sweep_samples=20)
    assert len(ours["worst_by_failures"]) == len(cli["worst_by_failures"])
    for a, b in zip(ours["worst_by_failures"], cli["worst_by_failures"]):
        assert a["failures"] == b["failures"]
        for x, y in zip(a["allocators"], b["allocators"]):
            assert x["name"] == y["name"] and x["failed"] == y["failed"]
            assert x["worst_volume_ratio"] == y["worst_volume_ratio"]


def test_allocator_errors(config3):
    with pytest.raises(ts.InputError, match="make_allocator"):
        ts.make_allocator("nope", config3)
    allocator = ts.make_allocator("pinv", config3)
    with pytest.raises(ts.InputError, match=r"^Allocator.allocate\(demands\): expected a demand of shape \(3,\)"):
        allocator.allocate(np.zeros((4, 2)))
    with pytest.raises(ts.InputError, match="finite numbers"):
        allocator.allocate([0.0, np.inf, 0.0])
    with pytest.raises(ts.InputError, match=r"make_allocator\(lp_cost\)"):
        ts.make_allocator("lp", config3, lp_cost=[1, 2])
