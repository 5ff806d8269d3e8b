#!/usr/bin/env bash
# Every test: Rust (format, lints, unit and integration tests, benches compile) and Python.
# Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo fmt / clippy"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test (release: the physics tests integrate minutes of simulated time)"
cargo test --release
cargo bench --no-run -p waveglider-sim -p waveglider-env
echo "== python set-up"
bash scripts/setup.sh test,ray
# shellcheck disable=SC1091
. .venv/bin/activate
echo "== ruff"
ruff check python tests bench train
ruff format --check python tests bench train
echo "== pytest"
python -m pytest -q
