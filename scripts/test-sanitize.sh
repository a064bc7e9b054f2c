#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (build-asan/). Not part of .ci/run yet: it doubles the CI time. Warnings
# are not errors here: GCC 12 misfires -Wmaybe-uninitialized inside std::regex
# and std::function when sanitizers are on.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCVARL_SANITIZE=ON \
  -DCVARL_BUILD_BENCH=OFF -DCVARL_WERROR=OFF -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build-asan -j2
# MuJoCo and Mesa leak at exit by design; check for errors, not leaks.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j2 --timeout 900
