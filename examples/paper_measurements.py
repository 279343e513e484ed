"""One-off FMU measurements of the verification report (beyond the sweeps).

Each measurement is a function of the FMU (and, for the cross-check, of the
independent scipy implementations in tests/python); ``ensure`` computes the
ones that ``measurements.json`` does not hold yet and stores them, so the
report is rendered from stored data only.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fmu_identity  # noqa: E402
import paper_cases as pc  # noqa: E402
import paper_data as pd  # noqa: E402
import sweep  # noqa: E402

TESTS_DIR = Path(__file__).resolve().parents[1] / "tests" / "python"
MEASUREMENTS_JSON = "measurements.json"
CALCULATED = ("l_eq", "l_v0", "f_natural", "F_static")
FREE_VIBRATION_STARTS = (0.01, 0.1)  # [rad]
FREE_VIBRATION_TIME = 2.0  # [s], ~10 periods
STATIC_SHIFT = 0.02  # [m] = the paper's x0, the quasi-static amplitude
STATIC_DAMPING = 1000.0  # [N s/m] b_v for the static run: overdamped, settles in < 1 s
INDEPENDENT_MODEL_TOLERANCES = (1e-4, 1e-8)


class Fmu:
    """The FMU with one sweep.FmuRunner; runs with arbitrary values."""

    def __init__(self, path: Path, tolerance: float = pc.TOLERANCE):
        self.tolerance = tolerance  # of the runs that do not give their own
        self.bytes, self.md = sweep.load_fmu(path)
        self.runner = sweep.FmuRunner(self.bytes, instance_name="paper-measure")
        self.starts = {v.name: v.start for v in self.md.modelVariables}

    def start(self, values: dict, f: float = 5.0, stop_time: float = 10.0, tolerance: float | None = None) -> None:
        tol = self.tolerance if tolerance is None else tolerance
        self.runner.start(f, pd.parameters(values, self.md), sweep.Settings(stop_time, pc.STEP, tol))

    def read(self, names) -> dict:
        return dict(zip(names, self.runner.slave.getReal([self.runner.vrs[n] for n in names]), strict=True))

    def history(self, values: dict, f: float, stop_time: float, tolerance: float | None = None):
        """(t, φ [rad]) at every communication point."""
        tol = self.tolerance if tolerance is None else tolerance
        t, phi = pd.history(
            self.runner, pd.parameters(values, self.md), f, sweep.Settings(stop_time, pc.STEP, tol), pc.STEP
        )
        return np.array(t), np.array(phi) / sweep.DEG_PER_RAD

    def close(self) -> None:
        self.runner.close()


def calculated(fmu: Fmu) -> dict:
    """The FMU's calculated parameters for the massless, steel and preload cases."""
    out = {}
    for c in (pc.MASS_CASES[0], *pc.PRELOAD_CASES):
        fmu.start(c.values)
        out[c.label] = fmu.read(CALCULATED)
        fmu.runner.slave.terminate()
    return out


def preload_1099(fmu: Fmu) -> dict:
    """Whether the FMU accepts the paper's 1099 N, its message, and the
    numbers that decide it: the static tension (n + 1) F and k_v l_eq, at
    which a segment's rest length l_v0/(n + 1) - F/k_v reaches zero."""
    c = pc.case("1099 N", F_pre_paper=pc.PRELOAD_NOT_REPRESENTABLE)
    try:
        fmu.start(c.values)
        message = None
    except sweep.SweepError as exc:
        message = str(exc)
    fmu.start(pc.BASE.values)
    l_eq = fmu.read(["l_eq"])["l_eq"]
    fmu.runner.slave.terminate()
    k_v, n = float(fmu.starts["k_v"]), int(pc.CASE_DEFAULTS["n_masses"])
    return {
        "message": message,
        "static_tension": (n + 1) * pc.PRELOAD_NOT_REPRESENTABLE,
        "k_v_l_eq": k_v * l_eq,
        "segment_rest_length": l_eq / (n + 1),
        "segment_shortening": pc.PRELOAD_NOT_REPRESENTABLE / k_v,
    }


def zero_crossing_frequency(t: np.ndarray, y: np.ndarray) -> float:
    """Mean frequency from the first to the last sign change (two per period)."""
    s = np.signbit(y)
    i = np.nonzero(s[:-1] != s[1:])[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (tc.size - 1) / (2.0 * (tc[-1] - tc[0]))


def free_vibration(fmu: Fmu) -> dict:
    """Frequency [Hz] of the free vibration from rest at φ(0), no
    excitation, over FREE_VIBRATION_TIME: massless and steel-wire fibres,
    each from FREE_VIBRATION_STARTS (the point-mass fibres' frequency
    depends on the amplitude)."""
    out = {}
    for c in pc.MASS_CASES[:1] + pc.MASS_CASES[2:3]:
        for start in FREE_VIBRATION_STARTS:
            t, phi = fmu.history({**c.values, "x0": 0.0, "phi_start": start}, 5.0, FREE_VIBRATION_TIME)
            out[f"{c.label}, phi_start = {start:g} rad"] = zero_crossing_frequency(t, phi)
    return out


def static_angle(fmu: Fmu) -> dict:
    """Static angle [deg] with both anchors shifted by 0.02 m (input x held,
    no excitation), massless fibres, overdamped (b_v = 1000 N s/m) so that
    φ settles: the FMU's value, the independent scipy root of the static
    torque (reference_model.static_equilibrium), the rigid-fibre angles at
    which the fibres reach their free length and the small-angle x/d."""
    ref = _reference("reference_model")
    t, phi = fmu.history({"n_masses": 0, "x0": 0.0, "b_v": STATIC_DAMPING, "x": STATIC_SHIFT}, 5.0, 10.0)
    geometric = ref.geometric_angles(STATIC_SHIFT)
    d = float(fmu.starts["d"])
    return {
        "fmu_deg": float(phi[-1]) * sweep.DEG_PER_RAD,
        "fmu_change_last_second_deg": float(np.ptp(phi[t >= 9.0])) * sweep.DEG_PER_RAD,
        "reference_deg": math.degrees(ref.static_equilibrium(STATIC_SHIFT)),
        "rigid_deg": [math.degrees(a) for a in geometric],
        "small_angle_deg": math.degrees(STATIC_SHIFT / d),
    }


# the cases against the independent implementations: (label, FMU values, f, stop time, reference)
INDEPENDENT_MODEL_CASES = (
    ("massless, x0 = 0.02 m", {"n_masses": 0}, 5.0, 10.0, "massless"),
    ("massless, x0 = 0.02 m (large-amplitude branch)", {"n_masses": 0}, 4.3, 10.0, "massless"),
    ("massless, F_pre_paper = 661 N", {"n_masses": 0, "F_pre_paper": 661.0}, 6.0, 10.0, "massless"),
    ("massless, ψ = π/2", {"n_masses": 0, "psi": math.pi / 2}, 10.0, 10.0, "massless"),
    ("10 masses, steel wire", {"n_masses": 10}, 5.0, 0.5, "point-mass"),
    ("2 masses, heaviest (1.269 kg)", {"n_masses": 2, "m_v": 1.269}, 40.0, 0.5, "point-mass"),
)


def _reference(name: str):
    if str(TESTS_DIR) not in sys.path:
        sys.path.insert(0, str(TESTS_DIR))
    return __import__(name)


def reference_phi(kind: str, values: dict, f: float, t: np.ndarray) -> np.ndarray:
    """φ [rad] of the independent implementation at the times t.  Its F_pre
    is the physical static tension: F_pre_paper with n masses is (n + 1) F."""
    n = int(values.get("n_masses", 10))
    F = (n + 1) * float(values.get("F_pre_paper", 0.0))
    common = {"f": f, "F_pre": F, "psi": float(values.get("psi", 0.0))}
    if kind == "massless":
        rm = _reference("reference_model")
        return rm.simulate(t, rm.Params(**common))["phi"]
    rpm = _reference("reference_point_mass")
    p = rpm.Params(n_masses=n, m_v=float(values.get("m_v", 0.017783)), **common)
    return rpm.simulate(t, method="DOP853", rtol=1e-10, atol=1e-12, params=p).phi


def independent_models(fmu: Fmu) -> list[dict]:
    """max |φ_FMU - φ_reference| over the 1 ms points, FMU at 1e-4 and 1e-8."""
    out = []
    for label, values, f, stop, kind in INDEPENDENT_MODEL_CASES:
        t, ref = None, None
        row = {"case": label, "f": f, "stop_time": stop, "reference": kind}
        for tol in INDEPENDENT_MODEL_TOLERANCES:
            t, phi = fmu.history(values, f, stop, tol)
            if ref is None:
                ref = reference_phi(kind, values, f, t)
            row[f"max_dphi_deg_tol{tol:g}"] = float(np.max(np.abs(phi - ref))) * sweep.DEG_PER_RAD
        row["max_abs_phi_deg"] = float(np.max(np.abs(ref))) * sweep.DEG_PER_RAD
        out.append(row)
    return out


MEASUREMENTS: dict[str, Callable[[Fmu], object]] = {
    "calculated": calculated,
    "preload_1099": preload_1099,
    "free_vibration": free_vibration,
    "static_angle": static_angle,
    "independent_models": independent_models,
}


def load(data_dir: Path) -> dict:
    path = data_dir / MEASUREMENTS_JSON
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}


def ensure(data_dir: Path, fmu_path: Path) -> int:
    """Compute the missing measurements; returns how many were computed."""
    stored = load(data_dir)
    missing = [k for k in MEASUREMENTS if k not in stored]
    if not missing:
        return 0
    fmu_identity.record(data_dir, fmu_path)
    fmu = Fmu(fmu_path)
    try:
        for key in missing:
            stored[key] = MEASUREMENTS[key](fmu)
            data_dir.mkdir(parents=True, exist_ok=True)
            (data_dir / MEASUREMENTS_JSON).write_text(
                json.dumps(stored, indent=1, sort_keys=True) + "\n", encoding="utf-8"
            )
    finally:
        fmu.close()
    return len(missing)
