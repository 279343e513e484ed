"""The behaviour fingerprint of an FMU: what it computes, hashed.

Runs a fixed set of short cases through fmpy and records, per case, every
output column it samples, the serialized FMU state after the last step
(Co-Simulation) and the log messages. One SHA-256 per case and one over all
cases say whether two FMUs behave identically, whatever their sources:

    python examples/fingerprint.py target/fmu/FibrePendulum.fmu
    python examples/fingerprint.py --compare A.fmu B.fmu   # per case: identical, or max |difference|
    python examples/fingerprint.py --json out.json X.fmu   # the hashes as JSON
    python examples/fingerprint.py --results X.fmu   # the results fingerprint (provenance of the verification data)

The FMI version (2.0 or 3.0) comes from the FMU's model description. Cases:
the default experiment's parameters (10 masses, tol 1e-4, 1 ms communication
steps) over 1 s; massless fibres (``n_masses`` 0; for FMI 2.0 only an FMU
built with ``--n-masses 0`` runs it, otherwise the case is skipped); preload
F_pre = 661 N; the input psi = pi/2; ``solver`` 1 (DOPRI5) and 2 (Rodas4);
``clamp_force`` with psi = pi/4; Model Exchange under fmpy's CVODE; for
FMI 3.0 also ``n_masses`` 2 set in Configuration Mode. The log is recorded with
logging on (life-cycle events, solver statistics, warnings, errors; not the
per-call trace, which only fmi2SetDebugLogging enables), the temporary unzip
directory replaced by ``<fmu>``.

The *results* fingerprint (``--results``, ``results_fingerprint()``) is the
part of the behaviour that the verification data depend on, and the
criterion of ``fmu_identity``: the outputs and calculated parameters of a
few short Co-Simulation runs of the FMI 2.0 FMU, made with the sweep's own
call sequence (``sweep.FmuRunner.start``: one instance, reset between runs,
parameters and held inputs set before initialization), covering the settings
the report reads (automatic solver, DOPRI5, Rodas4, tighter tolerances,
massless, preload, amplitude, phase, heavy fibres) and whether a parameter set
the report calls not representable is refused.  It leaves out what the data
do not depend on: log wording (a reworded message changes no result; the
report quotes the refusal, but the spot re-run also compares only whether
there is one), solver statistics and the serialized FMU state (its layout
can change without a result changing).  Bit-exact: any difference in any
sample, however small, counts, and ``verification_report.py --check`` then
re-runs spot points, which judge it within the numerics' sensitivity.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.simulation import instantiate_fmu

STEP = 1e-3
TOL = 1e-4


@dataclass(frozen=True)
class Case:
    name: str
    stop: float
    start_values: dict = field(default_factory=dict)
    fmi_type: str = "CoSimulation"
    #: n_masses the case needs (FMI 3.0: set in Configuration Mode; FMI 2.0:
    #: the FMU must be built for it when it differs from the start value).
    n_masses: int | None = None


CASES = (
    Case("default", 1.0),
    Case("massless", 2.0, n_masses=0),
    Case("preload_661N", 0.5, {"F_pre": 661.0}),
    Case("psi_pi_2", 0.5, {"psi": math.pi / 2}),
    Case("dopri5", 0.5, {"solver": 1}),
    Case("rodas4", 0.5, {"solver": 2}),
    Case("clamp_force_psi_pi_4", 0.5, {"clamp_force": True, "psi": math.pi / 4}),
    Case("model_exchange_cvode", 1.0, fmi_type="ModelExchange"),
)
FMI3_ONLY = (Case("fmi3_n_masses_2", 0.5, n_masses=2),)


@dataclass
class Run:
    """What one case produced."""

    outputs: dict[str, np.ndarray]
    state: bytes
    log: list[str]
    skipped: str = ""

    def sha256(self) -> str:
        h = hashlib.sha256()
        if self.skipped:
            h.update(b"skipped:" + self.skipped.encode())
            return h.hexdigest()
        for name in sorted(self.outputs):
            h.update(name.encode() + b"\0")
            h.update(np.ascontiguousarray(self.outputs[name], dtype="<f8").tobytes())
        h.update(b"state\0" + self.state)
        for line in self.log:
            h.update(b"log\0" + line.encode())
        return h.hexdigest()


def _described_n_masses(md) -> int:
    v = next(v for v in md.modelVariables if v.name == "n_masses")
    return int(v.start)


def _scalar_outputs(md) -> list[str]:
    return [v.name for v in md.modelVariables if v.causality == "output" and not getattr(v, "dimensions", None)]


def run_case(fmu_dir: str, case: Case) -> Run:
    md = read_model_description(fmu_dir)
    fmi3 = md.fmiVersion.startswith("3")
    described = _described_n_masses(md)
    if not fmi3 and case.n_masses is not None and case.n_masses != described:
        return Run({}, b"", [], skipped=f"FMI 2.0 FMU built for n_masses = {described}")
    log: list[str] = []

    def record(status, category, message):
        # The unzip directory is a temporary one: not part of the behaviour.
        text = (message or b"").decode(errors="replace").replace(str(fmu_dir), "<fmu>")
        log.append(f"{status}|{(category or b'').decode()}|{text}")

    if fmi3:
        def logger(_env, status, category, message):
            record(status, category, message)
    else:
        def logger(_component, _instance, status, category, message):
            record(status, category, message)

    fmu = instantiate_fmu(fmu_dir, md, case.fmi_type, logger=logger, debug_logging=True)
    state = [b""]

    def capture(time, _recorder):
        # After the last step (CS): the FMU state a master would save there.
        if case.fmi_type == "CoSimulation" and time >= case.stop - 0.5 * STEP:
            s = fmu.getFMUState() if fmi3 else fmu.getFMUstate()
            state[0] = bytes(fmu.serializeFMUState(s) if fmi3 else fmu.serializeFMUstate(s))
            (fmu.freeFMUState if fmi3 else fmu.freeFMUstate)(s)
        return True

    try:
        outputs = None  # all outputs
        if fmi3:
            if case.n_masses is not None:
                fmu.enterConfigurationMode()
                fmu.setUInt64([next(v.valueReference for v in md.modelVariables if v.name == "n_masses")],
                              [case.n_masses])
                fmu.exitConfigurationMode()
                if case.fmi_type == "ModelExchange":
                    md.numberOfContinuousStates = fmu.getNumberOfContinuousStates()
                    md.numberOfEventIndicators = fmu.getNumberOfEventIndicators()
            outputs = _scalar_outputs(md)  # array sizes follow n_masses
        me = {"solver": "CVode", "record_events": False} if case.fmi_type == "ModelExchange" else {}
        res = simulate_fmu(fmu_dir, model_description=md, fmu_instance=fmu, fmi_type=case.fmi_type,
                           stop_time=case.stop, output_interval=STEP, relative_tolerance=TOL,
                           start_values=dict(case.start_values), output=outputs, step_finished=capture, **me)
    finally:
        fmu.freeInstance()
    cols = {n: np.asarray(res[n], dtype=float) for n in res.dtype.names}
    return Run(cols, state[0], log)


def cases_for(fmu_dir: str) -> tuple[Case, ...]:
    md = read_model_description(fmu_dir)
    return CASES + (FMI3_ONLY if md.fmiVersion.startswith("3") else ())


def fingerprint(fmu: Path) -> dict[str, Run]:
    with tempfile.TemporaryDirectory() as tmp:
        d = str(extract(str(fmu), unzipdir=tmp))
        return {c.name: run_case(d, c) for c in cases_for(d)}


def overall(runs: dict[str, Run]) -> str:
    h = hashlib.sha256()
    for name in sorted(runs):
        h.update(name.encode() + b"\0" + runs[name].sha256().encode())
    return h.hexdigest()


def compare(a: dict[str, Run], b: dict[str, Run]) -> list[str]:
    """One line per case: identical, or what differs."""
    lines = []
    for name in sorted(set(a) | set(b)):
        ra, rb = a.get(name), b.get(name)
        if ra is None or rb is None:
            lines.append(f"{name}: only in {'A' if rb is None else 'B'}")
            continue
        if ra.sha256() == rb.sha256():
            lines.append(f"{name}: identical" + (f" (skipped: {ra.skipped})" if ra.skipped else ""))
            continue
        if ra.skipped or rb.skipped:
            lines.append(f"{name}: skipped in {'A' if ra.skipped else 'B'}")
            continue
        parts = []
        common = sorted(set(ra.outputs) & set(rb.outputs))
        diffs = {}
        for n in common:
            x, y = ra.outputs[n], rb.outputs[n]
            diffs[n] = float(np.max(np.abs(x - y))) if x.shape == y.shape else math.inf
        worst = max(diffs, key=diffs.get) if diffs else None
        if worst is not None and diffs[worst] > 0:
            top = sorted(diffs.items(), key=lambda kv: -kv[1])[:3]
            parts.append("max |diff| " + ", ".join(f"{n} {d:.3e}" for n, d in top))
        elif set(ra.outputs) != set(rb.outputs):
            parts.append("different output columns")
        else:
            parts.append("outputs identical")
        if ra.state != rb.state:
            parts.append(f"FMU state differs ({len(ra.state)} vs {len(rb.state)} bytes)")
        if ra.log != rb.log:
            i = next((i for i, (x, y) in enumerate(zip(ra.log, rb.log)) if x != y), min(len(ra.log), len(rb.log)))
            first = [(log[i] if i < len(log) else "(none)")[:120] for log in (ra.log, rb.log)]
            parts.append(f"log differs ({len(ra.log)} vs {len(rb.log)} messages; first at {i}: {first[0]!r} vs {first[1]!r})")
        lines.append(f"{name}: " + "; ".join(parts))
    return lines


# ---------------------------------------------------------------------------
# the results fingerprint: what the verification data depend on

#: Bumped when RESULT_CASES or the hashing changes (hashed in, so that two
#: fingerprints of different definitions never compare equal).
RESULTS_VERSION = 1


@dataclass(frozen=True)
class ResultCase:
    name: str
    f: float  # excitation frequency [Hz], set like the sweep's f
    stop: float
    values: tuple = ()  # (name, value) set before initialization, as in paper_cases
    tolerance: float = TOL


RESULT_CASES = (
    ResultCase("default_5Hz", 5.0, 1.0),
    ResultCase("massless_4.3Hz", 4.3, 1.0, (("n_masses", 0),)),
    ResultCase("preload_661N_3.83Hz", 3.83, 0.5, (("F_pre_paper", 661.0),)),
    ResultCase("x0_0.2m_115Hz", 115.0, 0.2, (("x0", 0.2),)),
    ResultCase("psi_pi_2_10Hz", 10.0, 0.5, (("psi", math.pi / 2),)),
    ResultCase("heaviest_2_masses_40Hz", 40.0, 0.2, (("n_masses", 2), ("m_v", 1.269))),
    ResultCase("dopri5_1e-8", 5.0, 0.2, (("solver", 1),), 1e-8),
    ResultCase("rodas4_1e-6", 5.0, 0.2, (("solver", 2),), 1e-6),
    ResultCase("refused_preload_1099N", 5.0, 0.1, (("F_pre_paper", 1099.0),)),
)


def _result_case_sha256(runner, md, case: ResultCase) -> str:
    """SHA-256 of one case: every output at every communication point and the
    calculated parameters after initialization, or the fact of a refusal."""
    import sweep  # sibling module; imported here so that the fingerprint above needs no dask

    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated

    variables = {v.name: v for v in md.modelVariables}
    params = [sweep.Parameter(n, variables[n].valueReference, variables[n].type, v) for n, v in case.values]
    outputs = sorted(v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real")
    calculated = sorted(v.name for v in md.modelVariables if v.causality == "calculatedParameter" and v.type == "Real")
    h = hashlib.sha256(f"results v{RESULTS_VERSION}\0{case!r}\0".encode())
    try:
        runner.start(case.f, params, sweep.Settings(case.stop, STEP, case.tolerance))
    except sweep.SweepError:
        h.update(b"refused")  # not the message: its wording is no result
        return h.hexdigest()
    s = runner.slave
    h.update(("\0".join(calculated) + "\0").encode())
    h.update(np.asarray(s.getReal([variables[n].valueReference for n in calculated]), dtype="<f8").tobytes())
    h.update(("\0".join(outputs) + "\0").encode())
    vrs = [variables[n].valueReference for n in outputs]
    rows = [s.getReal(vrs)]
    t_end = 0.0
    for t, step in sweep.communication_points(case.stop, STEP):
        try:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            t_end = t + step
        except FMICallException as exc:
            if exc.status != fmi2Discard or not s.getBooleanStatus(fmi2Terminated):
                raise
            t_end = s.getRealStatus(fmi2LastSuccessfulTime)
            rows.append(s.getReal(vrs))
            h.update(b"discarded")
            break
        rows.append(s.getReal(vrs))
    try:
        s.terminate()
    except FMICallException:
        pass  # a discarded run may refuse; the next start resets
    h.update(np.asarray(rows, dtype="<f8").tobytes() + np.float64(t_end).tobytes())
    return h.hexdigest()


def results_fingerprint(fmu: Path, cases: tuple[ResultCase, ...] | None = None) -> dict:
    """{"sha256": overall, "cases": {name: sha256}, "version": RESULTS_VERSION,
    "seconds": wall time} of the FMI 2.0 FMU at ``fmu``."""
    import time

    import sweep

    cases = RESULT_CASES if cases is None else cases
    t0 = time.perf_counter()
    fmu_bytes, md = sweep.load_fmu(Path(fmu))
    runner = sweep.FmuRunner(fmu_bytes, instance_name="results-fingerprint")
    try:
        per_case = {c.name: _result_case_sha256(runner, md, c) for c in cases}
    finally:
        runner.close()
    h = hashlib.sha256(f"results v{RESULTS_VERSION}\0".encode())
    for name in sorted(per_case):
        h.update(name.encode() + b"\0" + per_case[name].encode())
    return {"sha256": h.hexdigest(), "cases": per_case, "version": RESULTS_VERSION,
            "seconds": round(time.perf_counter() - t0, 2)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", type=Path, nargs="?")
    ap.add_argument("--compare", nargs=2, type=Path, metavar=("A", "B"))
    ap.add_argument("--json", type=Path, help="write {case: sha256, overall: sha256} here")
    ap.add_argument("--results", action="store_true",
                    help="the results fingerprint only (what fmu_identity records with the verification data)")
    args = ap.parse_args(argv)
    if args.results:
        if not args.fmu:
            ap.error("--results needs an FMU path")
        res = results_fingerprint(args.fmu)
        for name, sha in res["cases"].items():
            print(f"{sha}  {name}")
        print(f"{res['sha256']}  overall ({res['seconds']} s)")
        if args.json:
            args.json.write_text(json.dumps(res, indent=1) + "\n")
        return 0
    if args.compare:
        a, b = (fingerprint(p) for p in args.compare)
        for line in compare(a, b):
            print(line)
        same = overall(a) == overall(b)
        print(f"overall: {'identical' if same else 'different'} ({overall(a)[:16]} vs {overall(b)[:16]})")
        return 0 if same else 1
    if not args.fmu:
        ap.error("an FMU path or --compare A B")
    runs = fingerprint(args.fmu)
    for name, r in runs.items():
        print(f"{r.sha256()}  {name}" + (f"  (skipped: {r.skipped})" if r.skipped else ""))
    print(f"{overall(runs)}  overall")
    if args.json:
        args.json.write_text(json.dumps({**{n: r.sha256() for n, r in runs.items()}, "overall": overall(runs)},
                                        indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
