#!/usr/bin/env python3
"""Work-precision study of the point-mass model: error of phi against CPU time.

For each case (n_masses, fibre mass m_v) and each method at rtol = atol =
tol, two errors over each window (t <= 1 s, and t <= t_end: 10 s in the full
grid) of the 1 ms samples: the trajectory error max |phi - phi_ref| and the
error of the peak, |max |phi| - max |phi_ref||, against a reference:
the FMU with DOPRI5 (solver = 1) at 1e-10, checked against the FMU with
Rodas4 (solver = 2) at 1e-10 (their difference is printed and stored: the
reference is only as good as that agreement). CPU time is the process time
of the timed part (one thread for everything).

Methods:
  dopri5, rodas4               the FMU through fmpy, solver = 1, 2,
                               stopping at every 1 ms communication point
  rkc, ros2w                   the candidates solver = 3, 4: only with the
                               FMU of commit af22eed (--fmu), which has them
  cvode                        SUNDIALS CVODE BDF, banded direct solver,
                               numba RHS (benches/point_mass_numba.py)
  lsoda                        ODEPACK LSODA (scipy odeint), banded
                               finite-difference Jacobian, numba RHS
  radau                        scipy solve_ivp Radau (order 5), Jacobian by
                               finite differences on the band's sparsity,
                               numba RHS

Budget: a method's tighter tolerances are skipped for a case once one of its
runs took more than --max-run CPU seconds (slower methods would only get
slower). The default is the reduced grid (t_end = 1 s); --full runs the
issue's grid (t_end = 10 s, both windows), which takes hours on a shared
2-core machine.

    python benches/work_precision.py                      # reduced grid
    python benches/work_precision.py --full               # the full grid
    python benches/work_precision.py --cases 10:0.017783 --methods dopri5 rodas4
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from ctypes import c_double, c_uint  # noqa: E402
from dataclasses import dataclass  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "benches"))

import numpy as np  # noqa: E402

import reference_point_mass as ref  # noqa: E402
from compare import DEFAULT_FMU, FmuRunner  # noqa: E402

STEEL, HEAVIEST = 0.017783, 1.269  # fibre masses of the paper [kg]
FMU_SOLVERS = {"dopri5": 1, "rodas4": 2, "rkc": 3, "ros2w": 4}  # 3, 4: the FMU of af22eed only
METHODS = (*FMU_SOLVERS, "cvode", "lsoda", "radau")
TOLERANCES = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)
STEP = 1e-3
EARLY = 1.0
REFERENCE_TOL = 1e-10


@dataclass(frozen=True)
class Case:
    n_masses: int
    m_v: float
    t_end: float

    @property
    def params(self) -> ref.Params:
        return ref.Params(n_masses=self.n_masses, m_v=self.m_v)

    @property
    def t_eval(self) -> np.ndarray:
        return np.arange(round(self.t_end / STEP) + 1) * STEP

    @property
    def label(self) -> str:
        return f"n_masses = {self.n_masses}, m_v = {self.m_v:g} kg"


def cpu_timed(run):
    """(result, CPU seconds) of run()."""
    start = time.process_time()
    result = run()
    return result, time.process_time() - start


# ---------------------------------------------------------------- FMU


class Fmu(FmuRunner):
    def phi(self, case: Case, tol: float, solver: int) -> np.ndarray:
        from fmpy.fmi2 import FMU2Slave

        fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="work_precision",
        )
        fmu.instantiate(callbacks=self.callbacks, loggingOn=False)
        fmu.setInteger([self.vrs["n_masses"], self.vrs["solver"]], [case.n_masses, solver])
        fmu.setReal([self.vrs["m_v"]], [case.m_v])
        vr = (c_uint * 1)(self.vrs["phi"])
        value = (c_double * 1)()
        steps = round(case.t_end / STEP)
        phi = np.empty(steps + 1)
        fmu.setupExperiment(tolerance=tol, startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.fmi2GetReal(fmu.component, vr, 1, value)
        phi[0] = value[0]
        for k in range(steps):
            status = fmu.fmi2DoStep(fmu.component, k * STEP, STEP, 1)
            if status != 0:
                raise RuntimeError(f"fmi2DoStep returned {status} at t = {k * STEP}")
            fmu.fmi2GetReal(fmu.component, vr, 1, value)
            phi[k + 1] = value[0]
        fmu.terminate()
        fmu.freeInstance()
        return phi


# ---------------------------------------------------------------- Python peers


def numba_rhs(case: Case):
    """f(t, y) -> dy with the compiled RHS (compiled and checked here)."""
    import point_mass_numba as pmn

    mismatch = pmn.check_against_reference(case.params)
    if mismatch > 1e-12:
        raise RuntimeError(f"numba RHS differs from the numpy reference by {mismatch:.2e}")
    values = pmn.pack_params(case.params)
    userdata = (values,)

    def f(t, y):
        dy = np.empty_like(y)
        pmn.rhs(t, y, dy, userdata)
        return dy

    return f


def run_cvode(case: Case, tol: float) -> np.ndarray:
    import point_mass_numba as pmn
    from sksundae.cvode import CVODE

    values = pmn.pack_params(case.params)
    lband, uband = ref.jacobian_bandwidth(case.n_masses)
    solver = CVODE(
        pmn.rhs,
        userdata=(values,),
        method="BDF",
        rtol=tol,
        atol=tol,
        linsolver="band",
        lband=lband,
        uband=uband,
        max_num_steps=10_000_000,
    )
    sol = solver.solve(case.t_eval, ref.PointMassModel(case.params).initial_state())
    if not sol.success:
        raise RuntimeError(f"CVODE failed: {sol.message}")
    return sol.y[:, 4 * case.n_masses]


def run_lsoda(case: Case, tol: float, f) -> np.ndarray:
    from scipy.integrate import odeint

    lband, uband = ref.jacobian_bandwidth(case.n_masses)
    y, info = odeint(
        lambda y, t: f(t, y),
        ref.PointMassModel(case.params).initial_state(),
        case.t_eval,
        rtol=tol,
        atol=tol,
        ml=lband,
        mu=uband,
        mxstep=10_000_000,
        full_output=True,
    )
    if info["message"] != "Integration successful.":
        raise RuntimeError(f"LSODA failed: {info['message']}")
    return y[:, 4 * case.n_masses]


def run_radau(case: Case, tol: float, f) -> np.ndarray:
    from scipy.integrate import solve_ivp
    from scipy.sparse import diags

    n = case.params.n_states
    lband, uband = ref.jacobian_bandwidth(case.n_masses)
    sparsity = diags([np.ones(n - abs(k)) for k in range(-lband, uband + 1)], list(range(-lband, uband + 1)))
    sol = solve_ivp(
        f,
        (0.0, case.t_end),
        ref.PointMassModel(case.params).initial_state(),
        method="Radau",
        t_eval=case.t_eval,
        rtol=tol,
        atol=tol,
        jac_sparsity=sparsity,
    )
    if sol.status != 0:
        raise RuntimeError(f"Radau failed: {sol.message}")
    return sol.y[4 * case.n_masses]


# ---------------------------------------------------------------- study


def errors(phi: np.ndarray, reference: np.ndarray) -> dict[str, float]:
    """Trajectory error max |phi - ref| and peak error |max |phi| - max
    |ref|| over t <= EARLY and over the whole run."""
    k = round(EARLY / STEP) + 1
    d = np.abs(phi - reference)
    peak = lambda a, b: float(abs(np.abs(a).max() - np.abs(b).max()))  # noqa: E731
    return {
        "error_1s": float(d[:k].max()),
        "error_all": float(d.max()),
        "peak_error_1s": peak(phi[:k], reference[:k]),
        "peak_error_all": peak(phi, reference),
    }


def describe(e: dict[str, float]) -> str:
    return (
        f"error {e['error_1s']:.2e} (t <= 1 s), {e['error_all']:.2e}; "
        f"peak error {e['peak_error_1s']:.2e}, {e['peak_error_all']:.2e}"
    )


def study_case(case: Case, fmu: Fmu, methods: list[str], tolerances: list[float], max_run: float) -> dict:
    print(f"\n{case.label}, {case.t_end:g} s", flush=True)
    reference = fmu.phi(case, REFERENCE_TOL, FMU_SOLVERS["dopri5"])
    check = fmu.phi(case, REFERENCE_TOL, FMU_SOLVERS["rodas4"])
    agreement = errors(check, reference)
    print(f"reference DOPRI5 vs Rodas4 at {REFERENCE_TOL:g}: {describe(agreement)}")
    f = numba_rhs(case) if {"lsoda", "radau"} & set(methods) else None
    if "cvode" in methods:
        short = Case(case.n_masses, case.m_v, 10 * STEP)
        run_cvode(short, 1e-4)  # compile
    runners = {
        "cvode": lambda tol: run_cvode(case, tol),
        "lsoda": lambda tol: run_lsoda(case, tol, f),
        "radau": lambda tol: run_radau(case, tol, f),
    }
    for name, solver in FMU_SOLVERS.items():
        runners[name] = lambda tol, solver=solver: fmu.phi(case, tol, solver)
    rows = []
    for method in methods:
        for tol in tolerances:
            try:
                phi, cpu = cpu_timed(lambda: runners[method](tol))
            except Exception as e:  # noqa: BLE001: a failed run is a result
                print(f"  {method:7s} tol {tol:.0e}: failed: {e}", flush=True)
                rows.append({"method": method, "tol": tol, "failed": str(e)})
                break
            e = errors(phi, reference)
            rows.append({"method": method, "tol": tol, "cpu": cpu, **e})
            print(f"  {method:7s} tol {tol:.0e}: {cpu:8.3f} s CPU, {describe(e)}", flush=True)
            if cpu > max_run:
                break
    return {
        "n_masses": case.n_masses,
        "m_v": case.m_v,
        "t_end": case.t_end,
        "reference_agreement": agreement,
        "runs": rows,
    }


def plot(results: list[dict], path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    windows = [("error_1s", "max |phi - phi_ref|, t <= 1 s")]
    if any(r["t_end"] > EARLY for r in results):
        windows += [("error_all", "max |phi - phi_ref|, whole run"), ("peak_error_all", "peak error, whole run")]
    fig, axes = plt.subplots(
        len(results), len(windows), figsize=(6 * len(windows), 4 * len(results)), squeeze=False
    )
    markers = dict(zip(METHODS, "osD^vx+"))
    for row, result in zip(axes, results):
        for ax, (key, window) in zip(row, windows):
            for method in METHODS:
                runs = [r for r in result["runs"] if r["method"] == method and "cpu" in r]
                if not runs:
                    continue
                ax.loglog(
                    [max(r[key], 1e-13) for r in runs],
                    [r["cpu"] for r in runs],
                    marker=markers[method],
                    label=method,
                )
                for r in runs:
                    ax.annotate(f"{r['tol']:.0e}", (max(r[key], 1e-13), r["cpu"]), fontsize=6)
            ax.set_title(
                f"n_masses = {result['n_masses']}, m_v = {result['m_v']:g} kg, "
                f"{result['t_end']:g} s",
                fontsize=9,
            )
            ax.set_xlabel(f"{window} [rad]")
            ax.set_ylabel("CPU time [s]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def markdown(results: list[dict]) -> str:
    """One table per case: CPU time and errors of every run."""
    out = []
    for result in results:
        agree = result["reference_agreement"]
        out.append(
            f"{result['n_masses']} masses, m_v = {result['m_v']:g} kg, {result['t_end']:g} s "
            f"(reference DOPRI5 vs Rodas4 at {REFERENCE_TOL:g}: {agree['error_1s']:.1e} rad over t <= 1 s, "
            f"peak {agree['peak_error_all']:.1e} rad)\n"
        )
        out.append("| method | tol | CPU [s] | max abs(phi - ref), t <= 1 s | peak error, whole run |")
        out.append("|---|---|---|---|---|")
        for r in result["runs"]:
            if "cpu" in r:
                out.append(
                    f"| {r['method']} | {r['tol']:.0e} | {r['cpu']:.3g} | {r['error_1s']:.2e} | {r['peak_error_all']:.2e} |"
                )
            else:
                out.append(f"| {r['method']} | {r['tol']:.0e} | failed: {r['failed'][:60]} | | |")
        out.append("")
    return "\n".join(out)


def parse_case(text: str) -> tuple[int, float]:
    n, m_v = text.split(":")
    return int(n), float(m_v)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=pathlib.Path, default=DEFAULT_FMU)
    parser.add_argument("--full", action="store_true", help="the issue's grid: 10 s, all cases")
    parser.add_argument(
        "--cases",
        nargs="+",
        type=parse_case,
        help="n_masses:m_v pairs (default: 10 and 40 masses, steel and the heaviest fibres)",
    )
    parser.add_argument("--t-end", type=float, help="simulated time [s] (default 1, --full 10)")
    parser.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    parser.add_argument("--tolerances", nargs="+", type=float, default=list(TOLERANCES))
    parser.add_argument(
        "--max-run", type=float, default=30.0, help="CPU seconds after which a method's tighter tolerances are skipped"
    )
    parser.add_argument("--json", type=pathlib.Path, default=ROOT / "target" / "work_precision.json")
    parser.add_argument("--table", type=pathlib.Path, help="print the tables of this JSON result and exit")
    parser.add_argument("--figure", type=pathlib.Path, default=ROOT / "target" / "work_precision.png")
    args = parser.parse_args(argv)
    if args.table:
        print(markdown(json.loads(args.table.read_text())))
        return 0
    t_end = args.t_end or (10.0 if args.full else 1.0)
    pairs = args.cases or [(10, STEEL), (10, HEAVIEST), (40, STEEL), (40, HEAVIEST)]
    if args.full:
        args.max_run = float("inf")
    fmu = Fmu(args.fmu)
    results = []
    for n, m_v in pairs:
        results.append(study_case(Case(n, m_v, t_end), fmu, args.methods, args.tolerances, args.max_run))
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(results, indent=1))
        plot(results, args.figure)
    print()
    print(markdown(results))
    print(f"wrote {args.json} and {args.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
