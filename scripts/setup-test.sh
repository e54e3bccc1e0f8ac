#!/usr/bin/env bash
# Prepares a fresh Debian machine for the test command (scripts/test.sh):
# what the main command needs (scripts/setup-main.sh), the cross toolchains
# (scripts/setup-cross.sh), and the test tools: Debian packages, clippy and
# rustfmt, cargo-nextest, cargo-fuzz, and a Python virtual environment with
# the pinned reference and validation tools.
# Idempotent and quick when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages of the tests, installed with the main command's in one
# apt run: zip/unzip for packaging checks, binutils (nm) for the
# exported-symbol test, valgrind for the memory checks.
scripts/setup-main.sh zip unzip binutils valgrind

# Debian's Rust 1.96, the mingw and aarch64 cross gcc, Wine and qemu-user:
# the win64 and aarch64-linux binaries and tests/cross_platform.rs.
scripts/setup-cross.sh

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

# The project's Python package `afsmc` (crates/py: the Rust master and the
# study runner through PyO3, and the Dask executor python -m afsmc.sweep),
# built by maturin from this checkout and installed into .venv every time,
# since its Rust source changes with the checkout (incremental: a few
# seconds when nothing changed).
rm -rf target/wheels/afsmc-*.whl
.venv/bin/maturin build --quiet --release -m crates/py/Cargo.toml -i .venv/bin/python -o target/wheels
.venv/bin/pip install -q --disable-pip-version-check --force-reinstall --no-deps target/wheels/afsmc-*.whl
