#!/usr/bin/env bash
# Every test: Rust (format, lints, unit and integration tests, benches compile), the wheel
# (scripts/wheel.sh) and Python.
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
echo "== wheel: built, installed into a clean venv, every id played from there"
# `pip install -e .` above built the extension in the `dist` profile ([tool.maturin] profile);
# `maturin build` with that profile finds it built and packs the same .so into the wheel
# (about 3 s on 2 cores, against about 160 s more for `maturin build --release`, which
# overrides the profile with cargo's `release` and so compiles the extension a second time,
# into a wheel other than the one the tests below exercise). The dev venv keeps its editable
# install, so the Python tests import the package from this checkout; --compare checks that
# the wheel plays every id bitwise as the dev venv does.
bash scripts/wheel.sh --compare .venv/bin/python
# shellcheck disable=SC1091
. .venv/bin/activate
echo "== ruff"
ruff check python tests bench train
ruff format --check python tests bench train
echo "== pytest"
python -m pytest -q
