"""The package's cost against the solver's own clock, and solve_many's parallel speed-up.

    python crates/python/benches/bench.py [--runs 7]

Prints, medians over the runs:
- `Grasp(flask).solve(W)` on 20 000 flask points (polar, J = 10, K = 1): wall time of the call
  against the sum of its own `time_ns`, and their ratio (the package's overhead per point);
- `sfc.solve_many` over 1000 random grasps of the agreement suite on 2 threads against a Python
  loop of `Grasp.solve` over the same grasps, and the speed-up.
Each run builds fresh Grasp objects (outside the clock), so both sides pay for building the method.
"""

import argparse
import statistics
import time

import numpy as np

import sfc


def median_of(runs, f):
    return statistics.median(f() for _ in range(runs))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=7)
    p.add_argument("--points", type=int, default=20000)
    p.add_argument("--grasps", type=int, default=1000)
    a = p.parse_args()

    flask = sfc.flask(points=a.points)
    w = np.array(flask["wrenches"])
    walls, own = [], []
    for _ in range(a.runs):
        g = sfc.Grasp(flask)
        g.solve(w[:1], j=10, k=1)  # the method object, built once per grasp
        start = time.perf_counter()
        sol = g.solve(w, j=10, k=1)
        walls.append(time.perf_counter() - start)
        own.append(sol.time_ns.sum() / 1e9)
    wall, inner = statistics.median(walls), statistics.median(own)
    print(f"flask {a.points} points, polar J=10 K=1: call {wall * 1e3:.2f} ms, own time_ns sum {inner * 1e3:.2f} ms, "
          f"ratio {wall / inner:.2f} (per point {wall / a.points * 1e9:.0f} ns against {inner / a.points * 1e9:.0f} ns)")

    cases = [c["scenario"] for c in sfc.suite(random=a.grasps) if c["label"].startswith("seed")]
    wrenches = [np.array(c["wrenches"], dtype=float).reshape(-1, 6) for c in cases]

    def loop():
        grasps = [sfc.Grasp(c) for c in cases]
        start = time.perf_counter()
        for g, x in zip(grasps, wrenches):
            g.solve(x, method="polar", j=10, k=2)
        return time.perf_counter() - start

    def many(threads):
        def run():
            grasps = [sfc.Grasp(c) for c in cases]
            start = time.perf_counter()
            sfc.solve_many(grasps, wrenches, method="polar", j=10, k=2, threads=threads)
            return time.perf_counter() - start
        return run

    t_loop = median_of(a.runs, loop)
    t_one = median_of(a.runs, many(1))
    t_two = median_of(a.runs, many(2))
    points = sum(len(x) for x in wrenches)
    print(f"{len(cases)} random grasps ({points} wrenches), polar J=10 K=2: loop of Grasp.solve {t_loop * 1e3:.1f} ms, "
          f"solve_many 1 thread {t_one * 1e3:.1f} ms, 2 threads {t_two * 1e3:.1f} ms; "
          f"speed-up over the loop {t_loop / t_two:.2f}x, 2 threads over 1 {t_one / t_two:.2f}x")


if __name__ == "__main__":
    main()
