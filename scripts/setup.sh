#!/usr/bin/env bash
# Prepares a fresh Debian machine for the build and the tests: the C
# toolchain bits bindgen needs, the Rust tools, and a Python virtual
# environment with the pinned reference and validation tools. Idempotent and
# quick when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# Debian packages: libclang for bindgen (the fmi crate), zip/unzip for
# packaging checks, binutils (nm) for the exported-symbol test, DejaVu fonts
# for the text of the reproduce plots (rasterised in Rust: no
# fontconfig/freetype needed), valgrind for the memory checks.
need_apt=()
for pkg in libclang-dev zip unzip binutils fonts-dejavu-core valgrind; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${need_apt[*]}"
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

# Rust tools.
rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy rustfmt
command -v cargo-nextest >/dev/null 2>&1 || cargo install cargo-nextest --locked
# cargo-fuzz for scripts/fuzz.sh (libFuzzer is built from source by the
# libfuzzer-sys crate; RUSTC_BOOTSTRAP=1 admits its flags on stable).
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked

# Python environment, rebuilt when the pinned requirements change.
req=tests/python/requirements.txt
stamp=.venv/.requirements.sha256
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: creating the Python environment in .venv"
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r "$req"
  echo "$want" > "$stamp"
fi
