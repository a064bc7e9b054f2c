#!/usr/bin/env bash
# Configures a clang build with AddressSanitizer, UndefinedBehaviorSanitizer
# and libFuzzer coverage in every library (CVARL_FUZZ=ON), shared by
# scripts/test-sanitize.sh and scripts/fuzz.sh so that one build can serve
# both (docs/reliability.md).
#   bash scripts/configure-sanitized.sh DIR [extra cmake arguments]
# -O1 -g1 with assertions on: a third less compile time than -O2 -g, line
# numbers in every report, and Eigen's and cvarl's index checks on top of
# ASan's. Warnings are not errors here (the normal build has -Werror).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$1
shift
# A cache from another compiler cannot be reconfigured in place.
if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' "$dir/CMakeCache.txt"; then
  rm -rf "$dir"
fi
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCVARL_FUZZ=ON -DCVARL_BUILD_BENCH=OFF -DCVARL_WERROR=OFF \
  -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
