"""The physical preload F_pre (static tension F of each fibre) at the paper's quoted values:
max |phi| over 10 s against the excitation frequency, default point-mass model (10 masses of
steel, x0 = 0.02 m, tol 1e-4, 1 ms), on a 0.5 Hz grid over 1-8 Hz.

Run from the repository root: .venv/bin/python docs/measurements/preload_physical.py. Prints per
F_pre the frequency of the largest max |phi|, that value, and whether any run passed 90 deg.
The recorded output: docs/measurements/preload-physical.md.
"""

import numpy as np
from fmpy import simulate_fmu

FREQS = np.arange(1.0, 8.0 + 1e-9, 0.5)
for f_pre in (165.0, 661.0, 1033.0, 1099.0):
    peaks = []
    for f in FREQS:
        r = simulate_fmu("target/fmu/FibrePendulum.fmu", stop_time=10.0, output_interval=1e-3,
                         start_values={"F_pre": f_pre, "f": float(f)}, output=["phi"])
        peaks.append(np.degrees(np.max(np.abs(r["phi"]))))
    k = int(np.argmax(peaks))
    print(f"F_pre = {f_pre:g} N: largest max|phi| {peaks[k]:.1f} deg at {FREQS[k]:g} Hz; "
          f"any > 90 deg: {any(p > 90 for p in peaks)}; "
          + ", ".join(f"{f:g}: {p:.1f}" for f, p in zip(FREQS, peaks)), flush=True)
