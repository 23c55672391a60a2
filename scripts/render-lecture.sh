#!/usr/bin/env bash
# Sets up (packages, configure, build glint) and renders the lecture's default scene to lecture.png.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# Only the glint program: tests and benchmarks are built by scripts/test.sh.
"$here/scripts/setup.sh" "$here/build" glint
"$here/build/glint" render -o "${1:-lecture.png}"
