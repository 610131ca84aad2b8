"""Grasp synthesis with the gradient of s: move five soft fingers on a sphere so that the task
wrenches need the least normal force.

Each finger sits at spherical angles (theta, phi) on a sphere of radius R, pressing along the
inward normal. The objective is a smooth maximum (the p-norm, p = 8) of the exact least s over a
few task wrenches: the worst task, made differentiable. `Grasp.solve(..., gradient=True)` gives
ds/dposition and ds/dnormal of every wrench at the cost of the solve; the chain rule through
r(theta, phi) and n = -r / R gives the objective's gradient in the angles. The same optimization
runs again with central finite differences (scipy's `jac="3-point"`), and both are timed.

    python crates/python/examples/synthesis.py [--iterations N]
"""

import argparse
import time

import numpy as np
from scipy.optimize import minimize

import sfc

R = 40.0  # mm
P = 8.0  # the smooth maximum's exponent
MODEL = {"model": "soft-elliptic", "mu": 0.5, "mu_s": 2.0}
# Hold a 5 N object against gravity along -z, with a torque about each axis, and push it sideways.
TASKS = np.array(
    [
        [0.0, 0.0, -5.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, -5.0, 40.0, 0.0, 0.0],
        [0.0, 0.0, -5.0, 0.0, 40.0, 0.0],
        [0.0, 0.0, -5.0, 0.0, 0.0, 40.0],
        [2.0, -2.0, -5.0, 0.0, 0.0, 0.0],
    ]
)
# Where the fingers start (theta, phi per finger): crowded on one side, far from the best grasp.
START = np.array([1.2, 0.0, 1.4, 1.3, 1.6, 2.6, 1.9, 3.9, 1.5, 5.2])


def frame(x):
    """The fingers' positions and inward normals, and their derivatives in (theta, phi)."""
    theta, phi = x[0::2], x[1::2]
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    r = R * np.stack([st * cp, st * sp, ct], axis=1)
    dr_dtheta = R * np.stack([ct * cp, ct * sp, -st], axis=1)
    dr_dphi = R * np.stack([-st * sp, st * cp, np.zeros_like(st)], axis=1)
    return r, -r / R, dr_dtheta, dr_dphi


def grasp(x):
    r, n, _, _ = frame(x)
    return sfc.Grasp([dict(position=list(p), normal=list(q), **MODEL) for p, q in zip(r, n)])


def objective(x, gradient):
    """The p-norm of s over the tasks, and with `gradient` its derivative in the angles."""
    solution = grasp(x).solve(TASKS, method="socp", gradient=gradient)
    s = solution.s
    if not np.all(np.isfinite(s)):
        # A task the grasp cannot hold: a large value, pushing the search back.
        return (1e6, np.zeros_like(x)) if gradient else 1e6
    value = np.sum(s**P) ** (1.0 / P)
    if not gradient:
        return value
    weight = (s / value) ** (P - 1.0)  # d value / d s_k
    _, _, dr_dtheta, dr_dphi = frame(x)
    # ds/dx through the position and the normal n = -r / R of each finger.
    g_r = solution.grad_position - solution.grad_normal / R  # (tasks, fingers, 3)
    d_theta = np.einsum("k,kif,if->i", weight, g_r, dr_dtheta)
    d_phi = np.einsum("k,kif,if->i", weight, g_r, dr_dphi)
    return value, np.stack([d_theta, d_phi], axis=1).reshape(-1)


def run(jac, iterations):
    fun = (lambda x: objective(x, True)) if jac is True else (lambda x: objective(x, False))
    iterates = []
    t0 = time.perf_counter()
    result = minimize(
        fun,
        START,
        jac=jac,
        method="L-BFGS-B",
        bounds=[(0.05, np.pi - 0.05), (-2 * np.pi, 4 * np.pi)] * (len(START) // 2),
        callback=lambda xk: iterates.append(np.copy(xk)),
        options={"maxiter": iterations},
    )
    elapsed = time.perf_counter() - t0
    # The trace is evaluated after the clock stops: printing it is no part of the optimization.
    trace = [objective(x, False) for x in iterates]
    return result, trace, elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=60)
    args = parser.parse_args()
    print(f"start: worst-task objective {objective(START, False):.4f} N")
    analytic, trace, t_analytic = run(True, args.iterations)
    for i, v in enumerate(trace):
        print(f"  iteration {i + 1:3d}: {v:.6f} N")
    numeric, trace_fd, t_numeric = run("3-point", args.iterations)
    print(f"analytic gradient:     {analytic.fun:.6f} N after {analytic.nit} iterations, {analytic.nfev} solves, {t_analytic:.3f} s")
    print(f"finite differences:    {numeric.fun:.6f} N after {numeric.nit} iterations, {numeric.nfev} objective calls, {t_numeric:.3f} s")
    print(f"speedup: {t_numeric / t_analytic:.1f}x")


if __name__ == "__main__":
    main()
