#!/usr/bin/env bash
# Where the CPU time of the FMU's solver goes (perf's cpu-clock samples by function, self time):
# the default case (10 masses, automatic solver = DOPRI5, tolerance 1e-4, 3 simulated seconds)
# and n_masses = 50 (automatic = Rodas4, 0.3 simulated seconds), both through
# examples/solver_probe (`cargo build --release --example solver_probe` first). Sampling: the
# shares vary by a few percent between runs.
#   docs/measurements/profile.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PROBE="$ROOT/target/release/examples/solver_probe"
DATA="$(mktemp)"
trap 'rm -f "$DATA"' EXIT
for run in "10 3" "50 0.3"; do
    set -- $run
    echo "n_masses = $1, $2 s, solver 0, tolerance 1e-4:"
    perf record -q -e cpu-clock -o "$DATA" "$PROBE" one "$1" "$2" 0 1e-4 >/dev/null 2>&1
    perf report -i "$DATA" --no-children --stdio 2>/dev/null | grep -E '^ +[0-9]+\.[0-9]+%' | head -8 |
        awk '{ printf "  %7s  %s\n", $1, $5 }'
done
