#!/usr/bin/env bash
# Gradescope runs this once, as root, while it builds the autograder's image:
# it installs glint's packages with apt (skipped when they are all present)
# and builds glint from the source this zip holds, next to this script.
# Written by glint grade package --gradescope from scripts/autograder/setup.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bash "$here/glint/scripts/setup.sh" "$here/glint/build" glint
"$here/glint/build/glint" --version
