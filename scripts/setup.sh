#!/usr/bin/env bash
# Installs the Debian packages viomc needs (only those missing), then configures and builds it
# (Release, ccache). Usage: scripts/setup.sh [extra cmake arguments]
# chromium is for the test that renders the report's index.html headless.
# Environment: VIOMC_BUILD_DIR (default build/), VIOMC_EXTRA_PACKAGES (more Debian packages),
#   VIOMC_BUILD_TARGETS (default: all targets; e.g. viomc for the program alone).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${VIOMC_BUILD_DIR:-$root/build}

packages=(build-essential cmake ccache git libeigen3-dev libceres-dev libsuitesparse-dev
          libboost-program-options-dev nlohmann-json3-dev libgtest-dev libgmock-dev
          libbenchmark-dev python3-matplotlib python3-numpy chromium ${VIOMC_EXTRA_PACKAGES:-})
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get -o DPkg::Lock::Timeout=600 update -q >/dev/null
  $sudo apt-get -o DPkg::Lock::Timeout=600 install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths relative to the checkout, so clones and worktrees elsewhere share the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build_dir" -j"$(nproc)" ${VIOMC_BUILD_TARGETS:+--target $VIOMC_BUILD_TARGETS} \
  -- --no-print-directory
echo "setup: built into $build_dir"
