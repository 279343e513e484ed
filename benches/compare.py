#!/usr/bin/env python3
"""Times the FMU against two Python peers on the same case.

Case (defaults): steel fibres, n_masses = 10 per fibre, f = 5 Hz, x0 = 0.02 m,
10 s from rest, rtol = atol = 1e-4, phi sampled every 1 ms.

  fmu    the FMU through fmpy's FMU2Slave: setup, initialization and 10 000
         fmi2DoStep + fmi2GetReal(phi) are timed ("sim"); loading the
         library, instantiation, termination and freeing are timed apart
         ("total" includes them).  RHS evaluations from the FMU's logEvents
         message at fmi2Terminate.
  lsoda  scipy solve_ivp(method="LSODA") with the plain numpy RHS of
         tests/python/reference_point_mass.py (dense Jacobian by finite
         differences, as solve_ivp does it without jac/lband/uband).
  cvode  SUNDIALS CVODE BDF (scikit-sundae) with the banded direct solver
         (bandwidths of the chain-ordered state, lower 7 / upper 5 for
         n >= 2) and the numba RHS of benches/point_mass_numba.py; numba's
         compilation is excluded by a warm-up call.

The peers integrate freely and interpolate at the 1 ms samples; the FMU stops
at every communication point, as a co-simulation slave must.  Everything runs
on one thread (BLAS/OpenMP/numba threads = 1).

    python benches/compare.py                    # the default case
    python benches/compare.py --quick            # 0.5 s, one run each: a smoke test
    python benches/compare.py --n-masses 40 --freq 3 --repeats 5
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import pathlib  # noqa: E402
import re  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from ctypes import byref, c_double, c_uint  # noqa: E402
from dataclasses import asdict, dataclass, field  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "benches"))

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import reference_point_mass as ref  # noqa: E402

DEFAULT_FMU = ROOT / "target" / "fmu" / "FibrePendulum.fmu"
PEERS = ("fmu", "lsoda", "cvode")


@dataclass
class Case:
    n_masses: int = 10
    freq: float = 5.0
    t_end: float = 10.0
    step: float = 1e-3
    tol: float = 1e-4

    @property
    def params(self) -> ref.Params:
        return ref.Params(n_masses=self.n_masses, f=self.freq)

    @property
    def t_eval(self) -> np.ndarray:
        return np.arange(round(self.t_end / self.step) + 1) * self.step


@dataclass
class Run:
    """One timed run of one peer."""

    wall: float  # the timed part [s]
    cpu: float  # CPU time of the process in the timed part [s]
    phi: np.ndarray = field(repr=False)
    rhs_evals: int | None = None
    total: float | None = None  # incl. load/instantiate/free (FMU)


@dataclass
class Summary:
    peer: str
    repeats: int
    wall_median: float
    cpu_median: float
    wall_min: float
    wall_max: float
    total_median: float | None
    max_phi: float
    rhs_evals: int | None
    phi: np.ndarray = field(repr=False)


class Timer:
    """Wall and process CPU time between start() and stop(): on a shared
    machine the CPU time shows how much of the wall time was waiting."""

    def start(self) -> Timer:
        self._wall, self._cpu = time.perf_counter(), time.process_time()
        return self

    def stop(self) -> None:
        self.wall = time.perf_counter() - self._wall
        self.cpu = time.process_time() - self._cpu


# ---------------------------------------------------------------- FMU


class FmuRunner:
    """Extracts the FMU once; each run loads, instantiates and frees it."""

    def __init__(self, fmu_path: pathlib.Path):
        from fmpy import extract, read_model_description

        if not fmu_path.is_file():
            raise SystemExit(
                f"{fmu_path} not found: build it with `cargo run --release -p fmu-build` "
                "or pass --fmu"
            )
        self.md = read_model_description(str(fmu_path))
        self.unzip_dir = extract(str(fmu_path))
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages: list[str] = []
        self.callbacks = self._callbacks()

    def _callbacks(self):
        from fmpy import calloc, free
        from fmpy.fmi2 import (
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )
        from fmpy.logging import addLoggerProxy

        def logger(_env, _name, _status, _category, message):
            self.messages.append(message.decode("utf-8", "replace"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))
        return callbacks

    def rhs_evals(self) -> int | None:
        """From 'terminated ... N RHS evaluations' (logEvents), if logged."""
        for message in reversed(self.messages):
            match = re.search(r"(\d+) RHS evaluations", message)
            if match:
                return int(match.group(1))
        return None

    def run(self, case: Case) -> Run:
        from fmpy.fmi2 import FMU2Slave

        self.messages.clear()
        start = time.perf_counter()
        fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="compare",
        )
        fmu.instantiate(callbacks=self.callbacks, loggingOn=True)
        fmu.setInteger([self.vrs["n_masses"]], [case.n_masses])
        fmu.setReal([self.vrs["f"]], [case.freq])
        vr = (c_uint * 1)(self.vrs["phi"])
        value = (c_double * 1)()
        steps = round(case.t_end / case.step)
        phi = np.empty(steps + 1)
        timer = Timer().start()
        fmu.setupExperiment(tolerance=case.tol, startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.fmi2GetReal(fmu.component, vr, 1, value)
        phi[0] = value[0]
        for k in range(steps):
            fmu.fmi2DoStep(fmu.component, k * case.step, case.step, 1)
            fmu.fmi2GetReal(fmu.component, vr, 1, value)
            phi[k + 1] = value[0]
        timer.stop()
        fmu.terminate()
        fmu.freeInstance()
        total = time.perf_counter() - start
        return Run(timer.wall, timer.cpu, phi, rhs_evals=self.rhs_evals(), total=total)


# ---------------------------------------------------------------- scipy LSODA


def run_lsoda(case: Case) -> Run:
    model = ref.PointMassModel(case.params)
    t_eval = case.t_eval
    timer = Timer().start()
    sol = solve_ivp(
        model.rhs,
        (0.0, t_eval[-1]),
        model.initial_state(),
        method="LSODA",
        t_eval=t_eval,
        rtol=case.tol,
        atol=case.tol,
    )
    timer.stop()
    if sol.status != 0:
        raise RuntimeError(f"LSODA failed: {sol.message}")
    return Run(timer.wall, timer.cpu, sol.y[4 * case.n_masses], rhs_evals=int(sol.nfev))


# ---------------------------------------------------------------- CVODE


def cvode_solver(case: Case, values: np.ndarray):
    import point_mass_numba as pmn
    from sksundae.cvode import CVODE

    lband, uband = ref.jacobian_bandwidth(case.n_masses)
    return CVODE(
        pmn.rhs,
        userdata=(values,),
        method="BDF",
        rtol=case.tol,
        atol=case.tol,
        linsolver="band",
        lband=lband,
        uband=uband,
        max_num_steps=1_000_000,
    )


def warm_up_cvode(case: Case) -> float:
    """Compiles the numba RHS (and checks it against the numpy reference);
    returns the relative mismatch."""
    import point_mass_numba as pmn

    mismatch = pmn.check_against_reference(case.params)
    if mismatch > 1e-12:
        raise RuntimeError(f"numba RHS differs from the numpy reference by {mismatch:.2e}")
    short = Case(case.n_masses, case.freq, t_end=10 * case.step, step=case.step, tol=case.tol)
    run_cvode(short)
    return mismatch


def run_cvode(case: Case) -> Run:
    import point_mass_numba as pmn

    values = pmn.pack_params(case.params)
    solver = cvode_solver(case, values)
    y0 = ref.PointMassModel(case.params).initial_state()
    timer = Timer().start()
    sol = solver.solve(case.t_eval, y0)
    timer.stop()
    if not sol.success:
        raise RuntimeError(f"CVODE failed: {sol.message}")
    phi = sol.y[:, 4 * case.n_masses]
    return Run(timer.wall, timer.cpu, phi, rhs_evals=int(values[pmn.P_CALLS]))


# ---------------------------------------------------------------- driver


def repeat(run: Callable[[Case], Run], case: Case, n: int) -> list[Run]:
    return [run(case) for _ in range(n)]


def summarize(peer: str, runs: list[Run]) -> Summary:
    walls = [r.wall for r in runs]
    totals = [r.total for r in runs if r.total is not None]
    return Summary(
        peer=peer,
        repeats=len(runs),
        wall_median=statistics.median(walls),
        cpu_median=statistics.median(r.cpu for r in runs),
        wall_min=min(walls),
        wall_max=max(walls),
        total_median=statistics.median(totals) if totals else None,
        max_phi=float(np.max(runs[-1].phi)),
        rhs_evals=runs[-1].rhs_evals,
        phi=runs[-1].phi,
    )


LABELS = {
    "fmu": "FMU via fmpy (Rust)",
    "lsoda": "scipy LSODA, numpy RHS",
    "cvode": "CVODE BDF band, numba RHS",
}


# phi is compared sample by sample up to EARLY seconds only: later samples
# are not converged at rtol = 1e-4 (the fibres' slack/taut switching makes the
# motion sensitive: the FMU at 1e-6 and at 1e-8 differ by 2.5e-3 rad by
# t = 2 s), max phi over the run is.
EARLY = 1.0


def early_deviation(a: np.ndarray, b: np.ndarray, case: Case) -> float:
    """max |a - b| over the samples with t <= EARLY."""
    k = min(len(a), len(b), round(EARLY / case.step) + 1)
    return float(np.abs(a[:k] - b[:k]).max())


def converged_phi(case: Case, tol: float) -> np.ndarray:
    """phi of a CVODE run at rtol = atol = tol (untimed): the yardstick for
    the accuracy of the timed runs at case.tol."""
    tight = Case(case.n_masses, case.freq, case.t_end, case.step, tol)
    return run_cvode(tight).phi


def table(rows: list[Summary], case: Case, converged: np.ndarray | None) -> str:
    """Markdown table; deviations are against the converged run if given."""
    fmu = next((r for r in rows if r.peer == "fmu"), None)
    yardstick = "converged" if converged is not None else "FMU"
    lines = [
        "| peer | wall median [s] | CPU median [s] | wall min-max [s] | N | max phi [rad] | "
        "max phi - FMU [rad] | max phi - converged [rad] | "
        f"max abs(phi - {yardstick}), t <= {min(EARLY, case.t_end):g} s [rad] | "
        "RHS evals | peer / FMU time |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        wall = f"{r.wall_median:.4g}"
        if r.total_median is not None:
            wall += f" (total {r.total_median:.4g})"
        other = fmu is not None and r is not fmu
        diff = f"{r.max_phi - fmu.max_phi:+.2e}" if other else "-"
        conv = f"{r.max_phi - np.max(converged):+.2e}" if converged is not None else "-"
        if converged is not None:
            early = f"{early_deviation(r.phi, converged, case):.2e}"
        else:
            early = f"{early_deviation(r.phi, fmu.phi, case):.2e}" if other else "-"
        ratio = f"{r.wall_median / fmu.wall_median:.1f}x" if other else "1"
        evals = f"{r.rhs_evals:,}" if r.rhs_evals is not None else "-"
        lines.append(
            f"| {LABELS[r.peer]} | {wall} | {r.cpu_median:.4g} | "
            f"{r.wall_min:.4g}-{r.wall_max:.4g} | "
            f"{r.repeats} | {r.max_phi:.6f} | {diff} | {conv} | {early} | {evals} | {ratio} |"
        )
    return "\n".join(lines)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=pathlib.Path, default=DEFAULT_FMU)
    parser.add_argument("--n-masses", type=int, default=10, help="point masses per fibre")
    parser.add_argument("--freq", type=float, default=5.0, help="excitation frequency [Hz]")
    parser.add_argument("--t-end", type=float, default=10.0, help="simulated time [s]")
    parser.add_argument("--tol", type=float, default=1e-4, help="rtol = atol")
    parser.add_argument("--repeats", type=int, default=3, help="runs per peer (median)")
    parser.add_argument(
        "--lsoda-repeats",
        type=int,
        default=1,
        help="runs of the plain-numpy LSODA peer (minutes per run at the default case)",
    )
    parser.add_argument("--only", nargs="+", choices=PEERS, default=list(PEERS))
    parser.add_argument(
        "--converged-tol",
        type=float,
        default=1e-8,
        help="tolerance of the untimed CVODE run that gives the converged max phi (0: skip)",
    )
    parser.add_argument("--quick", action="store_true", help="0.5 s simulated, one run each")
    parser.add_argument("--json", type=pathlib.Path, help="write the summaries here")
    args = parser.parse_args(argv)
    if args.quick:
        args.t_end, args.repeats, args.lsoda_repeats = min(args.t_end, 0.5), 1, 1
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    case = Case(n_masses=args.n_masses, freq=args.freq, t_end=args.t_end, tol=args.tol)
    print(
        f"case: n_masses = {case.n_masses}, f = {case.freq} Hz, {case.t_end} s, "
        f"rtol = atol = {case.tol}, phi every {case.step * 1e3:g} ms; "
        f"{case.params.n_states} states; threads = 1",
        flush=True,
    )
    rows: list[Summary] = []
    if "fmu" in args.only:
        runner = FmuRunner(args.fmu)
        runner.run(case)  # warm-up: page cache, dlopen
        rows.append(summarize("fmu", repeat(runner.run, case, args.repeats)))
        print(f"fmu done: {rows[-1].wall_median:.3f} s", flush=True)
    if "cvode" in args.only:
        mismatch = warm_up_cvode(case)
        print(f"numba RHS compiled, matches the numpy RHS to {mismatch:.1e}", flush=True)
        rows.append(summarize("cvode", repeat(run_cvode, case, args.repeats)))
        print(f"cvode done: {rows[-1].wall_median:.3f} s", flush=True)
    if "lsoda" in args.only:
        rows.append(summarize("lsoda", repeat(run_lsoda, case, args.lsoda_repeats)))
        print(f"lsoda done: {rows[-1].wall_median:.3f} s", flush=True)
    converged = None
    if args.converged_tol > 0:
        if "cvode" not in args.only:
            warm_up_cvode(case)
        converged = converged_phi(case, args.converged_tol)
        print(f"converged (CVODE at {args.converged_tol:g}): max phi = {np.max(converged):.6f} rad")
    rows.sort(key=lambda r: PEERS.index(r.peer))
    print()
    print(table(rows, case, converged))
    if args.json:
        summaries = [{k: v for k, v in asdict(r).items() if k != "phi"} for r in rows]
        conv_max = None if converged is None else float(np.max(converged))
        result = {"case": asdict(case), "converged_max_phi": conv_max, "peers": summaries}
        args.json.write_text(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
