#!/usr/bin/env bash
# Where DOPRI5 and Rodas4 cost the same: the first simulated second of the steel fibres
# (`examples/solver_probe one N 1 SOLVER TOL`, the wall time of its simulation loop) for
# n_masses around the crossover at each tolerance, the two methods alternating, five runs
# each; prints the medians and DOPRI5's time over Rodas4's (above 1: Rodas4 is faster).
# CASES ("TOL:N N ..." each) replace the default list.
#   docs/measurements/method_crossover.sh PROBE [CASES...]
set -euo pipefail
probe=$1
shift
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=("1e-3:6 7 8 10" "1e-4:10 11 12 13 14 16" "1e-5:16 17 18 19 20 22" "1e-6:24 26 28 30 32 36")
seconds() { "$probe" one "$1" 1 "$2" "$3" | sed 's/.*: \([0-9.]*\) s,.*/\1/'; }
median() { printf '%s\n' "$@" | sort -g | sed -n 3p; }
for case in "${cases[@]}"; do
    tol=${case%%:*}
    for n in ${case#*:}; do
        d=(); r=()
        for _ in 1 2 3 4 5; do d+=("$(seconds "$n" 1 "$tol")"); r+=("$(seconds "$n" 2 "$tol")"); done
        dm=$(median "${d[@]}"); rm=$(median "${r[@]}")
        echo "tol $tol n $n: DOPRI5 $dm s, Rodas4 $rm s, ratio $(python3 -c "print(f'{$dm/$rm:.2f}')")"
    done
done
