#!/usr/bin/env bash
# Installs (from Debian bookworm's packages, with apt) what building and testing the FMU's
# foreign binaries needs; does nothing for what is already there. Run as root, or with sudo.
#   win64 (x86_64-pc-windows-gnu): Debian's Rust 1.96 with its std source (rustc-web cargo-web
#       rust-web-src: std is rebuilt with -Zbuild-std, since no Windows std of this Rust is
#       packaged), the MinGW-w64 linker and C compiler, and Wine to run the test driver.
#   aarch64 (aarch64-unknown-linux-gnu): the same Rust with Debian's arm64 std (multiarch: adds
#       the arm64 architecture to dpkg, which also brings libc6 to the version of the arm64 one),
#       the cross gcc with the arm64 glibc (libc6-dev-arm64-cross, also the loader QEMU runs the
#       driver against) and qemu-user.
#   darwin (aarch64-apple-darwin, x86_64-apple-darwin): the same Rust, std rebuilt, linked by Zig
#       through cargo-zigbuild (both from PyPI: .ci/darwin-toolchain.sh, called at the end), and
#       llvm-lipo-14 (llvm-14) for the universal FMI 2.0 library.
# rustc-web installs /usr/bin/rustc and /usr/bin/cargo; a rustup toolchain in ~/.cargo/bin stays
# first on PATH, and fmu-build calls Debian's by their full path only for foreign platforms.
# Usage: .ci/cross-toolchains.sh [WHAT:PACKAGE ...]   further packages to install in the same apt
#   run, each with the command or file that shows it is there (tests/run: libtbb12, valgrind).
set -euo pipefail

# command (or file) that shows a package is there -> the package that brings it
need=(
    /usr/bin/rustc:rustc-web
    /usr/bin/cargo:cargo-web
    /usr/lib/rustlib/src/rust/library/std/Cargo.toml:rust-web-src
    x86_64-w64-mingw32-gcc-posix:gcc-mingw-w64-x86-64-posix
    x86_64-w64-mingw32-objdump:binutils-mingw-w64-x86-64
    wine:wine
    /usr/lib/wine/wine64:wine64
    aarch64-linux-gnu-gcc:gcc-aarch64-linux-gnu
    /usr/aarch64-linux-gnu/lib/libc.so.6:libc6-dev-arm64-cross
    /usr/lib/rustlib/aarch64-unknown-linux-gnu/lib:libstd-rust-web-dev:arm64
    qemu-aarch64:qemu-user
    llvm-lipo-14:llvm-14
    "$@"
)
darwin="$(dirname "${BASH_SOURCE[0]}")/darwin-toolchain.sh"

missing=()
for entry in "${need[@]}"; do
    what="${entry%%:*}"
    package="${entry#*:}"
    if [[ "$what" == /* ]]; then
        [ -e "$what" ] || missing+=("$package")
    else
        command -v "$what" >/dev/null 2>&1 || missing+=("$package")
    fi
done

if [ "${#missing[@]}" -eq 0 ]; then
    echo "cross toolchains${1:+ and ${*#*:}} already installed"
    exec "$darwin"
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "installing: ${missing[*]}"
if [[ " ${missing[*]} " == *":arm64 "* ]] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
    $SUDO dpkg --add-architecture arm64
fi
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
exec "$darwin"
