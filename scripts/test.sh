#!/usr/bin/env bash
# Set up everything the test suite needs on a fresh Debian machine, then run the whole suite.
# Installs Debian's Chromium (browser tests drive it through Playwright's Python package; Playwright's
# own browser download is not used), creates .venv, installs the project with its [test] extra and
# axe-core (npm) for the accessibility tests.
# Extra arguments go to pytest, e.g. `bash scripts/test.sh -m "not browser"` (see the two passes below).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ]; then
  echo "== installing Debian's chromium"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
fi

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "== creating .venv"
  "$PY" -m venv .venv
fi
echo "== installing the project and its test dependencies"
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e ".[test,engine,dask]"

# axe-core (Deque's accessibility rules) for the browser tests, injected into the page from this local
# copy (tests/test_accessibility_browser.py); npm comes with Debian's nodejs
if [ ! -f .cache/axe/node_modules/axe-core/axe.min.js ]; then
  echo "== installing axe-core"
  if ! command -v npm >/dev/null; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq npm >/dev/null
  fi
  npm install --no-save --no-audit --no-fund --prefix .cache/axe axe-core@4 >/dev/null
fi

# The suite runs in two passes: the non-browser tests spread over ROLLOVER_TEST_WORKERS processes
# (pytest-xdist, default 2; each test file stays in one process, so its module fixtures are built once,
# and the tests of one xdist_group mark share a process: tests/conftest.py's scheduler), then the browser
# tests in one process (they share one Chromium and their timings need the machine). The files go out in
# collection order (--no-loadscope-reorder): xdist's most-tests-first would leave the slow files with few
# tests (the notebook, the installs) to the end and one worker idle while the other finishes them.
# A marker expression given with -m EXPR narrows both passes; a pass that selects no test is skipped.
# Bytecode writing on (many container images set PYTHONDONTWRITEBYTECODE): otherwise every process of the run
# (the workers and each server, command line and notebook kernel a test starts) compiles rollover/ and
# dashboards/ again, and pytest rewrites every test module again (half of a worker's collection time).
# The caches go to the git-ignored __pycache__/ folders.
unset PYTHONDONTWRITEBYTECODE
workers=${ROLLOVER_TEST_WORKERS:-2}
args=() marker=""
while [ $# -gt 0 ]; do
  case "$1" in
    -m) marker=$2; shift 2 ;;
    -m=*) marker=${1#-m=}; shift ;;
    -m*) marker=${1#-m}; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
both() { [ -n "$marker" ] && echo "($marker) and $1" || echo "$1"; }

run_pass() {  # run_pass NAME MARKER [PYTEST OPTIONS...]; sets $selected when the pass ran tests
  local name=$1 expr=$2 status=0
  shift 2
  echo "== running the $name tests"
  .venv/bin/python -m pytest -m "$expr" "$@" ${args[@]+"${args[@]}"} || status=$?
  if [ "$status" -eq 5 ]; then echo "   (none selected)"; return 0; fi  # 5: pytest collected no test
  selected=1
  return "$status"
}

status=0 selected=0 xdist=()
[ "$workers" != 0 ] && xdist=(-n "$workers" --dist loadgroup --no-loadscope-reorder)
run_pass non-browser "$(both "not browser")" ${xdist[@]+"${xdist[@]}"} || status=$?
run_pass browser "$(both browser)" || status=$?
[ "$status" -eq 0 ] && [ "$selected" -eq 0 ] && status=5  # neither pass selected a test
exit "$status"
