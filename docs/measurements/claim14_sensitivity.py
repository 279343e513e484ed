"""max |phi| over 10 s at x0 = 0.02 m, 37 and 40 Hz (claim 14's window), at three tolerances,
for each FMU given: whether the report's 1e-4 runs there are converged.

    python docs/measurements/claim14_sensitivity.py A.fmu [B.fmu ...]
"""

import sys

import numpy as np
from fmpy import simulate_fmu


def main() -> None:
    for fmu in sys.argv[1:]:
        for tol in (1e-4, 1e-6, 1e-8):
            for f in (37.0, 40.0):
                r = simulate_fmu(fmu, stop_time=10.0, output_interval=1e-3, relative_tolerance=tol,
                                 start_values={"f": f, "x0": 0.02}, output=["phi"])
                print(f"{fmu}  tol {tol:g}  f {f:g} Hz  max|phi| {np.degrees(np.max(np.abs(r['phi']))):.3f} deg",
                      flush=True)


if __name__ == "__main__":
    main()
