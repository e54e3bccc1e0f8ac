#!/usr/bin/env bash
# Prepares a fresh Debian machine for the main command (scripts/reproduce.sh)
# and nothing else: the Debian packages its Rust build and its plots need.
# The Rust build itself is the main command's (cargo run). The test
# command's extras are in scripts/setup-test.sh, which calls this script
# with its own Debian packages so that apt runs once. Idempotent and quick
# when everything is already there.
#
#   scripts/setup-main.sh [more Debian packages...]
set -euo pipefail
cd "$(dirname "$0")/.."

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

command -v cargo >/dev/null 2>&1 || {
  echo "setup: cargo is missing: install Rust (cargo, e.g. with rustup) first" >&2
  exit 1
}

# libclang-dev for bindgen (the fmi crate's fmi-sys, which the master
# imports the FMUs with); DejaVu fonts for the text of the reproduce plots
# (rasterised in Rust: no fontconfig/freetype needed).
need_apt=()
for pkg in libclang-dev fonts-dejavu-core "$@"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${need_apt[*]}"
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi
