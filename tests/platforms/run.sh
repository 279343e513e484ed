#!/usr/bin/env bash
# The FMU's foreign binaries: installs the cross toolchains (.ci/cross-toolchains.sh, apt), builds
# with fmu-build --platforms the FMI 2.0 multi-platform FMU (binaries/linux64 + binaries/win64 +
# binaries/darwin64, a universal arm64/x86_64 file) with the FMI 3.0 one beside it
# (binaries/x86_64-linux, x86_64-windows, aarch64-linux, aarch64-darwin, x86_64-darwin), and the
# FMI 2.0 aarch64 Linux FMU, then runs tests/platforms/test_platforms.py: a C driver per platform and FMI
# version (driver.c, driver3.c) loads each binary (Windows under Wine, aarch64 under QEMU) and its
# results are compared with x86_64 Linux's; and tests/platforms/test_darwin.py, which reads the macOS
# binaries with LIEF (nothing here runs a Mach-O: exports, install name, minimum macOS, code
# signature, linked libraries) and runs fmpy validate and fmutool -check on the multi-platform FMUs.
# The cross-built libraries stay in <target>/cross (cargo's own cache: a second run rebuilds only
# what changed), the Wine prefix in <target>/wine-prefix. In a target directory that has neither
# yet (a new clone, as CI's), both are links into a cache of the machine, $FIBRE_PENDULUM_CACHE
# (default ~/.cache/fibre-pendulum), so that another clone reuses the std that -Zbuild-std built
# for Windows and macOS (minutes; cargo's fingerprints still rebuild whatever changed, and this clone's own
# crates, whose identity is their path) and the Wine prefix; a new machine builds everything.
# Usage: tests/platforms/run.sh [PYTHON]   (default: .venv/bin/python, with fmpy, numpy, pytest)
#        tests/platforms/run.sh --build        the toolchains and the FMUs only
#        tests/platforms/run.sh --test [PYTHON]   the tests only, on FMUs built before
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
PHASES="build test"
case "${1:-}" in
    --build) PHASES="build"; shift ;;
    --test) PHASES="test"; shift ;;
esac
PYTHON="${1:-$ROOT/.venv/bin/python}"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
OUT="$TARGET/fmu/platforms"
CACHE="${FIBRE_PENDULUM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/fibre-pendulum}"

mkdir -p "$TARGET"
for dir in cross wine-prefix; do
    if [ ! -e "$TARGET/$dir" ] && [ ! -L "$TARGET/$dir" ]; then
        mkdir -p "$CACHE/$dir"
        ln -s "$CACHE/$dir" "$TARGET/$dir"
        echo "$TARGET/$dir -> $CACHE/$dir (the machine's cache)"
    fi
done

if [[ " $PHASES " == *" build "* ]]; then
    "$ROOT/.ci/cross-toolchains.sh"
    cargo run --release -p fmu-build -- --platforms all --no-run --out "$OUT/FibrePendulum.fmu"
    cargo run --release -p fmu-build -- --platforms aarch64-linux --out "$OUT/FibrePendulum_aarch64-linux.fmu"
fi
if [[ " $PHASES " == *" test "* ]]; then
    # -s: the tests print the measured deviations of the foreign binaries.
    "$PYTHON" -m pytest tests/platforms -q -s -p no:cacheprovider
fi
