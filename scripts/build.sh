#!/usr/bin/env bash
# Installs the dependencies (once) and builds everything into build/ (the
# contract of docs/formats.md: the program is build/bin/cvarl).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build -j2
