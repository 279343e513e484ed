"""Independent-model matrix: the FMU against the independent scipy models on the
parameters the paper's claims rest on (psi, the preload in both conventions,
the fibre mass, n_masses, clamp_force, the solvers, a run that flips, x driven
with psi != 0, Co-Simulation and Model Exchange).

Each case compares phi (and the first-segment forces) at every 1 ms point
with reference_model.py (massless fibres, DOP853 at 1e-10 with the slack/taut
switches as events) or reference_point_mass.py (point masses, DOP853 at
1e-10).  The models were written from the paper and the model description,
not from the Rust code; F_pre_paper enters them through its documented
meaning, a static tension (n_masses + 1) F_pre_paper per fibre, added to
F_pre.

Bounds (conftest.accuracy_bound): the FMU's global error over a run at
tolerance tol is at most C tol, with C the error per unit tolerance of the
lightly damped oscillation.  conftest measured C = 2..17 for scipy's solvers
on the paper's default case and set C = 50 (margin 3).  The cases here differ
(a preload, a flip through the horizontal, phase-shifted anchors), so each
massless case measures its own C_case with an independent solver on the same
reference model (RK45 at rtol = atol = 1e-6 against the DOP853 1e-10 solution;
DOP853 itself is bounded by the reference's 1 ms max_step there) and
uses C = max(50, 3 C_case): the margin of 3 of conftest over what this very
case amplifies, never anything from the FMU.  Model Exchange (CVODE) has its
own measured amplification (test_fmu_model_exchange.AMPLIFICATION = 500).

Horizons: massless cases 2 s (ten periods at 5 Hz, the window of conftest's
budget; the flip until |phi| passes 100 deg).  Point-mass cases are short
(0.04-0.3 s, chosen so that each reference run costs seconds; 20 masses only
0.04 s, where the pendulum has moved < 1 deg): the fibres' transverse modes
are undamped, so late times of the point-mass model are not converged at
practical tolerances in any method (integrator study); their bound is
conftest's budget 50 tol, over fewer periods than it was measured on.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import reference_data
import reference_model as rm
import reference_point_mass as rpm
from conftest import REPO_ROOT, accuracy_bound

DEG = math.pi / 180.0
STEP = 1e-3  # [s] the compared points (the DefaultExperiment's communication step)
TOL = 1e-8  # FMU tolerance of the CS cases
TOL_ME = 1e-6  # CVODE's rtol (test_fmu_model_exchange)
ME_AMPLIFICATION = 500.0  # test_fmu_model_exchange.AMPLIFICATION
SCIPY_C = 50.0  # conftest.accuracy_bound's C
FLIP_MARGIN_DEG = 10.0  # a flip is compared until |phi| passes 90 + this
SWITCH_BAND = 1e-12  # [m] elongations that rounding decides (test_fmu_simulation)
LEVER_D = 0.75  # [m] d of the model description: D moves d per radian, so |dl_v/dphi| <= d
KEPT_FRACTION = 0.95  # at least this share of the compared points is outside the switch bands
MASSLESS_FMU = REPO_ROOT / "target" / "fmu" / "FibrePendulum_massless.fmu"
STEEL = 0.017783  # [kg] m_v of the paper's steel wire
MASSES = {"carbon": 0.003846, "heavier": 0.17783, "heaviest": 1.269}  # [kg], section 4 of the paper


@dataclasses.dataclass(frozen=True)
class Case:
    """FMU start values (besides f) and the horizon; the reference gets the
    same values through ``reference_params``."""

    id: str
    values: dict
    f: float = 5.0
    stop: float = 2.0
    interface: str = "CoSimulation"
    x_input: tuple[float, float] | None = None  # (amplitude [m], frequency [Hz]) of x(t) driven as an input
    flip: bool = False  # compare until |phi| passes 90 deg + FLIP_MARGIN_DEG
    xfail: str | None = None  # a measured disagreement, kept visible (strict: it fails once fixed)

    @property
    def n_masses(self) -> int:
        return int(self.values.get("n_masses", 0))


def static_tension(values: dict) -> float:
    """The documented meaning of the two preload parameters: F_pre plus
    (n_masses + 1) F_pre_paper (modelDescription: each of the n + 1 segment
    springs shortened by F_pre_paper / k_v, stiffness (n + 1) k_v)."""
    n = int(values.get("n_masses", 0))
    return float(values.get("F_pre", 0.0)) + (n + 1) * float(values.get("F_pre_paper", 0.0))


def reference_params(case: Case):
    v = case.values
    common = {
        "f": case.f,
        "F_pre": static_tension(v),
        "psi": float(v.get("psi", 0.0)),
        "clamp_force": bool(v.get("clamp_force", False)),
        "x0": float(v.get("x0", 0.02)),
        "phi_start": float(v.get("phi_start", 0.0)),
    }
    if case.n_masses == 0:
        return rm.Params(**common)
    return rpm.Params(n_masses=case.n_masses, m_v=float(v.get("m_v", STEEL)), **common)


CLAMP_DOPRI5 = (
    "DOPRI5 (solver 0 picks it here) with clamp_force: |dphi| = %s rad at tol 1e-8 (%s tol) exceeds the "
    "bound %s; it converges (%s rad at 1e-10) and Rodas4 at 1e-8 is within it (%s rad): the kink of "
    "max(F, 0) is not located as an event, which costs the explicit method accuracy per tolerance"
)

MASSLESS = [
    Case("psi=pi/4, 10 Hz", {"psi": math.pi / 4}, f=10.0),
    Case("psi=pi/2, 10 Hz", {"psi": math.pi / 2}, f=10.0),
    # psi = pi from rest upright is symmetric (phi stays 0): started off the axis
    Case("psi=pi, 10 Hz, phi_start=0.05", {"psi": math.pi, "phi_start": 0.05}, f=10.0),
    Case("psi=pi/2, 5 Hz", {"psi": math.pi / 2}),
    Case("F_pre=661 N", {"F_pre": 661.0}, f=6.0),
    Case("F_pre_paper=661 N", {"F_pre_paper": 661.0}, f=6.0),
    Case("F_pre=1033 N + F_pre_paper=165 N", {"F_pre": 1033.0, "F_pre_paper": 165.0}, f=4.0),
    Case("clamp_force", {"clamp_force": True}, xfail=CLAMP_DOPRI5 % ("7.3e-7", "73", "5.0e-7", "3.6e-9", "2.7e-9")),
    Case(
        "clamp_force, F_pre=661 N",
        {"clamp_force": True, "F_pre": 661.0},
        f=6.0,
        xfail=CLAMP_DOPRI5 % ("3.2e-6", "320", "1.2e-6", "1.3e-7", "6.4e-8"),
    ),
    Case("clamp_force, solver=2", {"clamp_force": True, "solver": 2}),
    Case("clamp_force, F_pre=661 N, solver=2", {"clamp_force": True, "F_pre": 661.0, "solver": 2}, f=6.0),
    Case("solver=1 (DOPRI5)", {"solver": 1}),
    Case("solver=2 (Rodas4)", {"solver": 2}),
    Case("solver=2, psi=pi/2, F_pre=661 N", {"solver": 2, "psi": math.pi / 2, "F_pre": 661.0}, f=6.0),
    # 11 x 1033 N: the paper's 1033 N in the segment convention of 10 masses; f_natural ~1 Hz
    Case("flip: F_pre=11363 N, 2 Hz", {"F_pre": 11363.0}, f=2.0, stop=1.0, flip=True),
    Case("flip: F_pre=11363 N, 2 Hz, solver=2", {"F_pre": 11363.0, "solver": 2}, f=2.0, stop=1.0, flip=True),
    Case("x driven, psi=pi/2", {"psi": math.pi / 2}, x_input=(0.01, 1.5)),
    Case("x driven, psi=pi, x0=0", {"psi": math.pi, "x0": 0.0}, x_input=(0.02, 5.0)),
    Case("ME: psi=pi/2, F_pre=661 N", {"psi": math.pi / 2, "F_pre": 661.0}, f=6.0, interface="ModelExchange"),
    Case("ME: clamp_force, psi=pi/4", {"clamp_force": True, "psi": math.pi / 4}, interface="ModelExchange"),
]

POINT_MASS = [
    Case("n_masses=1", {"n_masses": 1}, stop=0.3),
    Case("n_masses=2", {"n_masses": 2}, stop=0.3),
    Case("n_masses=5", {"n_masses": 5}, stop=0.1),
    Case("n_masses=20", {"n_masses": 20}, stop=0.04),
    Case("n_masses=2, F_pre_paper=661 N", {"n_masses": 2, "F_pre_paper": 661.0}, f=6.0, stop=0.3),
    Case("n_masses=2, F_pre=661 N", {"n_masses": 2, "F_pre": 661.0}, f=6.0, stop=0.3),
    Case("n_masses=2, carbon", {"n_masses": 2, "m_v": MASSES["carbon"]}, stop=0.15),
    Case("n_masses=2, heavier", {"n_masses": 2, "m_v": MASSES["heavier"]}, stop=0.3),
    Case("n_masses=2, heaviest, 40 Hz", {"n_masses": 2, "m_v": MASSES["heaviest"]}, f=40.0, stop=0.15),
    Case("n_masses=2, clamp_force", {"n_masses": 2, "clamp_force": True}, stop=0.2),
    Case("n_masses=2, psi=pi/2, 10 Hz", {"n_masses": 2, "psi": math.pi / 2}, f=10.0, stop=0.15),
    Case("n_masses=2, solver=1", {"n_masses": 2, "solver": 1}, stop=0.3),
    Case("n_masses=2, solver=2", {"n_masses": 2, "solver": 2}, stop=0.3),
]


def grid(stop: float) -> np.ndarray:
    return np.linspace(0.0, stop, int(round(stop / STEP)) + 1)


def x_signal(case: Case) -> np.ndarray:
    """x(t) sampled at the communication points; psi stays at its start value."""
    amp, freq = case.x_input
    t = grid(case.stop)
    sig = np.zeros(t.size, dtype=[("time", np.float64), ("x", np.float64), ("psi", np.float64)])
    sig["time"] = t
    sig["x"] = amp * np.sin(2 * math.pi * freq * t)
    sig["psi"] = case.values.get("psi", 0.0)
    return sig


def run_fmu(case: Case, fmu_dir, model_description):
    from fmpy import simulate_fmu

    values = {"n_masses": 0, **case.values, "f": case.f}
    fmu = fmu_dir
    kwargs = {}
    if case.interface == "ModelExchange":
        if not MASSLESS_FMU.is_file():
            pytest.fail(f"{MASSLESS_FMU} is missing (tests/run builds it)", pytrace=False)
        fmu, model_description = str(MASSLESS_FMU), None
        values.pop("n_masses")  # the variant's only value
        kwargs = {"solver": "CVode", "record_events": False}
    return simulate_fmu(
        fmu,
        model_description=model_description,
        fmi_type=case.interface,
        stop_time=case.stop,
        output_interval=STEP,
        relative_tolerance=TOL_ME if case.interface == "ModelExchange" else TOL,
        start_values=values,
        input=x_signal(case) if case.x_input else None,
        output=["phi", "F_v1", "F_v2"],
        **kwargs,
    )


def reference_run(case: Case, rtol: float = 1e-10, method: str = "DOP853") -> reference_data.Run:
    """The reference run of the case on its 1 ms grid, stored (reference_data.py): its call is
    what the samples depend on, so cases that differ only on the FMU's side (the solver, the
    interface) share one. The loose RK45 run that measures C_case keeps phi only."""
    call = {
        "params": repr(reference_params(case)),
        "x_input": case.x_input,
        "grid": f"linspace(0, {case.stop}, {grid(case.stop).size})",
        "rtol": rtol,
        "method": method,
    }
    source = "reference_model.py" if case.n_masses == 0 else "reference_point_mass.py"
    keep = ("t", "phi", "F_v1", "F_v2", "elongation") if method == "DOP853" else ("t", "phi")

    def compute() -> dict[str, np.ndarray]:
        out = _reference(case, grid(case.stop), rtol, method)
        return {name: np.asarray(out[name]) for name in keep}

    return reference_data.Run(source, call, compute)


def stored_runs() -> list[reference_data.Run]:
    """Every reference run of the matrix (reference_data.all_runs)."""
    runs = [reference_run(case) for case in (*MASSLESS, *POINT_MASS)]
    loose = [reference_run(case, 1e-6, "RK45") for case in MASSLESS if case.interface != "ModelExchange"]
    return runs + loose


_REFERENCE: dict = {}


def run_reference(case: Case, rtol: float = 1e-10, method: str = "DOP853") -> dict:
    """The reference of the case (once per process: the solver cases share one)."""
    run = reference_run(case, rtol, method)
    if run.path not in _REFERENCE:
        _REFERENCE[run.path] = run.load()
    return _REFERENCE[run.path]


def _reference(case: Case, t: np.ndarray, rtol: float, method: str) -> dict:
    p = reference_params(case)
    if case.n_masses == 0:
        hold = (t, x_signal(case)["x"]) if case.x_input else None
        out = rm.simulate(t, p, x_hold=hold, rtol=rtol, atol=rtol, method=method)
        if hold is not None:
            # the FMU's outputs at t_k+1 after fmi2DoStep(t_k, h) are those of
            # the input held over the step, x(t_k) (its left limit); the
            # reference samples the next piece's x(t_k+1): re-evaluate eqs. 2-3
            left = np.concatenate(([hold[1][0]], hold[1][:-1]))
            for i, (tk, ph, om, xk) in enumerate(zip(out["t"], out["phi"], out["omega"], left)):
                out["F_v1"][i], out["F_v2"][i] = rm.fibre_forces(tk, ph, om, p, xk)
                out["l_v1"][i], out["l_v2"][i] = rm.fibre_lengths(tk, ph, p, xk)
        out["elongation"] = np.stack((out["l_v1"], out["l_v2"])) - p.l_v0
        return out
    r = rpm.simulate(t, method="DOP853", rtol=rtol, atol=rtol * 1e-2, params=p)
    model = rpm.PointMassModel(p)
    first = np.array([model.segments(model.chain(tk, yk)).length[:, 0] for tk, yk in zip(r.t, r.y.T)]).T
    return {"t": r.t, "phi": r.phi, "F_v1": r.F_v1, "F_v2": r.F_v2, "elongation": first - p.L0}


def compared(case: Case, ref: dict) -> np.ndarray:
    """Mask of the compared points: all, or for a flip those until |phi|
    first passes 90 deg + FLIP_MARGIN_DEG (beyond, the pendulum winds round
    and the motion is chaotic)."""
    if not case.flip:
        return np.ones(ref["t"].size, dtype=bool)
    over = np.abs(ref["phi"]) > (90.0 + FLIP_MARGIN_DEG) * DEG
    assert over.any(), f"{case.id}: the reference does not flip within {case.stop} s"
    return np.arange(ref["t"].size) <= int(np.argmax(over))


def force_per_rad(n_masses: int) -> float:
    """N/rad: a first segment's tension per radian of angle error, stiffness
    (n + 1) k_v times the lever a d / l_eq, times 4 for the damping and the
    chain's dynamics (as test_fmu_point_mass)."""
    return 4.0 * (n_masses + 1) * 8264.0 * 1.2 * 0.75 / math.hypot(1.2, 0.75)


def bound_phi(case: Case, ref: dict, mask: np.ndarray) -> tuple[float, float | None]:
    """(bound [rad], C_case) of the case (module docstring)."""
    if case.interface == "ModelExchange":
        return ME_AMPLIFICATION * TOL_ME, None
    if case.n_masses:
        return accuracy_bound(TOL), None
    loose = run_reference(case, rtol=1e-6, method="RK45")
    c_case = float(np.max(np.abs(loose["phi"][mask] - ref["phi"][mask]))) / 1e-6
    return max(SCIPY_C, 3.0 * c_case) * TOL, c_case


def check(case: Case, fmu_dir, model_description, report) -> None:
    res = run_fmu(case, fmu_dir, model_description)
    t = res["time"]
    assert np.max(np.abs(t - grid(case.stop))) < 1e-9
    ref = run_reference(case)
    mask = compared(case, ref)
    bound, c_case = bound_phi(case, ref, mask)
    d_phi = float(np.max(np.abs(res["phi"][mask] - ref["phi"][mask])))
    # Eq. 2 jumps by b_v dl/dt where a (first) segment turns taut, so near
    # that instant the force is decided by the switch time, not by a defect:
    # an angle error within the bound moves D, and the elongation with it, by
    # up to d * bound, which shifts the switch (ME at rtol 1e-6: 0.75 m x 5e-4
    # rad = 3.8e-4 m, at 7 m/s about 0.05 ms, e.g. 29.8 N at t = 1.29 s of the
    # clamped case, where the reference is 6.7e-5 m past taut and the FMU,
    # 1.2e-4 rad off, still slack). Points that close to a switch, or within
    # the rounding band SWITCH_BAND (e.g. t = 0 with F_pre = 0), are left out.
    band = SWITCH_BAND + LEVER_D * bound
    d_f = 0.0
    for k, e in zip(("F_v1", "F_v2"), ref["elongation"], strict=True):
        keep = mask & (np.abs(e) > band)
        assert keep.sum() >= KEPT_FRACTION * mask.sum(), f"{k}: the switch band {band:.2e} m hides too many points"
        d_f = max(d_f, float(np.max(np.abs(res[k][keep] - ref[k][keep]))))
    f_bound = force_per_rad(case.n_masses) * bound
    swing = float(np.max(np.abs(ref["phi"][mask])))
    report[f"matrix {case.id}: 0-{t[mask][-1]:.3g} s, max|phi| [deg], |dphi| [rad] <= bound, C_case, |dF| [N] <= bound"] = [
        swing / DEG,
        d_phi,
        bound,
        c_case,
        d_f,
        f_bound,
    ]
    assert swing > 1e-4, "the case moves (the comparison is not trivial)"
    assert d_phi <= bound, f"|dphi| = {d_phi:.3e} rad > {bound:.3e}"
    assert d_f <= f_bound, f"|dF| = {d_f:.3e} N > {f_bound:.3e}"


def params(cases):
    return [
        pytest.param(c, id=c.id, marks=[pytest.mark.xfail(reason=c.xfail, strict=True)] if c.xfail else [])
        for c in cases
    ]


@pytest.mark.parametrize("case", params(MASSLESS))
def test_massless_case_matches_the_reference(case, fmu_dir, model_description, report):
    check(case, fmu_dir, model_description, report)


@pytest.mark.parametrize("case", params(POINT_MASS))
def test_point_mass_case_matches_the_reference(case, fmu_dir, model_description, report):
    check(case, fmu_dir, model_description, report)


# ---------------------------------------------------------------------------
# the preload's static quantities


PRELOADS = [
    {"n_masses": 0, "F_pre": 661.0},
    {"n_masses": 0, "F_pre_paper": 661.0},
    {"n_masses": 10, "F_pre_paper": 165.0},
    {"n_masses": 10, "F_pre_paper": 661.0},
    {"n_masses": 10, "F_pre_paper": 1033.0},
    {"n_masses": 2, "F_pre": 300.0, "F_pre_paper": 661.0},
]


@pytest.mark.parametrize("values", PRELOADS, ids=lambda v: ", ".join(f"{k}={x:g}" for k, x in v.items()))
def test_preload_static_tension_and_natural_frequency(values, fmu_dir, model_description, report):
    """At t = 0 (upright, at rest, x0 = 0) the first-segment tension is the
    static tension F_pre + (n + 1) F_pre_paper (the reference's chain at rest
    on the straight line: exact up to rounding, 1e-9 N of ~1e4 N), and the
    FMU's calculated f_natural is the reference's linearization of the
    massless model with that tension (reference_model.f_natural_analytic;
    the fibre weight is neglected, as f_natural's description says):
    closed forms, agreeing to rounding (1e-9 relative)."""
    from fmpy import simulate_fmu

    res = simulate_fmu(
        fmu_dir,
        model_description=model_description,
        stop_time=0.001,
        output_interval=0.001,
        start_values={**values, "x0": 0.0},
        output=["F_v1", "F_v2", "F_static", "f_natural"],
    )
    tension = static_tension(values)
    n = int(values.get("n_masses", 0))
    ref = rpm.PointMassModel(rpm.Params(n_masses=n, F_pre=tension, x0=0.0))
    y0 = ref.initial_state()
    ref_t = ref.first_segment_tensions(0.0, y0)
    fn = rm.f_natural_analytic(rm.Params(F_pre=tension))
    report[f"preload {values}: F_v1(0) FMU/ref [N], f_natural FMU/ref [Hz]"] = [
        float(res["F_v1"][0]),
        float(ref_t[0]),
        float(res["f_natural"][0]),
        fn,
    ]
    assert res["F_static"][0] == pytest.approx(tension, rel=1e-12)
    assert res["F_v1"][0] == pytest.approx(ref_t[0], abs=1e-9 * max(tension, 1.0))
    assert res["F_v2"][0] == pytest.approx(ref_t[1], abs=1e-9 * max(tension, 1.0))
    assert res["f_natural"][0] == pytest.approx(fn, rel=1e-9)
