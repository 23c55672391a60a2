# Written by glint grade package --github-classroom from scripts/autograder/classroom.yml:
# on each push GitHub Classroom grades the repository with glint, and
# autograding-grading-reporter reports every check's points.
name: Autograding Tests
'on':
  - push
  - repository_dispatch
permissions:
  checks: write
  actions: read
  contents: read
jobs:
  run-autograding-tests:
    runs-on: ubuntu-latest
    # glint is built and tested on Debian 12; .github/classroom/grade.sh installs its packages there.
    container: debian:12
    timeout-minutes: 40
    if: github.actor != 'github-classroom[bot]'
    steps:
      - name: Checkout code
        uses: actions/checkout@v4
      - name: glint grade
        id: glint
        run: bash .github/classroom/grade.sh
      - name: Autograding Reporter
        uses: classroom-resources/autograding-grading-reporter@v1
        env:
          GLINT_RESULTS: "${{ steps.glint.outputs.result }}"
        with:
          runners: glint
