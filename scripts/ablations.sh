#!/usr/bin/env bash
# The additions beyond the paper, measured one at a time: runs configs/paper.toml
# and every configs/ablations/*.toml over the same seeds, then writes
# docs/results.md from the run directories (`cvarl summarize`, each ablation
# paired by seed against paper.toml). Runs already finished are kept, so a
# stopped sweep continues where it was.
#   bash scripts/ablations.sh [--seeds 1-8] [--world both|sim] [--jobs 2]
#                             [--runs runs/ablations] [--only NAME,...] [--out docs/results.md]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=1-8 world=both jobs=2 runs=runs/ablations only="" out=docs/results.md
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --world) world=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "ablations: unknown argument '$1' (see the script's header)" >&2; exit 2 ;;
  esac
done
case "$seeds" in
  *[!0-9-]* | -* | *- | '') echo "ablations: --seeds must be A-B or N, got '$seeds'" >&2; exit 2 ;;
esac
first=${seeds%-*} last=${seeds#*-}
[ "$first" -le "$last" ] || { echo "ablations: --seeds $seeds is empty" >&2; exit 2; }
case "$world" in both | sim) ;; *) echo "ablations: --world must be both or sim" >&2; exit 2 ;; esac
case "$jobs" in '' | *[!0-9]* | 0) echo "ablations: --jobs must be a positive number" >&2; exit 2 ;; esac

cvarl=build/bin/cvarl
[ -x "$cvarl" ] || bash scripts/build.sh cvarl
configs=(configs/paper.toml)
for c in configs/ablations/*.toml; do
  name=$(basename "$c" .toml)
  if [ -z "$only" ] || [[ ",$only," == *",$name,"* ]]; then configs+=("$c"); fi
done

# Every (config, seed) run that has no results.json yet, `jobs` at a time,
# one thread each (the real world's phases are single-threaded).
tasks=()
for c in "${configs[@]}"; do
  name=$(basename "$c" .toml)
  for s in $(seq "$first" "$last"); do
    [ -f "$runs/$name/seed$s/results.json" ] || tasks+=("$c $name $s")
  done
done
echo "ablations: ${#tasks[@]} runs to do (${#configs[@]} configs x seeds $seeds, --world $world, $jobs at a time)" >&2
done_count=0
run_one() {
  local c=$1 name=$2 s=$3 dir="$runs/$2/seed$3"
  rm -rf "$dir"
  mkdir -p "$runs/$name"
  "$cvarl" -q run --config "$c" --seed "$s" --world "$world" --no-baselines --no-report \
    --threads 1 --out "$dir" >"$runs/$name/seed$s.log" 2>&1 ||
    { echo "ablations: $name seed $s failed (log: $runs/$name/seed$s.log)" >&2; return 1; }
}
status=0
pids=()
for t in "${tasks[@]}"; do
  # shellcheck disable=SC2086
  run_one $t &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
    done_count=$((done_count + 1))
    echo "ablations: $done_count/${#tasks[@]} runs done" >&2
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ $status = 0 ] || exit 1

# docs/results.md: paper.toml over the seeds, then each ablation paired
# against it.
dirs() { for s in $(seq "$first" "$last"); do echo "$runs/$1/seed$s"; done; }
tmp=$(mktemp "${out}.XXXXXX.tmp")
trap 'rm -f "$tmp"' EXIT
{
  echo "# Results"
  echo
  echo "Written by \`bash scripts/ablations.sh --seeds $seeds --world $world\` from the run"
  echo "directories under \`$runs\`, commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src include apps configs || echo ' (with local changes)'), $(date -u +%Y-%m-%d)."
  echo "Each run is \`cvarl run --config C --seed S --world $world --no-baselines\`; the"
  echo "ablations are described in docs/protocol.md, \"Additions beyond the paper\"."
  echo
  echo "## paper.toml"
  echo
  # shellcheck disable=SC2046
  "$cvarl" summarize $(dirs paper) | sed 's/^#/##/'
  for c in "${configs[@]:1}"; do
    name=$(basename "$c" .toml)
    echo
    echo "## $name (configs/ablations/$name.toml) against paper.toml"
    echo
    sed -n 's/^# \{0,1\}//p' "$c" | sed '/^$/q'
    echo
    # shellcheck disable=SC2046
    "$cvarl" summarize $(dirs "$name") --against $(dirs paper) | sed 's/^#/##/'
  done
} >"$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "ablations: wrote $out" >&2
