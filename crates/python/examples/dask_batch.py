"""A grasp database through sfc on a dask cluster.

The database is a JSON Lines file: one scenario object per line (`contacts`, `wrenches`, as the
scenario file holds them). The file is cut into shards of lines; each shard is one dask task that
parses its grasps and solves them all with `sfc.solve_many` (in parallel over the worker's cores,
the GIL released). The answer is one summary per grasp, in the file's order, as JSON Lines on
stdout: `line`, `name`, `points`, `optimal`, `infeasible`, `s_sum`, `time_ns` (the solver's own
clock), or `line` and `error` for a line that is not a valid scenario (the other lines are still
answered).

    python dask_batch.py grasps.jsonl --method polar --j 10 --k 1             # a local cluster
    python dask_batch.py grasps.jsonl --scheduler tcp://10.0.0.5:8786          # an existing one

dask does the distribution (scheduling, retries, moving the shards); sfc does the solving.
"""

import argparse
import itertools
import json
import sys

import numpy as np


def solve_shard(lines, method="polar", j=10, k=2, backend=None):
    """Solves one shard: `lines` is a list of (line number, text). Runs on a worker."""
    import sfc

    grasps, wrenches, numbers, out = [], [], [], {}
    for number, text in lines:
        try:
            scenario = json.loads(text)
            if not isinstance(scenario, dict):
                raise ValueError("expected a scenario object")
            grasp = sfc.Grasp(scenario)
            w = np.array(scenario.get("wrenches", []), dtype=float).reshape(-1, 6)
        except ValueError as e:  # json.JSONDecodeError is a ValueError too
            out[number] = {"line": number, "error": str(e)}
            continue
        grasps.append(grasp)
        wrenches.append(w)
        numbers.append((number, scenario.get("name", "")))
    try:
        solutions = sfc.solve_many(grasps, wrenches, method=method, j=j, k=k, backend=backend)
    except (ValueError, RuntimeError) as e:
        # A method that fails on one grasp: answer the shard one grasp at a time.
        solutions = []
        for g, w, (number, _) in zip(grasps, wrenches, numbers):
            try:
                solutions.append(g.solve(w, method=method, j=j, k=k, backend=backend))
            except (ValueError, RuntimeError) as e:
                solutions.append(e)
    for (number, name), sol in zip(numbers, solutions):
        if isinstance(sol, Exception):
            out[number] = {"line": number, "error": str(sol)}
            continue
        optimal = sol.status.count("optimal")
        out[number] = {
            "line": number,
            "name": name,
            "points": len(sol),
            "optimal": optimal,
            "infeasible": len(sol) - optimal,
            "s_sum": float(np.nansum(sol.s)),
            "time_ns": float(sol.time_ns.sum()),
        }
    return [out[n] for n, _ in lines]


def shards(path, size):
    """The file's non-empty lines, numbered from 1, in shards of `size`."""
    with open(path) as f:
        numbered = ((i, line) for i, line in enumerate(f, start=1) if line.strip())
        while True:
            shard = list(itertools.islice(numbered, size))
            if not shard:
                return
            yield shard


def run(path, client, shard_size=256, **solve):
    """Every grasp of the JSON Lines file at `path`, solved on the dask `client`; one summary per
    line, in order."""
    futures = [client.submit(solve_shard, shard, **solve, pure=False) for shard in shards(path, shard_size)]
    results = []
    for f in futures:  # in order: the file's order
        results.extend(f.result())
    return results


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("file", help="JSON Lines: one scenario object per line")
    p.add_argument("--scheduler", help="address of a running dask scheduler (default: a local cluster)")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster")
    p.add_argument("--shard", type=int, default=256, help="grasps per task")
    p.add_argument("--method", default="polar")
    p.add_argument("--backend")
    p.add_argument("--j", type=int, default=10)
    p.add_argument("--k", type=int, default=2)
    a = p.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1))
    with client:
        for row in run(a.file, client, a.shard, method=a.method, j=a.j, k=a.k, backend=a.backend):
            sys.stdout.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()
