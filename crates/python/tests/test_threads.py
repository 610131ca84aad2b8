"""The GIL is released while Rust works, and solve_many equals one-by-one solves."""

import threading
import time

import numpy as np

import sfc
from conftest import wrenches_of


def test_python_runs_while_a_solve_is_in_rust():
    f = sfc.flask(points=2001)
    g = sfc.Grasp(f)
    # A long call: the SOCP on many copies of the trajectory (about a tenth of a second or more).
    w = np.tile(wrenches_of(f), (20, 1))
    g.solve(w[:10], method="socp")  # build the method object before the measured call
    span = {}

    def solve():
        span["start"] = time.perf_counter()
        span["solution"] = g.solve(w, method="socp")
        span["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=solve)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    start, end = span["start"], span["end"]
    inner = (start + 0.2 * (end - start), end - 0.2 * (end - start))
    during = sum(inner[0] < x < inner[1] for x in ticks)
    # With the GIL held for the whole call, this thread could not tick inside it at all.
    assert end - start > 0.02, "the call is too short to tell"
    assert during > 100, f"{during} ticks of the main thread during the middle of a {end - start:.3f} s solve"
    assert span["solution"].status.count("optimal") == len(w)


def test_two_threads_on_one_grasp_get_the_one_thread_answers():
    f = sfc.flask(points=3001, model="soft-elliptic")
    w = wrenches_of(f)
    alone = sfc.Grasp(f).solve(w, method="polar", j=8, k=2)
    g = sfc.Grasp(f)
    out = [None, None]

    def solve(i):
        out[i] = g.solve(w, method="polar", j=8, k=2)

    threads = [threading.Thread(target=solve, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for sol in out:
        np.testing.assert_allclose(sol.s, alone.s, rtol=1e-9)
        np.testing.assert_allclose(sol.forces, alone.forces, rtol=1e-9, atol=1e-9 * alone.s.max())


def test_solve_many_equals_one_by_one():
    cases = [c for c in sfc.suite(random=60) if c["label"].startswith("seed")]
    grasps = [c["scenario"] for c in cases]
    wrenches = [wrenches_of(c["scenario"]) for c in cases]
    for method, j, k in (("polar", 7, 2), ("socp", 10, 2)):
        many = sfc.solve_many(grasps, wrenches, method=method, j=j, k=k, threads=2)
        assert len(many) == len(grasps)
        for g, w, m in zip(grasps, wrenches, many):
            one = sfc.Grasp(g).solve(w, method=method, j=j, k=k)
            assert m.status == one.status
            np.testing.assert_array_equal(m.s, one.s)
            np.testing.assert_array_equal(m.forces, one.forces)
