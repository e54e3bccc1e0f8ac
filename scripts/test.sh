#!/usr/bin/env bash
# Runs every check and test of the project on a fresh or prepared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-test.sh
export AFSMC_PYTHON="$PWD/.venv/bin/python"

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
# The conformance tests load build/*.fmu.
scripts/package.sh
# The controller firmware for the Cortex-M7 and the Cortex-M4F, which
# tests/pil.rs runs under QEMU; building it builds afsmc-model no_std
# (docs/embedded.md).
cargo run --release --bin afsmc -- firmware
# tests/reliability.rs runs examples/memcheck_driver under valgrind, and
# tests/claims.rs examples/kernel_counts under callgrind.
cargo build --release --example memcheck_driver --example kernel_counts
# tests/capi.rs links C programs against the C API's host static library.
cargo build --release -p afsmc-capi
cargo nextest run --workspace --release --no-fail-fast

# Bounded fuzzing of the C API and a replay through the packaged libraries
# (docs/reliability.md); about a minute of build on a warm machine and 60 s of fuzzing.
scripts/fuzz.sh smoke 30

# Always run: pytest exits with 5 when it collects no test, which fails
# this script (set -e) rather than letting renamed tests drop out.
.venv/bin/python -m pytest -q tests/python
