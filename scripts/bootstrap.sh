#!/usr/bin/env bash
# Install wirewave's Debian build dependencies (only the missing ones) and build it.
# Idempotent: a second run installs nothing and rebuilds only what changed.
#   scripts/bootstrap.sh            release build in ./build
#   BUILD_DIR=x BUILD_TYPE=Debug WIREWAVE_SANITIZE=ON WIREWAVE_WERROR=ON scripts/bootstrap.sh
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config libeigen3-dev libcli11-dev catch2 libtomlplusplus-dev libcairo2-dev libpng-dev
          libosmesa6-dev ffmpeg
          fonts-dejavu-core)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_dir=${BUILD_DIR:-build}
# an option not given keeps what the build folder was configured with (a first configure takes
# the defaults: Release, no sanitizers, warnings not errors), so running this script again after
# `WIREWAVE_WERROR=ON scripts/bootstrap.sh` does not rebuild everything
options=()
[ -n "${BUILD_TYPE:-}" ] && options+=("-DCMAKE_BUILD_TYPE=$BUILD_TYPE")
[ -n "${WIREWAVE_SANITIZE:-}" ] && options+=("-DWIREWAVE_SANITIZE=$WIREWAVE_SANITIZE")
[ -n "${WIREWAVE_WERROR:-}" ] && options+=("-DWIREWAVE_WERROR=$WIREWAVE_WERROR")
cmake -S . -B "$build_dir" -G Ninja "${options[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
