"""Environment steps per second of one core: `cvarl bench world` (C++, the
random policy), SoccerEnv (the dict API, one world), the module's Env under
it, and VectorSoccerEnv (N worlds per call), all in this run (docs/python.md).

    build/venv/bin/python bench/python/bench_env.py [--steps N]

Rates are CPU-time rates (steps per CPU second of this process), so a
machine shared with other work measures the single-core speed.
"""
import argparse
import os
import platform
import re
import subprocess
import time

import numpy as np

import cvarl
from cvarl.env import SoccerEnv, VectorSoccerEnv


def cpp_rate(binary, steps):
    out = subprocess.run([binary, "bench", "world", "--steps", str(steps)], check=True,
                         capture_output=True, text=True).stdout
    return float(re.search(r"([0-9.]+) steps/s per core", out).group(1))


def timed(fn, steps):
    t0 = time.process_time()
    fn(steps)
    return steps / (time.process_time() - t0)


def single_dict(steps):
    env = SoccerEnv()
    rng = np.random.default_rng(1)
    pool = [dict(zip(env.possible_agents, map(int, a))) for a in rng.integers(0, 7, (256, 2))]
    env.reset(seed=1)
    for i in range(steps):
        env.step(pool[i & 255])
        if not env.agents:
            env.reset()


def single_module(steps):
    env = SoccerEnv()._cpp
    pool = np.random.default_rng(1).integers(0, 7, (256, 2))
    env.reset(1)
    seed = 1
    for i in range(steps):
        r = env.step(pool[i & 255])
        if r[2] or r[3]:
            seed += 1
            env.reset(seed)


def vector(n):
    def run(steps):
        env = VectorSoccerEnv(n, seed=1)
        env.reset()
        pool = np.random.default_rng(1).integers(0, 7, (64, n, 2))
        for i in range(max(1, steps // n)):
            env.step(pool[i & 63])
    return run


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--steps", type=int, default=400000, help="world steps per measurement")
    p.add_argument("--cvarl", default=os.environ.get(
        "CVARL_BINARY", os.path.join(cvarl.SOURCE_DIR, "build", "bin", "cvarl")))
    a = p.parse_args()
    base = cpp_rate(a.cvarl, a.steps)
    rows = [("cvarl bench world (C++)", base)]
    rows.append(("SoccerEnv.step (dicts)", timed(single_dict, a.steps // 4)))
    rows.append(("_cvarl.Env.step (arrays)", timed(single_module, a.steps // 2)))
    for n in (1, 16, 64, 256):
        rows.append((f"VectorSoccerEnv({n})", timed(vector(n), a.steps)))
    print(f"# {platform.node()}: {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores; {a.steps} steps; CPU-time rates")
    print(f"{'what':<28} {'steps/s':>12} {'of C++':>8} {'us/step':>9}")
    for name, rate in rows:
        print(f"{name:<28} {rate:>12.0f} {rate / base:>8.2f} {1e6 / rate:>9.2f}")
    over = 1e6 / rows[1][1] - 1e6 / base
    print(f"single-env overhead of the dict API over the C++ step: {over:.2f} us/step; "
          f"of the module's Env: {1e6 / rows[2][1] - 1e6 / base:.2f} us/step")


if __name__ == "__main__":
    main()
