"""The sfc command line against the solver's own clock: whole-process cost per point, and
`sfc batch` on one thread against two.

    cargo build --release --bin sfc
    python3 benches/scripts/cli_speed.py [--sfc PATH] [--runs 9]

Prints medians over the runs (stdout to /dev/null, so the figures are sfc's, not a pipe's):
- flask files of 1, 20 000 and 200 000 points (`sfc scenario flask`), polar J = 10, K = 1:
  `--summary`, `--format json`, `jsonl` and `csv`, each as (whole process - one-point file's
  whole process) / (the solves' own time), per point; and the peak memory of the 200 000-point
  `jsonl` run (/usr/bin/time's maximum resident set, when /usr/bin/time is there);
- a grasp database of 20 000 lines (the flask's fingers with friction varied per line, five
  wrenches each): `sfc batch solve --summary` and `sfc batch closure` on 1 and 2 threads.
"""

import argparse
import json
import os
import random
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def default_sfc():
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    return os.path.join(target, "release", "sfc")


def wall(cmd, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sfc", default=default_sfc())
    p.add_argument("--runs", type=int, default=9)
    a = p.parse_args()
    sfc = a.sfc
    d = tempfile.mkdtemp()
    try:
        files = {}
        for n in (1, 20000, 200000):
            path = os.path.join(d, f"flask-{n}.json")
            with open(path, "w") as f:
                subprocess.run([sfc, "scenario", "flask", "--points", str(n)], stdout=f, check=True)
            files[n] = path
        solve = ["solve", "--method", "polar", "--j", "10", "--k", "1"]

        def cmd(n, *extra):
            return [sfc, solve[0], files[n], *solve[1:], *extra]

        for n in (20000, 200000):
            runs = a.runs if n == 20000 else max(3, a.runs // 3)
            one = wall(cmd(1, "--summary"), a.runs)
            out = subprocess.run(cmd(n, "--summary"), capture_output=True, check=True, text=True)
            own = json.loads(out.stdout)["time_total_ns"] / 1e9
            print(f"{n} points: the solves' own time {own * 1e3:.1f} ms ({own / n * 1e9:.0f} ns per point); one-point file {one * 1e3:.1f} ms")
            for name, extra in (("--summary", ["--summary"]), ("json", []), ("jsonl", ["--format", "jsonl"]), ("csv", ["--format", "csv"])):
                t = wall(cmd(n, *extra), runs)
                print(f"  {name:9} whole process {t * 1e3:7.1f} ms, per point {(t - one) / n * 1e9:5.0f} ns = {(t - one) / own:.2f}x the solves' own time")
        gnu_time = shutil.which("time") if os.path.exists("/usr/bin/time") else None
        if gnu_time:
            r = subprocess.run(["/usr/bin/time", "-f", "%M", *cmd(200000, "--format", "jsonl")], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=True)
            print(f"200000 points --format jsonl: peak resident memory {int(r.stderr.strip().splitlines()[-1]) / 1024:.0f} MB")

        # A grasp database: the flask's fingers, friction varied per line.
        base = json.loads(open(files[20000]).read())
        rng = random.Random(2005)
        db = os.path.join(d, "grasps.jsonl")
        with open(db, "w") as f:
            for i in range(20000):
                mu, mu_s = rng.uniform(0.15, 0.6), rng.uniform(0.2, 1.0)
                contacts = [{**c, "mu": mu, "mu_s": mu_s} for c in base["contacts"]]
                k = rng.randrange(0, 19995)
                f.write(json.dumps({"name": f"grasp {i}", "contacts": contacts, "wrenches": base["wrenches"][k:k + 5]}) + "\n")
        for job in (["batch", "solve", db, "--method", "polar", "--summary"], ["batch", "closure", db]):
            one, two = (wall([sfc, *job, "--threads", t], max(3, a.runs // 3)) for t in ("1", "2"))
            print(f"{' '.join(job[:2])} on 20000 grasps: 1 thread {one:.2f} s, 2 threads {two:.2f} s, {one / two:.2f}x")
    finally:
        shutil.rmtree(d)


if __name__ == "__main__":
    main()
