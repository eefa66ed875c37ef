#!/usr/bin/env bash
# Set up the project in .venv (first run only) and start the dashboard on http://localhost:5006/app
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
[ -x .venv/bin/python ] || "$PY" -m venv .venv
.venv/bin/python -m pip install -q -e .
exec .venv/bin/panel serve app.py "$@"
