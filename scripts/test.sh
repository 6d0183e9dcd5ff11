#!/usr/bin/env bash
# Set up and run the whole test suite: lint with docstrings, format, types, then pytest. Arguments
# go to pytest (`bash scripts/test.sh -m "not slow"` is the fast lane). pytest's exit code 5 (no
# tests collected) is a failure here: this suite always has tests, so collecting none means
# breakage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
export MPLBACKEND=Agg
# Lint includes the numpydoc docstring rules (ruff's D, selected in pyproject.toml) over src;
# tests, bench, examples and scripts are exempt from D there.
.venv/bin/ruff check src tests bench examples scripts
.venv/bin/ruff format --check src tests bench examples scripts
# Types over all of src (ty, configured in pyproject.toml).
.venv/bin/ty check --python .venv src

set +e
.venv/bin/python -m pytest tests -q "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: treating as failure" >&2
  exit 1
fi
exit "$rc"
