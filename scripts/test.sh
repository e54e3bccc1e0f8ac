#!/usr/bin/env bash
# Runs every check and test of the project on a fresh or prepared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export AFSMC_PYTHON="$PWD/.venv/bin/python"

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
# The conformance tests load build/*.fmu.
scripts/package.sh
cargo nextest run --workspace --release --no-fail-fast

if compgen -G "tests/python/test_*.py" >/dev/null; then
  .venv/bin/python -m pytest -q tests/python
fi
