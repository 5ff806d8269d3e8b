#!/usr/bin/env bash
# The main job: set up, run the paper's case studies into ./cases-out (seconds), then evaluate
# the committed agents against the tuned classical controllers on every env id, train a short
# budget on one id and print the tables into ./train-out. Extra arguments go to
# `python -m train.main` (e.g. --long: train every committed model again).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh train
# shellcheck disable=SC1091
. .venv/bin/activate
waveglider cases --case all --out cases-out --no-progress
python -m train.main --out train-out "$@"
