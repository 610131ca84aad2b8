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
