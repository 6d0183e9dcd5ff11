#!/usr/bin/env bash
# Set up and run the whole test suite: lint, format, docstrings and types, then pytest. Arguments
# go to pytest (`bash scripts/test.sh -m "not slow"` is the fast lane). pytest's exit code 5 (no
# tests collected) is a failure here: this suite always has tests, so collecting none means
# breakage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
export MPLBACKEND=Agg
.venv/bin/ruff check src tests bench examples scripts
.venv/bin/ruff format --check src tests bench examples scripts

# Docstrings (numpydoc, ruff's D rules) and types (ty) over src. Blocking for the packages that
# pass them; the rest of src is reported, not failed, until it passes too. Then set
# STRICT_DEFAULT=1 (or run with AEROROOF_STRICT=1 meanwhile) to make all of src blocking.
STRICT_DEFAULT=0
CLEAN_SRC=(src/aeroroof/cli.py src/aeroroof/extras.py src/aeroroof/config src/aeroroof/executive
           src/aeroroof/guidance)
.venv/bin/ruff check --extend-select D "${CLEAN_SRC[@]}"
.venv/bin/ty check --python .venv "${CLEAN_SRC[@]}"
if [ "${AEROROOF_STRICT:-$STRICT_DEFAULT}" = 1 ]; then
  .venv/bin/ruff check --extend-select D src
  .venv/bin/ty check --python .venv src
else
  echo "docstrings over all of src (not blocking yet):" \
    "$(.venv/bin/ruff check --select D --exit-zero --output-format concise -q src | wc -l)" \
    "violations"
  echo "types over all of src (not blocking yet):" \
    "$(.venv/bin/ty check --python .venv --exit-zero --output-format concise src | tail -n 1)"
fi

set +e
.venv/bin/python -m pytest tests -q "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: treating as failure" >&2
  exit 1
fi
exit "$rc"
