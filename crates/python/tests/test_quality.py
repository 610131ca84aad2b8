"""Q1 against the peer every grasp library calls: scipy's ConvexHull (qhull) on the same primitive
wrenches, moments over the same length, and the minimum of its facets' offsets; on grasps where
qhull fails, sfc answers, and its answer is checked on its own terms."""

import json
import pathlib

import numpy as np
import pytest

import sfc

spatial = pytest.importorskip("scipy.spatial")

MODELS = ("frictionless", "point", "soft-linear", "soft-elliptic")


def _contact(rng, model):
    normal = rng.normal(size=3)
    normal /= np.linalg.norm(normal)
    radius = rng.uniform(20.0, 60.0)
    c = {"position": list(-radius * normal), "normal": list(normal), "model": model}
    if model != "frictionless":
        c["mu"] = float(rng.uniform(0.15, 1.0))
    if model.startswith("soft"):
        c["mu_s"] = float(rng.uniform(0.1, 5.0))
    return c


def seeded_grasps(count, seed=2005):
    """`count` seeded grasps of mixed models: 2 to 6 contacts on a sphere, each model drawn apart,
    linearized with J = 3..8 and K = 1..2."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        m = int(rng.integers(2, 7))
        contacts = [_contact(rng, MODELS[int(rng.integers(0, 4))]) for _ in range(m)]
        out.append((contacts, int(rng.integers(3, 9)), int(rng.integers(1, 3))))
    return out


def qhull_q1(points):
    """Q1 by qhull, as Dex-Net and the other grasp libraries compute it: the hull of the points and
    the origin, the least of the facets' offsets (0 where the origin is on the boundary). `None`
    where qhull fails (a flat point set, or its own topology errors)."""
    try:
        hull = spatial.ConvexHull(np.vstack([points, np.zeros(6)]))
    except Exception:
        return None
    return max(0.0, float(np.min(-hull.equations[:, -1])))


def scaled_w(grasp, j, k, length):
    w = np.array(grasp.inspect(j=j, k=k)["W"], dtype=float)
    w[:, 3:] /= length
    return w


def test_linearized_q1_equals_qhull_on_a_thousand_grasps():
    compared = closed = failed = 0
    for contacts, j, k in seeded_grasps(1200):
        g = sfc.Grasp(contacts)
        q = g.quality(j=j, k=k)
        expected = qhull_q1(scaled_w(g, j, k, q["length"]))
        if expected is None:
            failed += 1
            continue
        compared += 1
        closed += q["force_closure"]
        assert abs(q["q1"] - expected) <= 1e-9 * expected + 1e-13, (contacts, j, k, q["q1"], expected)
        assert q["force_closure"] == (expected > 1e-12), (contacts, j, k)
    assert compared >= 1000, (compared, failed)
    assert closed >= 200, closed


def test_where_qhull_fails_sfc_answers_and_its_vertex_is_in_the_polar_set():
    flask = sfc.flask(points=1)
    g = sfc.Grasp(flask)
    fine = g.quality(j=64, k=1)
    w = np.array(g.inspect(j=64, k=1)["W"], dtype=float)
    scaled = w.copy()
    scaled[:, 3:] /= fine["length"]
    # qhull's answer, if it has one on this machine: it stops on the flask at J = 64 ("topology
    # error, wide merge") where sfc does not.
    peer = qhull_q1(scaled)
    if peer is not None:
        assert abs(peer - fine["q1"]) <= 1e-9 * peer
    # The vertex is a point of the polar set: every primitive wrench's load at most 1, and the
    # nearest ones at 1 (it is a vertex).
    loads = w @ np.array(fine["vertex"])
    assert loads.max() <= 1.0 + 1e-9 and loads.max() >= 1.0 - 1e-9
    u = np.array(fine["vertex"])
    assert abs(1.0 / np.linalg.norm(np.concatenate([u[:3], fine["length"] * u[3:]])) - fine["q1"]) <= 1e-12
    # Consistent with the nested linearizations (J = 64 holds J = 32's and J = 16's edges) and
    # with the exact cones' bracket, which it cannot pass.
    coarse = [g.quality(j=j, k=1)["q1"] for j in (16, 32)]
    exact = g.quality(exact=True, tolerance=1e-4)
    assert coarse[0] <= coarse[1] * (1 + 1e-12) <= fine["q1"] * (1 + 1e-12)
    assert fine["q1"] <= exact["q1_upper"] * (1 + 1e-12)
    # The worst wrench costs 1 / q1 by the polar method itself.
    sol = g.solve(np.array([fine["worst_wrench"]]), j=64, k=1)
    assert abs(sol.s[0] * fine["q1"] - 1.0) < 1e-8


def test_quality_many_equals_one_grasp_at_a_time_and_bad_arguments_are_refused():
    grasps = [c for c, _, _ in seeded_grasps(30, seed=7)]
    many = sfc.quality_many(grasps, j=6, k=1, threads=2)
    for contacts, q in zip(grasps, many):
        alone = sfc.Grasp(contacts).quality(j=6, k=1)
        for key in ("q1", "force_closure", "mu_scale", "mu_s_scale", "worst_wrench"):
            assert q[key] == alone[key]
    with pytest.raises(ValueError, match="--tolerance"):
        sfc.Grasp(grasps[0]).quality(exact=True, tolerance=0)
    with pytest.raises(ValueError, match="--length"):
        sfc.Grasp(grasps[0]).quality(length=-1)
    with pytest.raises(ValueError, match="--j"):
        sfc.quality_many(grasps, j=2)


def test_quality_equals_the_cli(cli, write_scenario):
    flask = sfc.flask(points=1, model="soft-elliptic")
    code, out, err = cli("quality", write_scenario(flask), "--j", 8, "--k", 2)
    assert code == 0, err
    mine = sfc.Grasp(flask).quality(j=8, k=2)
    for key in ("q1", "length", "worst_wrench", "force_closure", "mu_scale", "mu_s_scale", "vertex"):
        assert out[key] == mine[key], key
