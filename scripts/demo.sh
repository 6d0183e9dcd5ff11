#!/usr/bin/env bash
# Set up everything (all extras, tested versions) and run the main job: `aeroroof demo` on the
# bundled paper mission.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MPLBACKEND=${MPLBACKEND:-Agg}
# The script is rerun to refresh the demo: it replaces the previous runs/demo (the command
# itself refuses a non-empty output directory without --overwrite).
exec .venv/bin/aeroroof demo --overwrite "$@"
