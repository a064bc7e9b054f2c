#!/usr/bin/env bash
# DaISy side by side: cvarl identify against Octave's n4sid (octave-control,
# SLICOT), every model scored by `cvarl predict` on the validation part.
# Prints the Markdown table of docs/sysid.md ("DaISy against n4sid").
#
#   bash bench/sysid/daisy_compare.sh [DAISY_DIR] [--records dryer,ballbeam]
#
# Installs octave and octave-control with apt-get when missing, builds
# build/bin/cvarl (configuring build/ if it is not there), then runs
# bench/sysid/daisy_compare.py. DAISY_DIR defaults to ../shared/data/daisy
# beside the repository.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
data="$root/../shared/data/daisy"
if [[ $# -gt 0 && $1 != --* ]]; then data=$1; shift; fi
if [[ ! -f $data/README.md ]]; then
  echo "daisy_compare.sh: no DaISy records at $data (give the directory as the first argument)" >&2
  exit 2
fi

if ! command -v octave-cli > /dev/null || ! octave-cli -q --eval 'pkg load control' > /dev/null 2>&1; then
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends octave octave-control
fi

cd "$root"
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 > /dev/null
fi
cmake --build build -j2 --target cvarl > /dev/null

octave_version=$(octave-cli --version | head -1)
control_version=$(octave-cli -q --eval 'pkg load control; v = pkg("list", "control"); disp(v{1}.version)' 2> /dev/null)
changes=$(git diff --quiet HEAD -- src include apps bench cmake CMakeLists.txt || echo " with uncommitted changes to the code")
echo "cvarl $(git rev-parse --short HEAD)$changes; $octave_version, control $control_version; $(date -u +%Y-%m-%d)"
echo
/usr/bin/python3 "$root/bench/sysid/daisy_compare.py" --cvarl "$root/build/bin/cvarl" --data "$data" "$@"
