#!/usr/bin/env bash
# Whole-run benchmarks against peers (docs/performance.md): builds the FMU
# libraries, the packaged FMUs and the two release examples, then runs
# scripts/bench_peers.py with the project's Python (AFSMC_PYTHON or .venv).
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${AFSMC_PYTHON:-$PWD/.venv/bin/python}"
cargo run --release --bin afsmc -- package
cargo build --release --example fmu_loop --example kernel_counts --example master_loop
uptime
"$PY" scripts/bench_peers.py
