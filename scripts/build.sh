#!/usr/bin/env bash
# Installs the dependencies (once) and builds into build/ (the contract of
# docs/formats.md: the program is build/bin/cvarl). One build serves the
# program, the tests, the benchmarks and the Python module (_cvarl).
#   bash scripts/build.sh            # everything: library, program, module, tests, benchmarks
#   bash scripts/build.sh cvarl      # only the given targets (here the program)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCVARL_PYTHON=ON >/dev/null
if [ $# -gt 0 ]; then
  cmake --build build -j2 --target "$@"
else
  cmake --build build -j2
fi
