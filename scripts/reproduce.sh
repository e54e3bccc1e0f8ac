#!/usr/bin/env bash
# The README's main command: prepares what it needs and nothing of the
# tests (scripts/setup-main.sh: Debian packages for the build), then
# builds and packages the FMUs and SSPs, runs every scenario of the paper's
# experiment through them in the Rust co-simulation master, prints the
# table beside the paper's numbers and writes CSVs and PNG plots to out/
# (another folder: scripts/reproduce.sh -o DIR; see `afsmc reproduce -h`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-main.sh
exec cargo run --release --bin afsmc -- reproduce "$@"
