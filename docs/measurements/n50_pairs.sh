#!/usr/bin/env bash
# 10 s of n_masses = 50 at 1e-4 (automatic method: Rodas4), two builds of examples/solver_probe
# run in turn RUNS times (A B A B ...), so that both see the same load; prints each pair's wall
# times of the simulation loop and A/B, then the median and the spread of the ratios.
#   docs/measurements/n50_pairs.sh PROBE_A PROBE_B [RUNS]
set -euo pipefail
a=$1 b=$2 runs=${3:-5}
seconds() { "$1" one 50 10 0 1e-4 | sed 's/.*: \([0-9.]*\) s,.*/\1/'; }
ratios=()
for i in $(seq "$runs"); do
    ta=$(seconds "$a"); tb=$(seconds "$b")
    r=$(python3 -c "print(f'{$ta/$tb:.3f}')")
    ratios+=("$r")
    echo "pair $i: A $ta s, B $tb s, A/B $r"
done
python3 -c "import statistics as s, sys; r = [float(x) for x in sys.argv[1:]]; print(f'A/B median {s.median(r):.3f}, spread {min(r):.3f}-{max(r):.3f}')" "${ratios[@]}"
