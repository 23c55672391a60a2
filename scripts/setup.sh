#!/usr/bin/env bash
# Installs glint's build dependencies from Debian 12 packages, then configures and builds.
# Usage: scripts/setup.sh [build-dir [target…]]   (run as root on a fresh machine, or with the packages present)
# With targets, only those are built (scripts/render-lecture.sh builds just glint).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}
shift || true
targets=("$@")

packages=(
  build-essential cmake pkg-config
  glslang-dev glslang-tools libglm-dev nlohmann-json3-dev libcli11-dev libpng-dev zlib1g-dev libgtest-dev
  libosmesa6-dev libtomlplusplus-dev libbenchmark-dev libreadline-dev libcpp-httplib-dev
  libegl-dev libegl-mesa0 libgbm-dev
  llvm-14-dev  # interp/native/: the machine code for a shader's straight-line regions
  unzip  # the tests unpack the zip glint grade package writes
  valgrind  # lowering_memcheck: a walk of a shared parse must never touch a pool glslang freed
  ccache  # grade_package builds glint again from its package; the objects of this build serve it
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages: ${missing[*]} (run as root, or install them)" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Paths under the source folder are hashed relative to the build folder, so
# a copy of the sources built in the same layout (a grading package) finds
# this build's objects in the cache.
export CCACHE_BASEDIR="$here"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build" -j "$(nproc)"
fi
