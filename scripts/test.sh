#!/usr/bin/env bash
# Set up and run the whole test suite (lint, then pytest). pytest's exit code 5 (no tests
# collected) is a failure here: this suite always has tests, so collecting none means breakage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
export MPLBACKEND=Agg
.venv/bin/ruff check src tests bench examples
set +e
.venv/bin/python -m pytest tests -q "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: treating as failure" >&2
  exit 1
fi
exit "$rc"
