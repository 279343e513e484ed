#!/usr/bin/env bash
# The cost of point-mass fibres against n_masses, two builds of examples/solver_probe side by side
# (alternating, so both see the same load): the first simulated second for n = 0..50, then 10 s of
# n = 50, then the accuracy of n = 50 at 1e-4 against Rodas4 at 1e-8 and DOPRI5 at 1e-9 (the
# first probe only). solver_probe prints the wall time of its simulation loop.
#   docs/measurements/n50_cost.sh PROBE_A PROBE_B
set -euo pipefail
for n in 0 10 20 30 40 50; do
    for probe in "$@"; do echo "$probe n=$n: $("$probe" one "$n" 1 0 1e-4)"; done
done
for probe in "$@"; do echo "$probe n=50, 10 s: $("$probe" one 50 10 0 1e-4)"; done
"$1" compare 50 1 2,1,0 1e-8,1e-9,1e-4
