"""Attainable sets, redundancy, audits and reliability: the bindings against the CLI's --json."""

import json

import numpy as np
import pytest

import thrustspace as ts
from conftest import LAYOUTS, REPO, cli_json, run_cli

# Layouts whose failures are thruster subsets (no stuck-on modes or failure groups): the library's
# audit and the CLI's agree on them record for record.
SUBSET_LAYOUTS = [p for p in LAYOUTS if not ts.load_layout(str(p)).has_failure_events]


def spaces(layout):
    # The 6-D set of the 44-jet layout has ~10^6 candidate hyperplanes (seconds per run, twice):
    # wrench space is compared on the smaller layouts.
    if not layout.has_force_directions:
        return ["torque"]
    return ["torque", "force"] + (["wrench"] if len(layout) <= 16 else [])


@pytest.mark.parametrize("path", LAYOUTS, ids=lambda p: p.name)
def test_attainable_set_equals_the_cli(path):
    layout = ts.load_layout(str(path))
    for space in spaces(layout):
        cli = cli_json("ams", path, "--space", space)
        ams = ts.attainable_set(layout, space=space, sphere=cli.get("sphere_radius"))
        assert ams.volume == cli["volume"]
        assert ams.inscribed_radius == cli["inscribed_radius"]
        assert ams.dimension == cli["dimension"]
        assert ams.facet_count == cli["facet_count"]
        assert ams.sphere_covered == cli.get("sphere_covered")
        if cli["facets"]:
            normals = np.array([f["normal"] for f in cli["facets"]])
            np.testing.assert_array_equal(ams.facet_normals, normals)
            np.testing.assert_array_equal(ams.facet_offsets, [f["offset"] for f in cli["facets"]])
        if space != "wrench":
            np.testing.assert_array_equal(ams.vertices, np.array(cli["vertices"]))


@pytest.mark.parametrize("path", LAYOUTS, ids=lambda p: p.name)
def test_vertices_lie_inside_every_facet_and_on_some(path):
    layout = ts.load_layout(str(path))
    ams = ts.attainable_set(layout)
    slack = ams.vertices @ ams.facet_normals.T - ams.facet_offsets  # (V, F), <= 0
    scale = np.abs(ams.facet_offsets).max()
    assert slack.max() <= 1e-12 * scale
    assert np.all(np.abs(slack).min(axis=1) <= 1e-12 * scale)
    # Every facet's polygon is listed by vertex index; its at-max / at-min / free thrusters add up.
    for k in range(ams.facet_count):
        facet = ams.facet(k)
        assert len(facet["at_max"]) + len(facet["at_min"]) + len(facet["free"]) == len(layout)


def test_failures_by_id_index_and_list_agree():
    layout = ts.load_layout(str(REPO / "layouts" / "ghobadi2020-config3.json"))
    by_ids = ts.attainable_set(layout, failed=["2", "3"])
    assert ts.attainable_set(layout, failed=[1, 2]).volume == by_ids.volume
    assert ts.attainable_set(layout, failed="2,3").volume == by_ids.volume
    assert ts.attainable_set(layout, failed=np.array([1, 2])).volume == by_ids.volume
    cli = cli_json("ams", REPO / "layouts" / "ghobadi2020-config3.json", "--fail", "2,3")
    assert by_ids.volume == cli["volume"] and by_ids.inscribed_radius == cli["inscribed_radius"]
    assert by_ids.failed == [1, 2]
    with pytest.raises(ts.InputError, match=r"^attainable_set: failed\[0\]: expected a thruster id of the layout, found \"9\""):
        ts.attainable_set(layout, failed=["9"])
    with pytest.raises(ts.InputError, match=r"failed\[1\]: expected each thruster once"):
        ts.attainable_set(layout, failed=[1, "2"])
    with pytest.raises(ts.InputError, match=r"failed\[0\]: expected a thruster index in \[0, 8\), found 8"):
        ts.attainable_set(layout, failed=[8])
    with pytest.raises(ts.InputError, match=r"attainable_set\(space\)"):
        ts.attainable_set(layout, space="rotation")
    with pytest.raises(ts.InputError, match=r"force"):
        ts.attainable_set(layout, space="force")  # matrix form without force directions


@pytest.mark.parametrize("path", LAYOUTS, ids=lambda p: p.name)
def test_redundancy_equals_the_cli(path):
    layout = ts.load_layout(str(path))
    cli = cli_json("redundancy", path)
    r = ts.redundancy(layout)
    assert r.level == cli["redundancy_level"]
    assert r.rank == cli["rank"]
    assert r.positively_spanning == cli["positively_spanning"]
    assert r.hyperplanes == cli["hyperplanes_checked"]
    assert r.minimal_cut_sets == cli["minimal_cut_sets"]
    assert r.critical_normals.shape == (len(cli["critical_hyperplanes"]), 3)


def bounded(layout):
    return None if len(layout) <= 12 else 3


@pytest.mark.parametrize("path", SUBSET_LAYOUTS, ids=lambda p: p.name)
def test_audit_equals_the_cli_record_for_record(path, tmp_path):
    layout = ts.load_layout(str(path))
    k = bounded(layout)
    jsonl = tmp_path / "records.jsonl"
    args = ["audit", path, "--jsonl", jsonl] + (["--max-failures", k] if k is not None else [])
    cli = cli_json(*args)
    result = ts.audit(layout, max_failures=k, sphere=cli["sphere_radius"], tolerate=cli["tolerate"])
    assert result.subsets_checked == cli["subsets_checked"]
    assert result.redundancy_level == cli["redundancy_level"]
    assert result.active_states_by_failures == cli["active_states_by_failures"]
    assert result.subsets_by_failures == cli["subsets_by_failures"]
    assert result.minimal_cut_sets == cli["minimal_cut_sets"]
    assert result.smallest_volume_by_failures == cli["smallest_volume_by_failures"]
    assert result.covered_states_by_failures == cli.get("covered_states_by_failures")
    assert result.required_thrust == cli["required_thrust_N"]
    for ours, theirs in zip(result.worst_inscribed_radius_by_failures, cli["worst_inscribed_radius_by_failures"]):
        assert ours["inscribed_radius"] == theirs["inscribed_radius"]
        assert ours["failed"] == theirs["failed"]
    lines = [json.loads(line) for line in jsonl.read_text().splitlines()]
    records = result.records
    assert records.dtype == ts.AUDIT_RECORD_DTYPE and len(records) == len(lines)
    for row, line in zip(records, lines):
        assert ts.mask_ids(layout, int(row["failed"])) == line["failed"]
        assert bool(row["active"]) == line["active"]
        assert int(row["redundancy_level"]) == line["redundancy_level"]
        assert float(row["ams_volume"]) == line["ams_volume"]
        assert float(row["inscribed_radius"]) == line["inscribed_radius"]
        assert int(row["covered"]) == (-1 if line.get("covered") is None else int(line["covered"]))


def test_streamed_audit_equals_the_whole_one():
    layout = ts.load_layout(str(REPO / "layouts" / "ghobadi2020-config1.json"))  # 18 jets, 2^18 subsets
    whole = ts.audit(layout, sphere=0.1)
    batches = []
    with ts.audit_records(layout, sphere=0.1, batch=10000) as stream:
        for batch in stream:
            assert len(batch) <= 10000
            batches.append(batch)
        summary = stream.summary
    streamed = np.concatenate(batches)
    assert len(batches) > 20
    np.testing.assert_array_equal(streamed, whole.records)
    assert summary.subsets_checked == whole.subsets_checked == 2 ** 18
    assert summary.active_states_by_failures == whole.active_states_by_failures


def test_a_stream_closed_early_cancels_the_audit():
    layout = ts.load_layout(str(REPO / "layouts" / "ghobadi2020-config1.json"))
    stream = ts.audit_records(layout, batch=1000)
    first = next(stream)
    assert len(first) == 1000
    stream.close()
    assert stream.summary.cancelled
    with pytest.raises(StopIteration):
        next(stream)


def test_audit_refuses_records_it_cannot_hold_and_bad_options():
    layout = ts.load_layout(str(REPO / "layouts" / "shuttle-rcs-like.json"))  # 44 jets
    with pytest.raises(ts.InputError, match=r"^audit\(records\): expected records=False or audit_records\(\)"):
        ts.audit(layout, max_failures=8)
    with pytest.raises(ts.InputError, match="max_failures"):
        ts.audit(layout, records=False)  # a full 2^44 enumeration
    with pytest.raises(ts.InputError, match=r"audit_records\(batch\)"):
        ts.audit_records(layout, max_failures=1, batch=0)


@pytest.mark.parametrize("name", ["ghobadi2020-config1.json", "ghobadi2020-config3.json", "example-bus.json"])
def test_reliability_equals_the_cli(name):
    path = REPO / "layouts" / name
    layout = ts.load_layout(str(path))
    cli = cli_json("reliability", path)
    r = ts.reliability(layout)
    assert r["layout_reliability"] == cli["layout_reliability"]
    assert r["layout_unreliability"] == cli["layout_unreliability"]
    assert r["method"] == cli["method"]
    assert r["mttf_s"] == cli["mttf_s"]
    assert r["minimal_cut_sets"] == cli["minimal_cut_sets"]
    np.testing.assert_array_equal(r["thruster_reliability"], [t["reliability"] if isinstance(t, dict) else t
                                                              for t in cli["thruster_reliability"]])
    assert r["curve"].shape == (101, 2) and r["curve"][0, 1] == 1.0


def test_paper1_published_numbers():
    """Paper 1 Table 9 (configuration 3: 1, 8, 28, 40, 20 active states) and its 2.8 N sizing."""
    layout = ts.load_layout(str(REPO / "layouts" / "ghobadi2020-config3.json"))
    result = ts.audit(layout, sphere=0.1, tolerate=2)
    assert result.active_states_by_failures[:5] == [1, 8, 28, 40, 20]
    assert result.required_thrust == pytest.approx(2.78887, abs=5e-6)
    assert sum(result.records["active"]) == 97
