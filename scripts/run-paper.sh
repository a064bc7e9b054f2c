#!/usr/bin/env bash
# The README's main command: set up, build the program, run the paper's
# experiment with the default config. Extra arguments go to `cvarl run`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh cvarl
build/bin/cvarl run --config configs/paper.toml --seed 1 --out runs/paper "$@"
