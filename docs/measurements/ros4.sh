#!/usr/bin/env bash
# A four-stage Rosenbrock method in place of Rodas4's six stages: Hairer and Wanner's L-stable
# ROS4 (order 4, embedded order 3, three evaluations of f and four solves a step against Rodas4's
# five and six), on Rodas4's Jacobian, reduced matrices and step control. ros4.patch is the
# experiment (an environment variable FP_ROS4 read in every step, not part of the FMU; the dense
# output for locating switches linear, as ROS4 has none of its own), applied to a temporary
# worktree of tree 2197e24 (the tree it was written for). solver_probe's `compare` prints
# accepted/rejected steps, the wall time of the simulation loop and max |φ − φ_ref| over the first
# second against DOPRI5 at 1e-9, which the patch leaves alone; the same probe runs both methods.
#   docs/measurements/ros4.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/patched_probe.sh" 2197e24 ros4.patch ros4
for n in 10 50; do
    echo "n_masses = $n, Rodas4: $("$PROBE" compare "$n" 1 1,2 1e-9,1e-4 | tail -1)"
    echo "n_masses = $n, ROS4:   $(FP_ROS4=1 "$PROBE" compare "$n" 1 1,2 1e-9,1e-4 | tail -1)"
done
