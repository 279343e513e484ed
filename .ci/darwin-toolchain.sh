#!/usr/bin/env bash
# Installs the macOS linker of fmu-build's darwin platforms (fmu-build/src/darwin.rs): Zig, from
# PyPI's ziglang wheel (it brings the libSystem stubs a macOS link needs, so no Apple SDK), and
# cargo-zigbuild (PyPI), which makes it cargo's linker, in a venv of their own at
# /opt/fibre-pendulum-darwin, versions pinned below. Does nothing if those versions are there.
# Run as root, or it uses sudo; .ci/cross-toolchains.sh calls it. Debian's Rust (rustc-web,
# cargo-web, rust-web-src) and llvm-lipo-14 (llvm-14) come from apt in .ci/cross-toolchains.sh.
set -euo pipefail

DIR=/opt/fibre-pendulum-darwin
PINS=(ziglang==0.17.0 cargo-zigbuild==0.24.0)
STAMP="$DIR/.pins"

if [ -x "$DIR/bin/cargo-zigbuild" ] && [ "$(cat "$STAMP" 2>/dev/null)" = "${PINS[*]}" ]; then
    echo "darwin toolchain already installed (${PINS[*]} in $DIR)"
    exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "installing ${PINS[*]} into $DIR"
$SUDO python3 -m venv "$DIR"
$SUDO "$DIR/bin/python" -m pip install --disable-pip-version-check -q "${PINS[@]}"
echo "${PINS[*]}" | $SUDO tee "$STAMP" >/dev/null
