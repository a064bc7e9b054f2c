#!/usr/bin/env bash
# Runs the simulation protocol for seeds 1..N (default 3) and prints each
# method's mean and spread over the seeds: the comparison of the baselines.
#   bash scripts/seeds.sh [N] [config] [extra cvarl run flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-3}
config=${2:-configs/paper.toml}
shift $(( $# > 2 ? 2 : $# ))
for s in $(seq 1 "$n"); do
  build/bin/cvarl -q run --config "$config" --seed "$s" --out "runs/seeds/s$s" --world sim --no-report "$@"
done
/usr/bin/python3 - "$n" <<'PY'
import json, statistics, sys
n = int(sys.argv[1])
runs = [json.load(open(f"runs/seeds/s{s}/results.json")) for s in range(1, n + 1)]
print(f"{'method':<12} {'shoot %':>14} {'pass %':>14} {'clean pass %':>14} {'collisions %':>14} {'steps':>8}")
for m in runs[0]["comparison"]:
    rows = [r["comparison"][m] for r in runs]
    def stat(k):
        v = [100.0 * x[k] / x["trials"] for x in rows]
        return f"{statistics.mean(v):6.1f} +- {statistics.pstdev(v):4.1f}"
    steps = statistics.mean(x["avg_steps"] for x in rows)
    print(f"{m:<12} {stat('shoot_success'):>14} {stat('pass_success'):>14} {stat('clean_pass'):>14} {stat('collisions'):>14} {steps:8.0f}")
PY
