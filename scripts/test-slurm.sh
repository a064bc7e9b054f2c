#!/usr/bin/env bash
# The Slurm engine of `cvarl sweep` against a real Slurm (the stage of
# .ci/run after the others; docs/sweeps.md): brings up a single-node Slurm
# (scripts/slurm-local.sh), runs a 4-seed sweep of tests/data/sweep-tiny.toml
# (--world sim) as a job array, kills one array task in the middle of its run
# (scancel), follows the sweep with --wait, which resubmits that task, checks
# that it resumed from its checkpoint and that the summary is byte for byte the
# local engine's, then brings Slurm down.
#   bash scripts/test-slurm.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
cvarl=$PWD/build/bin/cvarl
[ -x "$cvarl" ] || bash scripts/build.sh cvarl
work=$(mktemp -d /tmp/cvarl-test-slurm.XXXXXX)
export CVARL_SLURM_DIR=$work/cluster
export SLURM_CONF=$CVARL_SLURM_DIR/slurm.conf
cleanup() { bash scripts/slurm-local.sh down || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "test-slurm: FAILED: $*" >&2; exit 1; }

bash scripts/slurm-local.sh up
# Each task a few seconds long (2 x 2000 learning trials), so that one can be
# killed in the middle of its run.
sweep=(sweep --config "$PWD/tests/data/sweep-tiny.toml" --seeds 1-4 --world sim --no-report
       --set schedule.passer_trials=2000 --set schedule.shooter_trials=2000 --checkpoint-every 100)

# The local engine's sweep: the reference.
"$cvarl" -q "${sweep[@]}" --out "$work/local"

# The same sweep as a Slurm job array, one CPU per task.
"$cvarl" "${sweep[@]}" --engine slurm --cpus-per-task 1 --mem 500M --time 0:10:00 --out "$work/slurm"
job=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["slurm"]["submissions"][0]["job_id"])' "$work/slurm/sweep.json")

# Kill array task 3 (seed 4) once its run has written a checkpoint and
# before it finishes.
task=$work/slurm/seed4
for _ in $(seq 600); do
  if grep -qs '"checkpoints": *[1-9]' "$task/checkpoint/state.json"; then break; fi
  sleep 0.05
done
[ -f "$task/results.json" ] && fail "seed4 finished before it could be killed"
grep -qs '"checkpoints": *[1-9]' "$task/checkpoint/state.json" || fail "seed4 wrote no checkpoint"
scancel "${job}_3"
sleep 1
[ -f "$task/results.json" ] && fail "seed4 finished before the kill reached it"
echo "test-slurm: killed array task ${job}_3 (seed 4) after $(grep -o '"checkpoints": *[0-9]*' "$task/checkpoint/state.json")" >&2

"$cvarl" -q sweep --wait "$work/slurm" --poll 0.5
"$cvarl" sweep --status "$work/slurm"

[ -f "$task/results.json" ] || fail "seed4 has no results"
grep '^cvarl sweep:' "$task/task.log" >&2
grep -q -- "run --resume $task" "$task/task.log" || fail "seed4 was not resumed (task.log has no --resume)"
n=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["slurm"]["submissions"]))' "$work/slurm/sweep.json")
[ "$n" = 2 ] || fail "expected 2 submissions (the array, then seed 4 again), got $n"
cmp "$work/local/summary.md" "$work/slurm/summary.md" || fail "the Slurm sweep's summary differs from the local one's"
cmp "$work/local/summary.html" "$work/slurm/summary.html" || fail "the Slurm sweep's summary.html differs from the local one's"
for s in 1 2 3 4; do
  cmp "$work/local/seed$s/results.json" "$work/slurm/seed$s/results.json" || fail "seed$s results differ"
done
echo "test-slurm: passed in $(( $(date +%s) - start )) s (array of 4, one task killed and resumed, summary equal to the local engine's)" >&2
