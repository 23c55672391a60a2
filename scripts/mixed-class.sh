#!/bin/bash
# Writes a class of 30 submissions of all five w06 tasks into DEST, each task
# taken from another of tests/data/grade/labelled's one-task submissions
# (right, minor and wrong alike), as a teacher's mixed class would hand in.
# Usage: scripts/mixed-class.sh DEST   (DEST must not exist yet)
set -euo pipefail
dest=${1:?usage: scripts/mixed-class.sh DEST}
if [ -e "$dest" ]; then echo "mixed-class.sh: $dest exists; give a new folder" >&2; exit 2; fi
labelled="$(cd "$(dirname "$0")/.." && pwd)/tests/data/grade/labelled"
mkdir -p "$dest"
declare -A choices count
for task in 1 2 3 4 5; do
  mapfile -t listed < <(cd "$labelled" && ls -d t${task}_*/ | sort)
  count[$task]=${#listed[@]}
  for i in "${!listed[@]}"; do choices[$task,$i]=${listed[$i]}; done
done
for student in $(seq -w 1 30); do
  for task in 1 2 3 4 5; do
    pick=${choices[$task,$(( (10#$student * 7 + task * 3) % ${count[$task]} ))]}
    mkdir -p "$dest/s$student/task$task"
    cp -r "$labelled/$pick". "$dest/s$student/task$task/"
  done
done
echo "$dest: 30 submissions of 5 tasks"
