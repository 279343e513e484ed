"""The fibre law's push and what clamping it changes, on the default case (10 s, 5 Hz, 1 ms).

Run from the repository root: .venv/bin/python docs/measurements/clamp_force.py (after
`cargo run --release -p fmu-build` and its `--n-masses 0` variant). Prints, for 10 masses and
massless fibres, with eq. 2 as in the paper and with `clamp_force`: the most negative force of
either fibre at D (a push), the peak force, max and min of φ. The recorded output:
docs/measurements/clamp-force.md.
"""

import numpy as np
from fmpy import simulate_fmu

for label, fmu in (("10 masses", "target/fmu/FibrePendulum.fmu"), ("massless", "target/fmu/FibrePendulum_massless.fmu")):
    for clamp in (False, True):
        r = simulate_fmu(fmu, stop_time=10.0, output_interval=1e-3, start_values={"clamp_force": clamp},
                         output=["phi", "F_v1", "F_v2"])
        f = np.concatenate([r["F_v1"], r["F_v2"]])
        print(f"{label}, clamp_force {clamp}: min F {f.min():.3g} N, peak F {f.max():.4g} N, "
              f"max phi {np.degrees(r['phi'].max()):.3f} deg, min phi {np.degrees(r['phi'].min()):.3f} deg", flush=True)
