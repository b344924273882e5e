#!/usr/bin/env bash
# Installs the Debian packages twistfit needs (when missing), configures and builds.
# Non-interactive and idempotent. Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
shift || true

PACKAGES=(build-essential cmake ninja-build pkg-config libceres-dev libeigen3-dev libgsl-dev libcli11-dev
          nlohmann-json3-dev libfmt-dev libsqlite3-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox python3 python3-mpmath
          python3-scipy python3-lmfit python3-matplotlib  # the Python route of scripts/python_route.py (issue 13)
          lammps  # lammps: the real client of `twistfit dem` (tests/dem/test_dem_lammps.cc)
          libunwind-dev liblzma-dev  # their archives: a fully static twistfit (cmake/StaticDeps.cmake); glog's deps anyway
          lld)  # links twistfit with its start-up code laid out together (apps/twistfit/CMakeLists.txt)
have_mpmath=0
python3 -c 'import mpmath, scipy, lmfit, matplotlib' 2>/dev/null && have_mpmath=1
missing=()
for p in "${PACKAGES[@]}"; do
  # python3 with mpmath, scipy, lmfit and matplotlib may come from elsewhere (pyenv): then the
  # Debian ones are not needed.
  if ((have_mpmath)) && [[ $p == python3* ]]; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# Ninja keeps both cores busy across targets (the Makefile generator scans and links target by
# target); an existing build directory keeps the generator it was made with.
generator=()
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S . -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >&2
cmake --build "$BUILD_DIR" -j"$(nproc)" >&2
