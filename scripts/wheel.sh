#!/usr/bin/env bash
# The wheel a user without Rust installs. Builds it as the README says (`maturin build`, the
# `dist` profile of pyproject.toml; an abi3 wheel, waveglider-<version>-cp310-abi3-<platform>.whl,
# for every CPython >= 3.10 on this OS and CPU), installs it into a new virtual environment that
# knows nothing of this checkout (its dependencies from PyPI), and from that environment's
# directory plays a seeded 20-step rollout of every env id (scripts/wheel_check.py, one line
# per id). The wheel is left in target/abi3-wheel/.
#
# Usage: bash scripts/wheel.sh [--compare PYTHON]
#   --compare PYTHON  also play the rollouts with PYTHON (e.g. .venv/bin/python, the editable
#                     install of this checkout) and fail unless both print the same digests.
# Cargo builds into $CARGO_TARGET_DIR (default target/). After `pip install -e .` of the same
# tree, cargo finds the extension already built and the wheel takes seconds; alone, this
# builds the extension (2 CPU-minutes, 4 minutes on 2 busy cores). maturin comes from a throwaway virtual
# environment, at the version the [build-system] of pyproject.toml asks for.
set -euo pipefail
cd "$(dirname "$0")/.."
checkout="$(pwd -P)"
compare=""
if [ "${1:-}" = "--compare" ]; then
    compare="${2:?--compare needs a python}"
    compare="$(cd "$(dirname "$compare")" && pwd -P)/$(basename "$compare")"
elif [ -n "${1:-}" ]; then
    echo "usage: bash scripts/wheel.sh [--compare PYTHON]" >&2
    exit 2
fi
work="$(mktemp -d "${TMPDIR:-/tmp}/waveglider-wheel.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# The README's command, word for word (wheel_check.py fails unless the README says it).
# Not `--release`: that flag overrides pyproject.toml's profile with cargo's `release`.
build=(maturin build --out target/abi3-wheel)

start=$SECONDS
python3 -m venv "$work/build"
"$work/build/bin/python" -m pip install --quiet "maturin>=1.7,<2"
rm -rf target/abi3-wheel
PATH="$work/build/bin:$PATH" "${build[@]}"
wheels=(target/abi3-wheel/*.whl)
if [ "${#wheels[@]}" -ne 1 ] || [ ! -f "${wheels[0]}" ]; then
    echo "wheel check FAILED: expected one wheel in target/abi3-wheel, found ${wheels[*]}" >&2
    exit 1
fi
wheel="$checkout/${wheels[0]}"
echo "== wheel built in $((SECONDS - start)) s: ${wheels[0]}"

start=$SECONDS
python3 -m venv "$work/clean"
cp scripts/wheel_check.py "$work/clean/"
cd "$work/clean"
bin/python -m pip install --quiet --upgrade pip
bin/python -m pip install --quiet "$wheel"
bin/waveglider --help >/dev/null
echo "== installed into a clean venv in $((SECONDS - start)) s: $work/clean"
# -I: neither the script's directory nor PYTHONPATH nor the user site is on sys.path.
bin/python -I wheel_check.py --outside "$checkout" --wheel "$wheel" \
    --readme "$checkout/README.md" "${build[*]}" | tee "$work/wheel.out"
if [ -n "$compare" ]; then
    "$compare" -I wheel_check.py >"$work/compare.out"
    if ! diff <(grep sha256 "$work/wheel.out") <(grep sha256 "$work/compare.out"); then
        echo "wheel check FAILED: the wheel's rollouts differ from those of $compare" >&2
        exit 1
    fi
    echo "wheel check: the same digests with $compare"
fi
