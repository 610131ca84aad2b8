"""Q1 against the peer, in one run: scipy's ConvexHull (qhull, what Dex-Net and the other grasp
libraries call) on the flask's primitive wrenches, moments over the same length, against the
criterion bench `quality-flask` of the same session; and `sfc batch quality` on 20 000 grasps on
one thread and on two.

    cargo bench -p sfc-benches --bench quality        # first: criterion's medians
    cargo build --release --bin sfc
    python3 benches/scripts/quality_speed.py [--sfc PATH] [--runs 15]

Needs numpy and scipy (a venv: python3 -m venv v && v/bin/pip install numpy scipy). Prints one
line per flask cell: qhull's median time per grasp, sfc's (criterion's median), the ratio, and
the two Q1; then the batch's wall times and their ratio.
"""

import argparse
import json
import os
import random
import statistics
import subprocess
import tempfile
import time

import numpy as np
from scipy.spatial import ConvexHull

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


def run(sfc, *args, stdin=None):
    p = subprocess.run([sfc, *map(str, args)], input=stdin, capture_output=True, text=True, check=True)
    return p.stdout


def criterion_median_ns(group, bench):
    path = os.path.join(TARGET, "criterion", group, *bench.split("/"), "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"]


def qhull(points, runs):
    """Median wall time (ns) of ConvexHull on `points` plus the origin, and the Q1 it gives; or
    the error qhull stops with."""
    pts = np.vstack([points, np.zeros(6)])
    times, q1 = [], None
    for _ in range(runs):
        t = time.perf_counter_ns()
        try:
            hull = ConvexHull(pts)
        except Exception as e:  # qhull's own errors: "topology error, wide merge", ...
            return None, str(e).splitlines()[0]
        times.append(time.perf_counter_ns() - t)
        q1 = max(0.0, float(np.min(-hull.equations[:, -1])))
    return statistics.median(times), q1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sfc", default=os.path.join(TARGET, "release", "sfc"))
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--grasps", type=int, default=20000)
    a = ap.parse_args()
    flask = run(a.sfc, "scenario", "flask", "--points", 1)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "flask.json")
        with open(path, "w") as f:
            f.write(flask)
        for j in (10, 32, 64):
            q = json.loads(run(a.sfc, "quality", path, "--j", j, "--k", 1))
            w = np.array(json.loads(run(a.sfc, "inspect", path, "--j", j, "--k", 1))["W"], dtype=float)
            w[:, 3:] /= q["length"]
            peer, peer_q1 = qhull(w, a.runs)
            mine = criterion_median_ns("quality-flask", f"linearized/J{j}-K1")
            if peer is None:
                print(f"flask J = {j}, K = 1 ({len(w)} points): qhull fails ({peer_q1}); sfc {mine / 1e3:.1f} us, q1 {q['q1']:.12f}")
            else:
                print(
                    f"flask J = {j}, K = 1 ({len(w)} points): qhull {peer / 1e3:.1f} us, sfc {mine / 1e3:.1f} us "
                    f"({peer / mine:.0f}x); q1 qhull {peer_q1:.12f}, sfc {q['q1']:.12f}"
                )
        for model in ("soft-linear", "soft-elliptic"):
            mine = criterion_median_ns("quality-flask", f"exact-1e-3/{model}")
            print(f"flask {model}, exact cones to 1e-3: sfc {mine / 1e3:.1f} us")
        # A grasp database: the flask's fingers with friction varied per line.
        rng = random.Random(7)
        base = json.loads(flask)
        lines = []
        for _ in range(a.grasps):
            g = json.loads(json.dumps(base))
            for c in g["contacts"]:
                c["mu"] = round(rng.uniform(0.1, 0.6), 6)
                c["mu_s"] = round(rng.uniform(0.1, 2.0), 6)
            lines.append(json.dumps(g))
        db = os.path.join(d, "grasps.jsonl")
        with open(db, "w") as f:
            f.write("\n".join(lines) + "\n")
        walls = {}
        for threads in (1, 2):
            t = time.perf_counter()
            subprocess.run(
                [a.sfc, "batch", "quality", db, "--j", "10", "--k", "1", "--threads", str(threads)],
                stdout=subprocess.DEVNULL,
                check=True,
            )
            walls[threads] = time.perf_counter() - t
        print(
            f"sfc batch quality, {a.grasps} grasps (J = 10, K = 1): 1 thread {walls[1]:.2f} s, "
            f"2 threads {walls[2]:.2f} s ({walls[1] / walls[2]:.2f}x)"
        )


if __name__ == "__main__":
    main()
