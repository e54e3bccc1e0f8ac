#!/usr/bin/env bash
# Builds the FMU libraries and writes build/ArmPlant.fmu,
# build/AfsmcController.fmu, build/TorqueAfsmcController.fmu.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --bin afsmc -- package "$@"
