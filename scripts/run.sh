#!/usr/bin/env bash
# The main job: set up, run the paper's case studies into ./cases-out (seconds), then train
# the default agents, evaluate them against the baselines and print the table (7 minutes on
# 2 cores) into ./train-out. Extra arguments go to `python -m train.main` (e.g. --long).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh train
# shellcheck disable=SC1091
. .venv/bin/activate
waveglider cases --case all --out cases-out --no-progress
python -m train.main --out train-out "$@"
