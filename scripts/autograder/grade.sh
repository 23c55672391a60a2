#!/usr/bin/env bash
# The GitHub Classroom workflow's grading step (.github/workflows/classroom.yml):
# builds glint from .github/classroom/glint unless it is built, grades the
# repository against .github/classroom/assignment, and hands the points to
# autograding-grading-reporter as the step output `result` (GitHub
# Classroom's runner result, base64 encoded). GLINT_PROGRAM names a glint to
# use instead of building one.
# Written by glint grade package --github-classroom from scripts/autograder/grade.sh.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repository=$(cd "$here/../.." && pwd)
glint=${GLINT_PROGRAM:-"$here/glint/build/glint"}
if ! "$glint" --version > /dev/null 2>&1; then
  bash "$here/glint/scripts/setup.sh" "$here/glint/build" glint || exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Exit code 1 only says points were lost; the reporter shows which.
"$glint" grade "$here/assignment/@ASSIGNMENT@" "$repository" --out "$out/results" \
  --classroom-result "$out/classroom.json"
status=$?
if [ "$status" -gt 1 ] || [ ! -f "$out/classroom.json" ]; then
  printf '{"version": 1, "status": "error", "max_score": %s, "tests": [{"name": "glint grade", "status": "error", "score": 0, "message": "glint grade could not grade this repository (exit code %d); the workflow log says why"}]}\n' \
    "@MAX_SCORE@" "$status" > "$out/classroom.json"
fi
if [ -n "${GITHUB_OUTPUT:-}" ]; then
  echo "result=$(base64 -w 0 < "$out/classroom.json")" >> "$GITHUB_OUTPUT"
fi
