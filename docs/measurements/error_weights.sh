#!/usr/bin/env bash
# Absolute-tolerance weights from the model description's nominals (atol_i = tol × nominal_i,
# the FMI convention of a master's Model Exchange solver) against the FMU's uniform atol = tol:
# the FMU's solver with the mass velocities' and ω's absolute tolerance times V (V = 1: the FMU
# as it is; the description declares nominal 10 for both), other states times 1.
# error_weights.patch is the experiment (an environment variable FP_VEL_NOMINAL = V read by
# Simulation::new, not part of the FMU), applied to a temporary worktree of tree 5ff6451 (the tree it was written for); solver_probe's
# `compare` prints accepted/rejected steps and max |φ − φ_ref| against Rodas4 at 1e-6 (wall
# times are not comparable: the patch reads the weights under a lock in every step).
#   docs/measurements/error_weights.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/patched_probe.sh" 5ff6451 error_weights.patch error-weights
for n in 10 30 50; do
    for v in 1 3 10; do
        out="$(FP_VEL_NOMINAL=$v "$PROBE" compare "$n" 1 2,1,2 1e-6,1e-4,1e-4)"
        echo "n_masses = $n, V = $v: $(tail -2 <<<"$out" | tr '\n' ';')"
    done
done
