#!/usr/bin/env bash
# The main job: set up, then run the paper's case studies into ./cases-out.
# Usage: bash scripts/run.sh [extra `waveglider cases` arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# shellcheck disable=SC1091
. .venv/bin/activate
waveglider cases --case all --out cases-out "$@"
