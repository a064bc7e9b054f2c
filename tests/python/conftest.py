"""Fixtures of the Python tests: the command-line program they compare with
(CVARL_BINARY, default build/bin/cvarl of the source tree) and its data."""
import os
import subprocess

import pytest

import cvarl


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CVARL_BINARY", os.path.join(cvarl.SOURCE_DIR, "build", "bin", "cvarl"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"no cvarl program at {path}: build it (scripts/build.sh) or set CVARL_BINARY")

    def run(*args, check=True):
        r = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"cvarl {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}")
        return r
    return run


@pytest.fixture(scope="session")
def sim_csv(cli, tmp_path_factory):
    """8 episodes of `cvarl simulate --seed 3` (random actions, every camera feature)."""
    path = tmp_path_factory.mktemp("sim") / "sim3.csv"
    cli("simulate", "--seed", 3, "--episodes", 8, "--out", path)
    return path
