#!/usr/bin/env bash
# Installs on Debian bookworm what the win64 and aarch64-linux builds of the
# FMU libraries and their tests need (docs/fmi.md, section "Platforms"):
# Debian's Rust 1.96 with the standard library's sources (for -Zbuild-std:
# no prebuilt std of these targets can be fetched here), the mingw-w64 and
# aarch64 cross compilers as linkers, Wine to run the win64 host and
# qemu-user to run the aarch64 one; for the Cortex-M firmware
# (docs/embedded.md), qemu-system-arm to run it on the MPS2 boards, lld-22
# (the linker behind Debian's /usr/bin/rust-lld, a dangling link without
# it) and the bare-metal GNU toolchain for arm-none-eabi-size.
# Idempotent and quick when all is there.
set -euo pipefail

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

need_apt=()
for pkg in rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 \
  gcc-aarch64-linux-gnu libc6-dev-arm64-cross wine64 qemu-user \
  qemu-system-arm lld-22 gcc-arm-none-eabi libnewlib-arm-none-eabi; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup-cross: installing Debian packages: ${need_apt[*]}"
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi
