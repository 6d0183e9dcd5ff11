#!/usr/bin/env bash
# Set up and run the whole test suite: lint with docstrings, format, types, then pytest on two
# workers. Arguments go to pytest (`bash scripts/test.sh -m "not slow"` is the fast lane).
# pytest's exit code 5 (no tests collected) is a failure here: this suite always has tests, so
# collecting none means breakage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
export MPLBACKEND=Agg
# The browser test of the reports (tests/integration/test_report_browser.py) drives Debian's
# chromium through Playwright: install it when it is missing (as root, else with sudo). If
# neither works the suite still runs and that test skips, saying why.
CHROMIUM=/usr/bin/chromium
if [ ! -x "$CHROMIUM" ]; then
  echo "$CHROMIUM is missing: installing Debian's chromium for the browser test" >&2
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && apt-get install -y chromium || true
  elif command -v sudo >/dev/null 2>&1; then
    sudo apt-get update -qq && sudo apt-get install -y chromium || true
  fi
  if [ ! -x "$CHROMIUM" ]; then
    echo "could not install chromium (apt-get install -y chromium needs root or sudo): the" \
      "browser test of the reports will be skipped" >&2
  fi
fi
# Lint includes the numpydoc docstring rules (ruff's D, selected in pyproject.toml) over src;
# tests, bench, examples and scripts are exempt from D there.
.venv/bin/ruff check src tests bench examples scripts
.venv/bin/ruff format --check src tests bench examples scripts
# Types over all of src (ty, configured in pyproject.toml).
.venv/bin/ty check --python .venv src

# Two workers (pytest-xdist; CI has two cores), whole test files per worker so that a module's
# fixtures (a flown run, a sitl) are built once. Give `-n 0` to run in one process, or
# `-n auto` on a machine with more cores; the arguments come after these and win.
set +e
.venv/bin/python -m pytest tests -q -n 2 --dist loadfile "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: treating as failure" >&2
  exit 1
fi
exit "$rc"
