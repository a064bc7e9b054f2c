#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer:
# clang, build-asan/ (scripts/configure-sanitized.sh; the libFuzzer targets
# are built there too). docs/reliability.md has what it checks and its time.
#   bash scripts/test-sanitize.sh            # the whole suite
#   bash scripts/test-sanitize.sh --ci       # the CI subset (below), for .ci/run
#   bash scripts/test-sanitize.sh -R Csv     # extra arguments go to ctest
# The CI subset is every module's own tests (labels core, sysid, learn,
# world, env, vision, experiment) and not cli and report: those two need
# the report module and the program compiled under the sanitizers too (40 %
# more build), and run code the module tests and the fuzzers already cover.
set -euo pipefail
cd "$(dirname "$0")/.."
ci_labels='^(core|sysid|learn|world|env|vision|experiment)$'
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
bash scripts/install-deps.sh
bash scripts/configure-sanitized.sh build-asan
if [ $ci = 1 ]; then
  cmake --build build-asan -j2 --target test_core test_sysid test_learn test_world test_env \
    test_vision test_experiment fuzz_csv fuzz_model fuzz_config fuzz_qtable fuzz_agent
  set -- -L "$ci_labels" "$@"
else
  cmake --build build-asan -j2
fi
# MuJoCo and Mesa keep allocations until exit by design: check for errors,
# not leaks here (the fuzz targets, which load neither, do check leaks).
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:check_initialization_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j2 --timeout 900 "$@"
