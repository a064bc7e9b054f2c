#!/usr/bin/env bash
# Installs the Python package cvarl into a virtual environment (docs/python.md):
#   bash scripts/install-python.sh [DIR]     # DIR defaults to .venv
# Installs the dependencies (Debian's packages only) and builds the extension
# module in build/ (scripts/build.sh _cvarl, the build of the program),
# creates the venv at DIR with the system's site packages visible (numpy,
# pytest) or reuses it, and copies the package into DIR's site-packages. Afterwards
# `DIR/bin/python -c 'import cvarl'` works from any directory.
set -euo pipefail
venv="$(realpath -m "${1:-.venv}")"
cd "$(dirname "$0")/.."
if [ -x "$venv/bin/python" ] && [ ! -f "$venv/pyvenv.cfg" ]; then
  echo "install-python: error: $venv: exists but is not a virtual environment" >&2
  exit 2
fi
bash scripts/build.sh _cvarl >/dev/null   # installs the dependencies first
[ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
# The package's pure-Python files and the module, swapped into place whole.
rm -rf "$site/cvarl.tmp"
cp -r python/cvarl "$site/cvarl.tmp"
rm -rf "$site/cvarl.tmp/__pycache__"
cp build/python/cvarl/_cvarl*.so "$site/cvarl.tmp/"
rm -rf "$site/cvarl"
mv "$site/cvarl.tmp" "$site/cvarl"
(cd / && "$venv/bin/python" -c 'import cvarl') || {
  echo "install-python: error: $venv: import cvarl fails after the install" >&2
  exit 1
}
echo "install-python: cvarl installed in $venv ($site/cvarl)"
