"""The package's shapes, dtypes and contract, and every bad input raising ValueError by name."""

import json
import pathlib
import math

import numpy as np
import pytest

import sfc
from conftest import wrenches_of


def test_flask_is_the_scenario_file_as_a_dict():
    f = sfc.flask(points=3)
    assert set(f) == {"name", "contacts", "wrenches", "times"}
    assert len(f["contacts"]) == 3 and len(f["wrenches"]) == 3
    assert f["times"] == [0.0, 1.5, 3.0]
    assert {c["model"] for c in f["contacts"]} == {"soft-linear"}
    e = sfc.flask(points=5, model="soft-elliptic", mu=0.3, mu_s=0.5)
    assert {c["model"] for c in e["contacts"]} == {"soft-elliptic"}
    assert {(c["mu"], c["mu_s"]) for c in e["contacts"]} == {(0.3, 0.5)}


def test_load_reads_what_flask_writes(write_scenario):
    f = sfc.flask(points=7)
    assert sfc.load(write_scenario(f)) == f


def test_solution_shapes_and_dtypes(flask_small):
    g = sfc.Grasp(flask_small)
    w = wrenches_of(flask_small)
    sol = g.solve(w, j=10, k=1)
    n, m = len(w), len(flask_small["contacts"])
    assert len(sol) == n
    assert sol.s.shape == (n,) and sol.s.dtype == np.float64
    assert sol.forces.shape == (n, m, 4) and sol.forces.dtype == np.float64
    assert sol.time_ns.shape == (n,) and sol.time_ns.dtype == np.float64
    assert sol.iterations.shape == (n,) and sol.iterations.dtype == np.int64
    assert sol.pivots.shape == (n,) and sol.pivots.dtype == np.int64
    assert sol.certificate.shape == (n, 6)
    assert sol.status == ["optimal"] * n
    assert sol.s_lower is None and sol.gap is None
    assert np.all(sol.time_ns > 0)
    # s is the sum of the normal forces (eq. 17).
    assert np.allclose(sol.s, sol.forces[:, :, 0].sum(axis=1), rtol=1e-9)
    b = g.solve(w, j=10, k=1, bracket=True)
    assert b.s_lower.shape == (n,) and b.gap.shape == (n,)
    assert np.all(b.s_lower <= b.s) and np.all(b.gap >= 0)
    assert np.allclose(b.gap, b.s / b.s_lower - 1, rtol=1e-9)


def test_wrenches_may_be_lists_ints_or_empty(flask_small):
    g = sfc.Grasp(flask_small["contacts"])
    w = wrenches_of(flask_small)
    from_list = g.solve(flask_small["wrenches"], j=10, k=1)
    # The second call starts warm from the first's last optimum: equal to round-off.
    np.testing.assert_allclose(from_list.s, g.solve(w, j=10, k=1).s, rtol=1e-12)
    ints = g.solve(np.array([[0, 0, -1, 0, 0, 0]]), j=10, k=1)
    assert ints.status == ["optimal"]
    empty = g.solve(np.zeros((0, 6)), j=10, k=1)
    assert len(empty) == 0 and empty.forces.shape == (0, 3, 4)


def test_an_infeasible_wrench_is_nan_with_its_certificate():
    # Two frictionless fingers pressing along x cannot hold any weight along z.
    contacts = [
        {"position": [10, 0, 0], "normal": [-1, 0, 0], "model": "frictionless"},
        {"position": [-10, 0, 0], "normal": [1, 0, 0], "model": "frictionless"},
    ]
    for method in ("polar", "l1lp", "socp"):
        sol = sfc.Grasp(contacts).solve([[0, 0, -1, 0, 0, 0], [0, 0, 0, 0, 0, 0]], method=method, j=4, k=1)
        assert sol.status == ["infeasible", "optimal"], method
        assert math.isnan(sol.s[0]) and np.all(np.isnan(sol.forces[0]))
        u = sol.certificate[0]
        assert np.all(np.isfinite(u)) and -np.dot([0, 0, -1, 0, 0, 0], u) > 0, method
        assert np.all(np.isnan(sol.certificate[1])) and sol.s[1] == 0


def test_closure_and_recommend_are_dicts(flask_small):
    g = sfc.Grasp(flask_small)
    c = g.closure(j=10, k=1)
    assert c["force_closure"] is True and c["j"] == 10 and len(c["directions"]) == 12
    r = sfc.recommend(g, wrenches_of(flask_small), tolerance=0.05)
    assert r["judged_by"] == "gap" and r["gap_max"] <= 0.05 and r["j"] >= 3
    # A grasp may be given as what Grasp() takes; the cell does not depend on the clock.
    again = sfc.recommend(flask_small, wrenches_of(flask_small), tolerance=0.05)
    assert (again["j"], again["k"], again["gap_max"]) == (r["j"], r["k"], r["gap_max"])


def test_suite_cases_are_scenario_dicts():
    cases = sfc.suite(random=3)
    assert any(c["label"].startswith("flask") for c in cases)
    assert sum(c["label"].startswith("seed") for c in cases) == 3
    for c in cases:
        sfc.Grasp(c["scenario"])  # every case is a valid grasp


GOOD = {"position": [10, 0, 0], "normal": [-1, 0, 0], "model": "soft-linear", "mu": 0.2, "mu_s": 0.4}

BAD_GRASPS = [
    ([], "contacts: a grasp needs at least one contact"),
    ([{**GOOD, "mu": -1}], "contacts[0].mu"),
    ([{k: v for k, v in GOOD.items() if k != "mu_s"}], "contacts[0].mu_s: required for model `soft-linear`"),
    ([GOOD, {**GOOD, "colour": "red"}], "contacts[1]"),
    ([{**GOOD, "model": "sticky"}], "contacts[0].model"),
    ([{**GOOD, "normal": [0, 0, 0]}], "contacts[0].normal"),
    ([{**GOOD, "position": [float("nan"), 0, 0]}], "contacts[0].position"),
    ([{**GOOD, "position": [1, 2]}], "contacts[0].position"),
    ("not a list", "contacts: expected a list"),
    ({"wrenches": []}, "contacts"),
    ([{**GOOD, "mu": object()}], "contacts"),
]


@pytest.mark.parametrize("contacts, message", BAD_GRASPS)
def test_bad_contacts_raise_value_error_naming_the_field(contacts, message):
    with pytest.raises(ValueError) as e:
        sfc.Grasp(contacts)
    assert message in str(e.value)


def _grasp():
    return sfc.Grasp([GOOD, {**GOOD, "position": [-10, 0, 0], "normal": [1, 0, 0]}])


W1 = [[0, 0, -1, 0, 0, 0]]

BAD_SOLVES = [
    (dict(wrenches=np.zeros((3, 5))), "wrenches: expected an (n, 6) array"),
    (dict(wrenches=np.zeros((3, 5))), "got shape (3, 5)"),
    (dict(wrenches=np.zeros(6)), "got shape (6)"),
    (dict(wrenches=[["a"] * 6]), "wrenches: expected an (n, 6) array of numbers"),
    (dict(wrenches=[[0, 0, float("nan"), 0, 0, 0]]), "wrenches[0][2]"),
    (dict(wrenches=[[0] * 6, [0, 0, 0, 0, float("inf"), 0]]), "wrenches[1][4]"),
    (dict(wrenches=W1, j=2), "--j"),
    (dict(wrenches=W1, j=-1), "--j"),
    (dict(wrenches=W1, k=0), "--k"),
    (dict(wrenches=W1, j=2.5), "--j: expected an integer"),
    (dict(wrenches=W1, method="simplex"), "--method: `simplex` is not a method"),
    (dict(wrenches=W1, method=3), "--method"),
    (dict(wrenches=W1, backend="gurobi", method="l1lp"), "--backend: `gurobi` is not compiled in"),
    (dict(wrenches=W1, backend="clarabel"), "--backend: the polar method has no backends"),
    (dict(wrenches=W1, backend="cvx", method="socp"), "--backend: `cvx` is not a backend of the socp method"),
    (dict(wrenches=W1, bracket=True, method="socp"), "--bracket"),
]


@pytest.mark.parametrize("kwargs, message", BAD_SOLVES)
def test_bad_solves_raise_value_error_naming_the_argument(kwargs, message):
    with pytest.raises(ValueError) as e:
        _grasp().solve(**kwargs)
    assert message in str(e.value)


BAD_CALLS = [
    (lambda: sfc.flask(points=0), "--points"),
    (lambda: sfc.flask(points=-3), "--points"),
    (lambda: sfc.flask(points=3.5), "--points"),
    (lambda: sfc.flask(model="hard"), "--model: `hard` is not a model of the flask"),
    (lambda: sfc.flask(mu=-0.2), "--mu"),
    (lambda: sfc.flask(mu_s=float("nan")), "--mu-s"),
    (lambda: sfc.load("/nonexistent/grasp.json"), "/nonexistent/grasp.json"),
    (lambda: _grasp().closure(j=1), "--j"),
    (lambda: sfc.recommend(_grasp(), W1, tolerance=0), "--tolerance"),
    (lambda: sfc.recommend(_grasp(), W1, tolerance=0.01, j_max=2), "--j-max"),
    (lambda: sfc.recommend(_grasp(), np.zeros((0, 6))), "wrenches: empty"),
    (lambda: sfc.solve_many([_grasp()], []), "wrenches_list: 0 arrays for 1 grasps"),
    (lambda: sfc.solve_many([_grasp(), _grasp()], [W1, np.zeros((2, 7))]), "wrenches_list[1]: expected an (n, 6) array"),
    (lambda: sfc.solve_many([_grasp(), [{**GOOD, "mu": 0}]], [W1, W1]), "grasps[1]: contacts[0].mu"),
    (lambda: sfc.solve_many([_grasp()], [W1], threads=0), "--threads"),
]


@pytest.mark.parametrize("call, message", BAD_CALLS)
def test_bad_calls_raise_value_error_naming_what_is_wrong(call, message):
    with pytest.raises(ValueError) as e:
        call()
    assert message in str(e.value)


def test_a_bad_file_is_refused_by_field(write_scenario):
    f = sfc.flask(points=3)
    f["wrenches"][1] = [0, 0, 0]
    with pytest.raises(ValueError) as e:
        sfc.load(write_scenario(f))
    assert "wrenches[1]" in str(e.value)


def _undecidable():
    path = pathlib.Path(__file__).resolve().parents[2] / "cli" / "tests" / "cases" / "undecidable.json"
    return json.loads(path.read_text())


@pytest.mark.parametrize("method, backend", [("polar", None), ("l1lp", None), ("socp", None), ("socp", "clarabel")])
def test_an_undecidable_row_costs_no_other_row_its_answer(method, backend):
    # crates/cli/tests/cases/undecidable.json: its second wrench no method can decide.
    case = _undecidable()
    sol = sfc.Grasp(case).solve(wrenches_of(case), method=method, backend=backend, j=8, k=1)
    assert sol.status == ["optimal", "unproven", "optimal"], method
    assert sol.error[0] is None and sol.error[2] is None
    assert "no certificate" in sol.error[1]
    assert math.isnan(sol.s[1]) and np.all(np.isnan(sol.forces[1]))
    assert sol.s[0] == pytest.approx(1.0, rel=1e-9) and sol.s[2] == 0.0
    [many] = sfc.solve_many([case], [wrenches_of(case)], method=method, backend=backend, j=8, k=1)
    assert many.status == sol.status
