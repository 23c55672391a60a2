#!/usr/bin/env bash
# Sets up (packages, configure, build) and runs every test with ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
"$here/scripts/setup-browser.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)" "$@"
