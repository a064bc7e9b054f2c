#!/usr/bin/env bash
# Installs every dependency of cvarl from Debian 12's packages (see docs/ and
# ../shared/DESIGN.md). Idempotent: does nothing when all are installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libmujoco-dev libqhull-dev
  libegl-dev libegl-mesa0 libgl-dev libosmesa6-dev libgles-dev
  libopencv-dev
  libtomlplusplus-dev
  libcli11-dev
  nlohmann-json3-dev
  libcairo2-dev
  libgif-dev libpng-dev
  libcmark-gfm-dev libcmark-gfm-extensions-dev
  libfmt-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  chromium
  hyperfine
  python3-numpy python3-dev python3-venv python3-pybind11 pybind11-dev python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
