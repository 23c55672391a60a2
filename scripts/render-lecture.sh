#!/usr/bin/env bash
# Sets up (packages, configure, build) and renders the lecture's default scene to lecture.png.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
"$here/build/glint" render -o "${1:-lecture.png}"
