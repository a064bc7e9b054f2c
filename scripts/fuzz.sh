#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan + coverage,
# scripts/configure-sanitized.sh) and runs each for a bounded time, two at a
# time (2 cores).
#   bash scripts/fuzz.sh [seconds per target, default 30] [target ...]
# Targets: csv model config qtable agent results (default: all). The build is
# build-fuzz/ (tests off), or CVARL_FUZZ_BUILD=DIR for one configured by
# scripts/configure-sanitized.sh already (.ci/run reuses build-asan/). Seeds
# are read from fuzz/corpus/<target>/ (never written); new inputs go to
# DIR/corpus/<target>/, crashes to DIR/artifacts/, logs to DIR/logs/. Exit
# status 1 when a target found a crash, a leak, a timeout or an OOM.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
all=(csv model config qtable agent results)
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
case "$secs" in
  '' | *[!0-9]* | 0)
    echo "fuzz: seconds per target must be a positive whole number, got '$secs'" >&2
    exit 2
    ;;
esac
for t in "${targets[@]}"; do
  if [[ " ${all[*]} " != *" $t "* ]]; then
    echo "fuzz: unknown target '$t' (targets: ${all[*]})" >&2
    exit 2
  fi
done
build=${CVARL_FUZZ_BUILD:-build-fuzz}
bash scripts/install-deps.sh
if [ "$build" = build-fuzz ]; then
  bash scripts/configure-sanitized.sh build-fuzz -DCVARL_BUILD_TESTS=OFF
elif ! grep -q '^CVARL_FUZZ:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "fuzz: $build is not configured with CVARL_FUZZ=ON (scripts/configure-sanitized.sh)" >&2
  exit 2
fi
cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}"

dict_of() {
  case "$1" in
    csv) echo fuzz/dict/csv.dict ;;
    config) echo fuzz/dict/toml.dict ;;
    *) echo fuzz/dict/json.dict ;;
  esac
}

# Bounds: libFuzzer stops a target after -max_total_time seconds, an input
# that runs 10 s is a failure (a hang), and 2 GB of memory is an OOM; the
# outer `timeout` stops a target that overruns its time by 2 minutes anyway
# (a hang outside an input, e.g. in loading the corpus).
run_one() {
  local t=$1
  mkdir -p "$build/corpus/$t" "$build/artifacts" "$build/logs"
  local log="$build/logs/$t.log"
  local rc=0
  timeout --kill-after=10 $((secs + 120)) \
    "$build/bin/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -dict="$(dict_of "$t")" -artifact_prefix="$build/artifacts/$t-" \
    -print_final_stats=1 "$build/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  if [ $rc = 0 ]; then
    local runs rate
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    echo "fuzz $t: ok, ${runs:-?} inputs in ${secs} s (${rate:-?}/s)"
  elif [ $rc = 124 ] || [ $rc = 137 ]; then
    echo "fuzz $t: FAILED, still running $((secs + 120)) s after its start (log: $log)"
    return 1
  else
    echo "fuzz $t: FAILED (log: $log)"
    grep -E "ERROR|SUMMARY|property failed|Test unit written|terminate called|what\(\)" "$log" | head -20
    return 1
  fi
}

export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge 2 ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
