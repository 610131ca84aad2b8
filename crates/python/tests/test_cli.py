"""Every answer equals the command line's on the same input: the flask, the agreement suite, the
bracket, closure and recommend, and the same error message for the same bad input."""

import math

import numpy as np
import pytest

import sfc
from conftest import wrenches_of

# Both front doors run the same Rust code and the CLI prints floats that read back exactly
# (shortest round trip), so the numbers agree to the last bit; the tolerance only absorbs a
# difference in how a platform formats them.
REL = 1e-12


def _same(a, b):
    return a == b or (a is not None and b is not None and abs(a - b) <= REL * max(1.0, abs(a), abs(b)))


def _check_points(sol, points, context):
    assert len(sol) == len(points), context
    for i, p in enumerate(points):
        assert sol.status[i] == p["status"], (context, i)
        if p["status"] == "optimal":
            assert _same(sol.s[i], p["s"]), (context, i, sol.s[i], p["s"])
            got = sol.forces[i]
            for c, f in enumerate(p["forces"]):
                for q in range(4):
                    assert _same(got[c][q], f[q]), (context, i, c, q)
            assert sol.iterations[i] == p["iterations"] and sol.pivots[i] == p["pivots"], (context, i)
        else:
            assert math.isnan(sol.s[i]), (context, i)
            cert = p.get("certificate")
            if cert is None:
                assert np.all(np.isnan(sol.certificate[i])), (context, i)
            else:
                assert all(_same(x, y) for x, y in zip(sol.certificate[i], cert)), (context, i)
        if "gap" in p:
            assert _same(sol.s_lower[i], p["s_lower"]) or (p["s_lower"] is None and math.isnan(sol.s_lower[i]))
            assert _same(sol.gap[i], p["gap"]) or (p["gap"] is None and not math.isfinite(sol.gap[i]))


@pytest.mark.parametrize(
    "model, method, backend, j, k, bracket",
    [
        ("soft-linear", "polar", None, 10, 1, False),
        ("soft-elliptic", "polar", None, 8, 3, True),
        ("soft-linear", "l1lp", "microlp", 6, 1, False),
        ("soft-elliptic", "socp", None, 10, 2, False),
        ("soft-linear", "socp", "clarabel", 10, 1, False),
    ],
)
def test_the_flask_equals_the_cli(cli, write_scenario, model, method, backend, j, k, bracket):
    f = sfc.flask(points=61, model=model)
    args = ["solve", write_scenario(f), "--method", method, "--j", j, "--k", k]
    if backend:
        args += ["--backend", backend]
    if bracket:
        args += ["--bracket"]
    code, out, err = cli(*args)
    assert code == 0, err
    sol = sfc.Grasp(f).solve(wrenches_of(f), method=method, j=j, k=k, backend=backend, bracket=bracket)
    assert sol.method == out["method"]
    _check_points(sol, out["points"], (model, method))


def test_the_agreement_suite_equals_the_cli(cli, write_scenario):
    for case in sfc.suite(random=12):
        if case["label"].startswith("flask"):
            continue  # above
        scenario = case["scenario"]
        path = write_scenario(scenario)
        for method in ("polar", "socp"):
            code, out, err = cli("solve", path, "--method", method, "--j", case["j"], "--k", case["k"])
            assert code == 0, (case["label"], err)
            sol = sfc.Grasp(scenario).solve(wrenches_of(scenario), method=method, j=case["j"], k=case["k"])
            _check_points(sol, out["points"], (case["label"], method))


def test_closure_and_recommend_equal_the_cli(cli, write_scenario):
    f = sfc.flask(points=21, model="soft-elliptic")
    path = write_scenario(f)
    code, out, _ = cli("closure", path, "--j", 6, "--k", 2)
    assert code == 0 and sfc.Grasp(f).closure(j=6, k=2) == out
    code, out, _ = cli("recommend", path, "--tolerance", 0.02)
    assert code == 0
    mine = sfc.recommend(f, wrenches_of(f), tolerance=0.02)
    out.pop("time_median_ns"), mine.pop("time_median_ns")  # measured, so never equal
    assert mine == out


def test_flask_equals_sfc_scenario_flask(cli):
    code, out, _ = cli("scenario", "flask", "--points", 11, "--model", "soft-elliptic", "--mu", 0.3)
    assert code == 0 and sfc.flask(points=11, model="soft-elliptic", mu=0.3) == out


@pytest.mark.parametrize(
    "edit, args, kwargs",
    [
        (lambda f: f["contacts"][1].update(mu=-1.0), [], {}),
        (lambda f: f["contacts"][0].pop("mu_s"), [], {}),
        (lambda f: None, ["--j", 2], {"j": 2}),
        (lambda f: None, ["--k", 0], {"k": 0}),
        (lambda f: None, ["--backend", "clarabel"], {"backend": "clarabel"}),
    ],
)
def test_the_same_bad_input_gives_the_same_message(cli, write_scenario, edit, args, kwargs):
    f = sfc.flask(points=3)
    edit(f)
    code, _, err = cli("solve", write_scenario(f), "--method", "polar", *args)
    assert code == 2
    with pytest.raises(ValueError) as e:
        sfc.Grasp(f).solve(wrenches_of(f), **kwargs)
    # The CLI's line is "error: <file>: <message>" or "error: <message>".
    assert err.strip().endswith(str(e.value)), (err, str(e.value))
