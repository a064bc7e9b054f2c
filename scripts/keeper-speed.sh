#!/usr/bin/env bash
# The environmental complexity of the keeper scene (configs/keeper.toml): a
# shooter against the scripted goalkeeper at top speeds of 0, 0.25, 0.5, 0.75
# and 1 times the shooter's own, in the simulation (`cvarl sweep`, the
# baselines left out), then the table of shooting success and of the
# shooter's model of the keeper (its order n and history length l) against
# the speed into docs/results-keeper.md. Finished runs are kept, so a
# stopped sweep continues where it was.
#   bash scripts/keeper-speed.sh [--seeds 1-8] [--jobs 2] [--runs runs/keeper-speed]
#                                [--out docs/results-keeper.md]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=1-8 jobs=2 runs=runs/keeper-speed out=docs/results-keeper.md
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "keeper-speed: unknown argument '$1' (see the script's header)" >&2; exit 2 ;;
  esac
done
cvarl=build/bin/cvarl
[ -x "$cvarl" ] || bash scripts/build.sh cvarl
# The shooter's top speed is 0.5 m/s (configs/paper.toml).
"$cvarl" sweep --config configs/keeper.toml --seeds "$seeds" \
  --grid world.robots.1.top_speed=0.0,0.125,0.25,0.375,0.5 --world sim --no-baselines \
  --no-report --jobs "$jobs" --out "$runs"
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
python3 - "$runs" "$out" "$seeds" "$commit" <<'PY'
import glob, json, math, os, sys, datetime
runs, out, seeds, commit = sys.argv[1:5]
def mean_se(v):
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, 0.0
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v))
rows = []
for point in sorted(glob.glob(os.path.join(runs, "world.robots.1.top_speed=*")),
                    key=lambda p: float(p.rsplit("=", 1)[1])):
    speed = float(point.rsplit("=", 1)[1])
    shoot, n, l, steps, cap = [], [], [], [], 0
    for f in sorted(glob.glob(os.path.join(point, "seed*", "results.json"))):
        r = json.load(open(f))
        ev = r["evaluation"]["sim"]
        shoot.append(100.0 * ev["shoot_success"] / ev["trials"])
        steps.append(ev["avg_steps"])
        keeper = [t for t in r["table1"] if t["observer"] == "shooter" and t["target"] == "keeper"]
        n.append(keeper[0]["n"])
        l.append(keeper[0]["l"])
        cap += 1 if keeper[0]["order_at_cap"] or keeper[0]["lag_at_cap"] else 0
    if shoot:
        rows.append((speed, shoot, n, l, steps, cap))
with open(out + ".tmp", "w") as f:
    f.write("# Results: the keeper's speed\n\n")
    f.write(f"Written by `bash scripts/keeper-speed.sh --seeds {seeds}` from the run directories "
            f"under `{runs}`, commit {commit}, {datetime.date.today().isoformat()}. ")
    f.write("Each run is `cvarl run --config configs/keeper.toml --world sim --no-baselines` "
            "with the keeper's `top_speed` set; the shooter's is 0.5 m/s. Shooting: goals in "
            "the simulation's evaluation trials, mean ± standard error over the seeds; the "
            "shooter's model of the keeper: its order n and history length l (Table 1's "
            "shooter-keeper row), mean and range, and in how many runs AIC's minimum lay at "
            "a search bound (`max_order` or `max_lag`).\n\n")
    f.write("| keeper top speed | x shooter's | runs | shooting % | keeper model n | keeper model l | at a bound | steps per trial |\n")
    f.write("|---|---|---|---|---|---|---|---|\n")
    for speed, shoot, n, l, steps, cap in rows:
        m, se = mean_se(shoot)
        f.write(f"| {speed:.3f} m/s | {speed / 0.5:.2f} | {len(shoot)} | {m:.1f} ± {se:.1f} | "
                f"{sum(n) / len(n):.2f} ({min(n)}-{max(n)}) | {sum(l) / len(l):.2f} ({min(l)}-{max(l)}) | {cap} | "
                f"{sum(steps) / len(steps):.0f} |\n")
os.replace(out + ".tmp", out)
print(f"keeper-speed: wrote {out}")
PY
