"""Model Exchange under fmpy's CVODE against Co-Simulation at tol 1e-8 or 1e-10 (1 ms output points).

Run from the repository root: .venv/bin/python docs/measurements/me_against_cs.py
(after `cargo run --release -p fmu-build` and its `--n-masses 0` variant). Prints, per case and
rtol, max |dphi| and max |dF_v1|, |dF_v2| over the window, and the number of segment switches
Model Exchange made (the FMU's event messages: "N fibre segment(s) switched"). The recorded
output: docs/measurements/me-against-cs.md.
"""

import re

import numpy as np
from fmpy import simulate_fmu

STEP = 1e-3


def run(fmu, fmi_type, tol, stop, start_values=None):
    switched = [0]

    def logger(_env, _name, _status, category, message):
        m = re.search(rb"(\d+) fibre segment\(s\) switched", message)
        if m:
            switched[0] += int(m.group(1))

    me = {"solver": "CVode", "record_events": False} if fmi_type == "ModelExchange" else {}
    r = simulate_fmu(fmu, fmi_type=fmi_type, stop_time=stop, output_interval=STEP, relative_tolerance=tol,
                     output=["phi", "F_v1", "F_v2"], debug_logging=fmi_type == "ModelExchange",
                     logger=logger, start_values=start_values or {}, **me)
    return r, switched[0]


for label, fmu, stop, tol_cs, rtols in (
    ("massless", "target/fmu/FibrePendulum_massless.fmu", 2.0, 1e-8, (1e-6, 1e-7)),
    ("10 masses", "target/fmu/FibrePendulum.fmu", 1.0, 1e-8, (1e-6, 3e-7, 1e-7, 1e-8)),
    ("10 masses", "target/fmu/FibrePendulum.fmu", 2.0, 1e-10, (1e-6, 1e-8, 1e-9)),
):
    cs, _ = run(fmu, "CoSimulation", tol_cs, stop)
    if tol_cs == 1e-10:
        rodas4, _ = run(fmu, "CoSimulation", tol_cs, stop, {"solver": 2})
        print(f"{label}, 0-{stop:g} s, CS tol 1e-10: DOPRI5 vs Rodas4 max|dphi| "
              f"{np.max(np.abs(cs['phi'] - rodas4['phi'])):.2e} rad", flush=True)
    for rtol in rtols:
        me, switches = run(fmu, "ModelExchange", rtol, stop)
        d = {k: np.max(np.abs(me[k] - cs[k])) for k in ("phi", "F_v1", "F_v2")}
        print(f"{label}, 0-{stop:g} s, ME rtol {rtol:g} vs CS tol {tol_cs:g}: max|dphi| {d['phi']:.2e} rad, "
              f"max|dF_v1| {d['F_v1']:.3g} N, max|dF_v2| {d['F_v2']:.3g} N, {switches} segment switches in ME",
              flush=True)
