#!/usr/bin/env bash
# Set up everything (all extras, tested versions) and run the main job: `aeroroof demo` on the
# bundled paper mission.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MPLBACKEND=${MPLBACKEND:-Agg}
exec .venv/bin/aeroroof demo "$@"
