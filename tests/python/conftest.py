"""Fixtures of the Python tests: the command-line program they compare with
(CVARL_BINARY, default build/bin/cvarl of the source tree) and its data."""
import os
import subprocess

import pytest

import cvarl


@pytest.fixture(scope="module")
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


@pytest.fixture(scope="module")
def sim_csv(cli, tmp_path_factory):
    """8 episodes of `cvarl simulate --seed 3` (random actions, every camera feature)."""
    path = tmp_path_factory.mktemp("sim") / "sim3.csv"
    cli("simulate", "--seed", 3, "--episodes", 8, "--out", path)
    return path


def tiny_config(path, real=False, keys=None):
    """configs/paper.toml with the protocol's budgets cut to a few trials (its
    [sysid], [schedule], [evaluation] and [baselines] tables replaced). real:
    a few real-world trials of 150 steps, no baselines. keys: {table: {key:
    TOML value}} set in paper.toml's other tables ("world", "learn", "real")."""
    import re
    keys = dict(keys or {})
    if real:
        keys.setdefault("world", {})["step_limit"] = "150"
    out, skip, table = [], False, None
    with open(os.path.join(cvarl.SOURCE_DIR, "configs", "paper.toml")) as f:
        for line in f:
            m = re.match(r"^\[([a-z_.]+)\]", line)
            if m:
                table = m.group(1)
                skip = table in ("sysid", "schedule", "evaluation", "baselines")
                if not skip:
                    out.append(line)
                    out.extend(f"{k} = {v}\n" for k, v in keys.get(table, {}).items())
                continue
            key = re.match(r"^([a-z_]+) *=", line)
            if not skip and not (key and key.group(1) in keys.get(table, {})):
                out.append(line)
    out.append("\n[sysid]\nestimate_trials = 6\nmax_lag = 3\nmax_order = 4\n"
               "\n[schedule]\npasser_trials = 40\nshooter_trials = 40\ncurve_window = 10\n"
               "restarts = 1\npasser_again_trials = 0\n")
    if real:
        out.append("relearn_trials = 2\n"
                   "\n[evaluation]\nsim_trials = 10\nreal_before_trials = 4\n"
                   "real_after_trials = 3\n"
                   "\n[baselines]\nmethods = []\n")
    else:
        out.append("\n[evaluation]\nsim_trials = 20\n"
                   "\n[baselines]\nmethods = [\"raw\", \"true_state\", \"random\"]\n")
    with open(path, "w") as f:
        f.write("".join(out))
    return path


@pytest.fixture(scope="module")
def tiny_run(cli, tmp_path_factory):
    """A finished `cvarl run --world sim` of the tiny config, seed 2."""
    root = tmp_path_factory.mktemp("run")
    config = tiny_config(root / "tiny.toml")
    cli("run", "--config", config, "--seed", 2, "--out", root / "run", "--world", "sim",
        "--threads", 1)
    return root / "run"


@pytest.fixture(scope="module")
def tiny_real_run(cli, tmp_path_factory):
    """A finished `cvarl run --world both` of the tiny real config, seed 3."""
    return real_run(cli, tmp_path_factory.mktemp("real_run"))


@pytest.fixture(scope="module")
def tiny_mode_run(cli, tmp_path_factory):
    """tiny_real_run with [learn] transfer = "mode" (the re-identified models
    make the real robots' state) in the real world's kinematic physics and
    analytic camera (a cheap real phase)."""
    return real_run(cli, tmp_path_factory.mktemp("mode_run"),
                    {"learn": {"transfer": '"mode"'},
                     "real": {"physics": '"kinematic"', "camera": '"analytic"'}})


def real_run(cli, root, keys=None):
    config = tiny_config(root / "tiny_real.toml", real=True, keys=keys)
    cli("run", "--config", config, "--seed", 3, "--out", root / "run", "--world", "both",
        "--threads", 1, "--no-report")
    return root / "run"
