#!/usr/bin/env bash
# Runs every check and test of the project on a fresh or prepared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# Debian's Rust 1.96, the mingw and aarch64 cross gcc, Wine and qemu-user:
# the win64 and aarch64-linux binaries and tests/cross_platform.rs.
scripts/setup-cross.sh
export AFSMC_PYTHON="$PWD/.venv/bin/python"

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
# The conformance tests load build/*.fmu.
scripts/package.sh
# tests/reliability.rs runs examples/memcheck_driver under valgrind.
cargo build --release --example memcheck_driver
cargo nextest run --workspace --release --no-fail-fast

# Bounded fuzzing of the C API and a replay through the packaged libraries
# (docs/reliability.md); about a minute of build on a warm machine and 60 s of fuzzing.
scripts/fuzz.sh smoke 30

if compgen -G "tests/python/test_*.py" >/dev/null; then
  .venv/bin/python -m pytest -q tests/python
fi
