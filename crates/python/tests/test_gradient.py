"""`Grasp.solve(..., gradient=True)` equals `sfc solve --gradient` on the same input, and the
synthesis example converges faster with the analytic gradient than with finite differences."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest

import sfc
from conftest import wrenches_of

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "synthesis.py"


@pytest.mark.parametrize("method", ["polar", "l1lp", "socp"])
def test_the_gradient_equals_the_cli(cli, write_scenario, flask_small, method):
    path = write_scenario(flask_small)
    code, out, err = cli("solve", path, "--method", method, "--gradient")
    assert code == 0, err
    grasp = sfc.Grasp(flask_small)
    sol = grasp.solve(wrenches_of(flask_small), method=method, gradient=True)
    m = len(flask_small["contacts"])
    assert sol.grad_wrench.shape == (len(sol), 6)
    assert sol.grad_position.shape == (len(sol), m, 3)
    assert sol.grad_mu_s.shape == (len(sol), m)
    for i, p in enumerate(out["points"]):
        g = p["grad"]
        assert np.allclose(sol.grad_wrench[i], g["wrench"], rtol=1e-12, atol=0)
        assert np.allclose(sol.grad_position[i], g["position"], rtol=1e-12, atol=0)
        assert np.allclose(sol.grad_normal[i], g["normal"], rtol=1e-12, atol=0)
        assert np.allclose(sol.grad_mu[i], g["mu"], rtol=1e-12, atol=0)
        assert sol.subgradient[i] == (p.get("gradient") == "subgradient")


def test_without_the_flag_there_is_no_gradient(flask_small):
    sol = sfc.Grasp(flask_small).solve(wrenches_of(flask_small)[:2])
    assert sol.grad_wrench is None and sol.subgradient is None


def test_the_synthesis_example_converges_and_the_gradient_pays():
    p = subprocess.run([sys.executable, str(EXAMPLE), "--iterations", "8"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    start = float(lines[0].split()[-2])
    trace = [float(line.split()[-2]) for line in lines if line.strip().startswith("iteration")]
    assert trace and trace[-1] < start
    speedup = float(lines[-1].split()[-1].rstrip("x"))
    assert speedup > 1.0, p.stdout


def _three_fingers(shift=(0.0, 0.0, 0.0)):
    """Three soft fingers about 30 mm from the origin, placed without symmetry (the worst wrench unique), the second
    moved by `shift` with its normal held."""
    points = np.array([[30.0, 0.0, 0.0], [-12.0, 25.0, 11.0], [-9.0, -21.0, -19.0]])
    normals = -points / np.linalg.norm(points, axis=1, keepdims=True)
    points[1] += shift
    contacts = []
    for p, n in zip(points, normals):
        contacts.append({"position": p.tolist(), "normal": n.tolist(), "model": "soft-elliptic", "mu": 0.5, "mu_s": 0.3})
    return {"contacts": contacts, "wrenches": [[0, 0, 1, 0, 0, 0]]}


def test_the_q1_gradient_equals_the_cli_and_finite_differences(cli, write_scenario):
    scenario = _three_fingers()
    code, out, err = cli("quality", write_scenario(scenario), "--j", "10", "--k", "1", "--gradient")
    assert code == 0, err
    q = sfc.Grasp(scenario).quality(j=10, k=1, gradient=True)
    assert q["grad_position"].shape == (3, 3) and q["grad_mu_s"].shape == (3,)
    assert np.allclose(q["grad_position"], out["grad"]["position"], rtol=1e-12, atol=0)
    assert not q["subgradient"]
    # Contact 1's position, moved along y: Q1 is exact, so central differences resolve it.
    h = 1e-4
    up = sfc.Grasp(_three_fingers((0.0, h, 0.0))).quality(j=10, k=1)["q1"]
    down = sfc.Grasp(_three_fingers((0.0, -h, 0.0))).quality(j=10, k=1)["q1"]
    fd = (up - down) / (2 * h)
    assert abs(q["grad_position"][1][1] - fd) <= 1e-5 * abs(q["q1"]) / 30.0 + 1e-4 * abs(fd)
    # The exact bracket's gradient: the same grasp, within a few percent of a fine
    # linearization's (measured: 1.4e-5 apart at most, of components up to 8e-3).
    e = sfc.Grasp(scenario).quality(exact=True, tolerance=1e-4, gradient=True)
    fine = sfc.Grasp(scenario).quality(j=128, k=12, gradient=True)
    assert np.allclose(e["grad_position"], fine["grad_position"], rtol=0.05, atol=1e-3 * np.abs(fine["grad_position"]).max())


def test_the_flask_q1_is_tied_and_says_so(flask_small):
    q = sfc.Grasp(flask_small).quality(j=10, k=1, gradient=True)
    assert q["subgradient"] and q["grad_normal"].shape == (len(flask_small["contacts"]), 3)
