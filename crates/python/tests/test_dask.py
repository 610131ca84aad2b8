"""The dask example on a LocalCluster: the grasp database answered in order, equal to solving each
grasp alone, a bad line reported by number."""

import importlib.util
import json
import pathlib

import numpy as np
import pytest

import sfc
from conftest import wrenches_of

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "dask_batch.py"


def _example():
    spec = importlib.util.spec_from_file_location("dask_batch", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_dask_example_solves_a_grasp_database(tmp_path):
    distributed = pytest.importorskip("dask.distributed", reason="dask is not installed (pip install 'dask[distributed]')")
    cases = [c["scenario"] for c in sfc.suite(random=30) if c["label"].startswith("seed")]
    lines = [json.dumps(s) for s in cases]
    lines.insert(7, '{"contacts": [], "wrenches": []}')  # line 8: no contacts
    lines.insert(12, "not json")  # line 13
    path = tmp_path / "grasps.jsonl"
    path.write_text("\n".join(lines) + "\n")
    example = _example()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            rows = example.run(path, client, shard_size=5, method="polar", j=8, k=2)
    assert [r["line"] for r in rows] == list(range(1, len(lines) + 1))
    assert "contacts" in rows[7]["error"] and "error" in rows[12]
    good = [r for r in rows if "error" not in r]
    assert len(good) == len(cases)
    for row, scenario in zip(good, cases):
        alone = sfc.Grasp(scenario).solve(wrenches_of(scenario), method="polar", j=8, k=2)
        assert row["points"] == len(alone) and row["optimal"] == alone.status.count("optimal")
        assert row["s_sum"] == pytest.approx(float(np.nansum(alone.s)), rel=1e-9)
