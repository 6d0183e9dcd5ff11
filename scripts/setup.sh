#!/usr/bin/env bash
# Create .venv (Python >= 3.11) and install aeroroof into it (editable) with the extras given as
# $1: "test" by default, which is everything (the simulator, Ray, GPIO and the test tools);
# "sim" for the simulator alone, "" for the core. The versions are the tested ones of
# constraints.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
"$PY" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "aeroroof needs Python >= 3.11, found " + sys.version.split()[0])'
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
extras=${1-test}
spec="."
if [ -n "$extras" ]; then spec=".[$extras]"; fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e "$spec"
