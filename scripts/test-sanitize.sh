#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer:
# clang, build-asan/ (scripts/configure-sanitized.sh; the libFuzzer targets
# are built there too). docs/reliability.md has what it checks and its time.
#   bash scripts/test-sanitize.sh            # the whole suite
#   bash scripts/test-sanitize.sh --ci       # for .ci/run: the whole suite but the
#                                            # determinism and kill-and-resume runs of
#                                            # the program (Determinism.*, ResumeCli.*),
#                                            # which repeat whole runs already checked in
#                                            # the normal build, the longest in-process
#                                            # resume and thread repeats (their cheaper
#                                            # Resume.* and Threads.* cases stay), and the
#                                            # statistical identification sets
#                                            # (ClassSystems.Orders*, ClosedLoop.FeedbackBiases*,
#                                            # *.OpenLoopData*, RandomSystems.OrderRecovered*),
#                                            # whose code paths lighter tests cover
#   bash scripts/test-sanitize.sh --modules  # the module tests only (no cli, report)
#   bash scripts/test-sanitize.sh -R Csv     # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
module_labels='^(core|sysid|learn|world|env|vision|experiment)$'
modules=0
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
elif [ "${1:-}" = "--modules" ]; then
  modules=1
  shift
fi
bash scripts/install-deps.sh
bash scripts/configure-sanitized.sh build-asan
if [ $modules = 1 ]; then
  cmake --build build-asan -j2 --target test_core test_sysid test_learn test_world test_env \
    test_vision test_experiment fuzz_csv fuzz_model fuzz_config fuzz_qtable fuzz_agent
  set -- -L "$module_labels" "$@"
else
  cmake --build build-asan -j2
fi
# MuJoCo and Mesa keep allocations until exit by design: check for errors,
# not leaks here (the fuzz targets, which load neither, do check leaks).
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:check_initialization_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
if [ $ci = 1 ]; then
  set -- -E '^(Determinism|ResumeCli)\.|^Resume\.(TheFinalShooterChoice|Restarts|ResumedFromEveryCheckpoint|ThePassersSecondTurn|TracesAndRelativeMargins)|^Threads\.Checkpoints|^ClassSystems\.Orders|^ClosedLoop\.(FeedbackBiases|OpenLoopData)|^RandomSystems\.OrderRecovered' "$@"
fi
ctest --test-dir build-asan --output-on-failure -j2 --timeout 900 "$@"
