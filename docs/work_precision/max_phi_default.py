"""Max phi of the default case (10 s, 1 ms samples): the FMU at its default tolerance, and
DOPRI5 and Rodas4 at 1e-8. Run from the repository root with .venv/bin/python; the recorded
result: docs/measurements/max-phi-default.md."""
import time, numpy as np
from fmpy import simulate_fmu
fmu = "target/fmu/FibrePendulum.fmu"  # cargo run --release -p fmu-build
for solver, tol in ((0, 1e-4), (1, 1e-8), (2, 1e-8)):
    t = time.process_time()
    r = simulate_fmu(fmu, start_values={"solver": solver}, relative_tolerance=tol, output_interval=1e-3, stop_time=10.0, output=["phi"])
    print(f"solver {solver} tol {tol:g}: max|phi| {np.max(np.abs(r['phi'])):.6f} rad, max phi {np.max(r['phi']):.6f}, CPU {time.process_time()-t:.2f} s", flush=True)
