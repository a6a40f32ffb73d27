#!/usr/bin/env bash
# Set up FAST on Debian 12: install the system packages it needs (idempotent, quiet when all are
# installed) and build what the main job needs (the `fast` and `fast-flow` commands) in Release
# into ./build. The tests and benchmarks are built by scripts/test.sh. Runs as root, or through
# sudo when available. Compiles go through ccache (same sources in another clone: cache hits).
#   bash scripts/setup.sh            # install + build the commands
#   FAST_BUILD_DIR=out bash scripts/setup.sh
#   FAST_TARGETS=all bash scripts/setup.sh   # everything (tests and benchmarks too)
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages (docs/dependencies.md says why each one is here).
packages=(
  build-essential cmake ninja-build pkg-config git python3 ccache clang-format
  libeigen3-dev libfftw3-dev libopenblas-dev liblapacke-dev
  libsqlite3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  libcpp-httplib-dev nodejs
)
# for the tests only (FAST_TARGETS=all, as scripts/test.sh asks): a single-node Slurm cluster, an sshd,
# the browser of the GUI test
if [ "${FAST_TARGETS:-}" = all ]; then packages+=(slurm-wlm munge openssh-server openssh-client rsync chromium); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm: Debian's package, unless the installed nodejs brings its own (NodeSource's does)
command -v npm >/dev/null || missing+=(npm)
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  as_root=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "error: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    as_root=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The front end of `fast gui`: three.js (and playwright-core for its browser test) from gui/package-lock.json.
if [ ! -d gui/node_modules/three ] || [ gui/package-lock.json -nt gui/node_modules/.package-lock.json ]; then
  echo "setup: npm ci in gui/"
  (cd gui && npm ci --no-audit --no-fund --loglevel=error) || echo "setup: warning: npm ci failed in gui/: \`fast gui\` will not draw and its browser test skips" >&2
fi

build_dir=${FAST_BUILD_DIR:-build}
jobs=${FAST_JOBS:-$(nproc)}
# ccache keyed on paths relative to the checkout, so a fresh clone elsewhere reuses the objects
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
    -DFAST_WERROR="${FAST_WERROR:-OFF}" >"$build_dir.cmake.log" 2>&1 || { cat "$build_dir.cmake.log" >&2; exit 1; }
fi
targets=${FAST_TARGETS:-fast fast-flow}
echo "setup: building FAST (Release) in $build_dir: $targets"
# shellcheck disable=SC2086  # the targets are words
cmake --build "$build_dir" -j "$jobs" --target $targets -- --quiet
echo "setup: done — commands in $build_dir/bin (fast, fast-flow)"
