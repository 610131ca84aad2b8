"""Shared fixtures: the `sfc` binary (for comparing with the command line) and scenario files."""

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import sfc


def _sfc_binary():
    """The command line to compare with: $SFC_BIN, else `sfc` on PATH, else the release build in
    $CARGO_TARGET_DIR (or the repository's target/)."""
    if os.environ.get("SFC_BIN"):
        return os.environ["SFC_BIN"]
    on_path = shutil.which("sfc")
    if on_path:
        return on_path
    repo = pathlib.Path(__file__).resolve().parents[3]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", repo / "target"))
    for profile in ("release", "debug"):
        candidate = target / profile / "sfc"
        if candidate.exists():
            return str(candidate)
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs `sfc ARGS...` and returns (exit status, stdout parsed as JSON or None, stderr)."""
    binary = _sfc_binary()
    if binary is None:
        pytest.skip("no `sfc` binary: build it (cargo build --release --bin sfc) or set SFC_BIN")

    def run(*args, stdin=None):
        p = subprocess.run([binary, *map(str, args)], input=stdin, capture_output=True, text=True)
        out = json.loads(p.stdout) if p.stdout.strip() else None
        return p.returncode, out, p.stderr

    return run


@pytest.fixture
def write_scenario(tmp_path):
    """Writes a scenario dict to a file and returns its path."""
    count = [0]

    def write(scenario):
        count[0] += 1
        path = tmp_path / f"scenario-{count[0]}.json"
        path.write_text(json.dumps(scenario))
        return path

    return write


@pytest.fixture(scope="session")
def flask_small():
    return sfc.flask(points=31)


def wrenches_of(scenario):
    return np.array(scenario["wrenches"], dtype=float).reshape(-1, 6)
