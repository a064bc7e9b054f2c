#!/usr/bin/env bash
# The README's test command: set up, build, run the whole suite (C++, then Python).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
# The Python package (docs/python.md), in a venv of its own build directory.
bash scripts/install-python.sh build/venv
PYTHONDONTWRITEBYTECODE=1 CVARL_BINARY="$PWD/build/bin/cvarl" build/venv/bin/python -m pytest -q -p no:cacheprovider tests/python
