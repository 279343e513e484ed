# Sourced by the experiments that change the solver (error_weights.sh, ros4.sh):
#   source docs/measurements/patched_probe.sh COMMIT PATCH NAME
# checks COMMIT out into a temporary worktree (removed when the calling script exits), applies
# docs/measurements/PATCH to it, builds its examples/solver_probe into target/NAME and sets PROBE
# to that binary and ROOT to the repository root.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TREE="$(mktemp -d)"
trap 'git -C "$ROOT" worktree remove --force "$TREE"' EXIT
git -C "$ROOT" worktree add --detach "$TREE" "$1" >/dev/null
git -C "$TREE" apply "$ROOT/docs/measurements/$2"
CARGO_TARGET_DIR="$ROOT/target/$3" cargo build --release --example solver_probe \
    --manifest-path "$TREE/Cargo.toml"
PROBE="$ROOT/target/$3/release/examples/solver_probe"
