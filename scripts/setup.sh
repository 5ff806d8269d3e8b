#!/usr/bin/env bash
# Creates .venv (if missing) and installs waveglider into it from this checkout, building the
# Rust core with maturin. Usage: bash scripts/setup.sh [extras], a comma list, e.g.
# `bash scripts/setup.sh test` or `bash scripts/setup.sh test,ray` (installs `.[test,ray]`).
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"
extras="${extras// /}"  # "test, ray" → "test,ray"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
if [ -n "$extras" ]; then
    python -m pip install --quiet -e ".[$extras]"
else
    python -m pip install --quiet -e .
fi
