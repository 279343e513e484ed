"""The FMU's simulation results against the paper, closed-form results and the
independent reference model (reference_model.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import reference_model as rm
from conftest import accuracy_bound, frequency_from_crossings

DEG = rm.DEG
P = rm.Params()
T_CMP = 2.0  # [s] comparison window of the default case (see accuracy_bound)
STEP = 1e-3  # [s] communication step of the comparisons (DefaultExperiment)


def grid(stop: float, step: float) -> np.ndarray:
    n = int(round(stop / step))
    return np.linspace(0.0, stop, n + 1)


@pytest.fixture(scope="module")
def ref_default():
    """Reference solution of the default case on the 1e-3 grid, 0..2 s."""
    return rm.simulate(grid(T_CMP, STEP), P)


def max_error_vs_reference(res, ref) -> float:
    assert res["time"].size == ref["t"].size
    assert np.max(np.abs(res["time"] - ref["t"])) < 1e-9
    return float(np.max(np.abs(res["phi"] - ref["phi"])))


# ---------------------------------------------------------------------------
# default experiment


def test_default_experiment_runs_and_phi_stays_bounded(fmu_dir, model_description):
    """simulate_fmu with nothing but the FMU (DefaultExperiment: 0..10 s,
    tolerance 1e-4; fmpy's communication step 0.016 s) runs to the stop
    time with finite outputs, and the pendulum never passes the horizontal
    (the paper's cases without preload stay near upright: ~20 deg at most)."""
    from fmpy import simulate_fmu

    res = simulate_fmu(fmu_dir, model_description=model_description)
    t = res["time"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(10.0, abs=1e-9)
    for name in ("phi", "omega", "F_v1", "F_v2"):
        assert np.all(np.isfinite(res[name])), name
    assert np.max(np.abs(res["phi"])) < math.pi / 2


def test_default_experiment_maximum_matches_reference(fmu_dir, model_description, massless, report):
    """The default experiment of the massless model: the largest |phi| equals
    the reference's at the same sample times within the tolerance budget
    accuracy_bound(1e-4) (the maximum, 20.4 deg, is reached at ~2 s, the
    window the budget was set for)."""
    from fmpy import simulate_fmu

    res = simulate_fmu(fmu_dir, model_description=model_description, start_values=dict(massless))
    t = res["time"]
    assert t[-1] == pytest.approx(10.0, abs=1e-9)
    ref = rm.simulate(t, P)
    fmu_max = float(np.max(np.abs(res["phi"])))
    ref_max = float(np.max(np.abs(ref["phi"])))
    report["default experiment: max |phi| FMU / reference [deg]"] = [fmu_max / DEG, ref_max / DEG]
    assert fmu_max == pytest.approx(ref_max, abs=accuracy_bound(1e-4))


def test_outputs_are_consistent_with_the_state(run):
    """At every communication point the algebraic outputs follow from the
    state (phi, omega) and t: x_B = x_C = x0 sin(2 pi f t) (psi = 0), the
    lengths are eq. 3 and the forces eq. 2.  Only rounding separates them:
    1e-12 for positions/lengths (~1e4 roundings of O(1) m values), 1e-6 N for
    the forces (k_v = 8264 N/m times rounding of the lengths, plus b_v dl/dt).
    Where the elongation is within 1e-12 m of zero, the Heaviside switch is
    decided by rounding (l_i and l_v0 are ~1.4 m, computed along different
    paths): there either 0 or the taut value is accepted."""
    res = run(stop_time=T_CMP, step=STEP, tol=1e-4)
    t = res["time"]
    xb = P.x0 * np.sin(2 * math.pi * P.f * t)
    assert np.max(np.abs(res["x_B"] - xb)) < 1e-12
    assert np.max(np.abs(res["x_C"] - xb)) < 1e-12
    for i, (tt, ph, om) in enumerate(zip(t, res["phi"], res["omega"])):
        l1, l2 = rm.fibre_lengths(tt, ph, P)
        assert res["l_v1"][i] == pytest.approx(l1, rel=1e-12)
        assert res["l_v2"][i] == pytest.approx(l2, rel=1e-12)
        taut = rm.fibre_forces(tt, ph, om, P, taut=(True, True))
        heaviside = rm.fibre_forces(tt, ph, om, P)
        for F_fmu, F_taut, F_ref, li in zip((res["F_v1"][i], res["F_v2"][i]), taut, heaviside, (l1, l2)):
            if abs(li - P.l_v0) <= 1e-12:
                assert F_fmu == 0.0 or F_fmu == pytest.approx(F_taut, abs=1e-6)
            else:
                assert F_fmu == pytest.approx(F_ref, abs=1e-6)
    slack1 = res["l_v1"] <= P.l_v0
    assert np.all(res["F_v1"][slack1] == 0.0) and np.any(slack1)
    slack2 = res["l_v2"] <= P.l_v0
    assert np.all(res["F_v2"][slack2] == 0.0) and np.any(slack2)


# ---------------------------------------------------------------------------
# agreement with the reference model, default case (x0 = 0.02 m, f = 5 Hz)


#: [s] communication step of the convergence study: coarse, so that the
#: solver's step control and not the 1 ms grid sets the step size (at 1 ms
#: the massless model is resolved to ~1e-10 rad at every tolerance).
CONVERGENCE_STEP = 0.1


@pytest.fixture(scope="module")
def errors_by_tolerance(run, ref_default, report):
    """max |phi_FMU - phi_ref| over 0..2 s at the CONVERGENCE_STEP
    communication points, for several tolerances passed to fmi2SetupExperiment."""
    stride = int(round(CONVERGENCE_STEP / STEP))
    ref = {"t": ref_default["t"][::stride], "phi": ref_default["phi"][::stride]}
    errs = {}
    for tol in (1e-4, 1e-6, 1e-8, 1e-10):
        errs[tol] = max_error_vs_reference(run(stop_time=T_CMP, step=CONVERGENCE_STEP, tol=tol), ref)
    report["default case: max |phi_FMU - phi_ref| over 0..2 s [rad] by tolerance"] = {
        f"{k:g}": v for k, v in errs.items()
    }
    return errs


def test_agrees_with_reference_at_default_tolerance(errors_by_tolerance):
    """tol = 1e-4 (the paper's and the DefaultExperiment's): within
    accuracy_bound(1e-4) = 5e-3 rad (0.29 deg, 1.4 % of the 20 deg reached)."""
    assert errors_by_tolerance[1e-4] <= accuracy_bound(1e-4)


def test_agrees_with_reference_at_tight_tolerance(errors_by_tolerance):
    """tol = 1e-8: within accuracy_bound(1e-8) = 5e-7 rad.  The model
    equations being the same, only the solver error separates the FMU from
    the reference (run at 1e-10 with every slack/taut switch located), and a
    solver that honours its tolerance stays within C tol (see
    accuracy_bound)."""
    assert errors_by_tolerance[1e-8] <= accuracy_bound(1e-8)


def test_error_shrinks_with_tolerance(errors_by_tolerance):
    """Convergence: from tol 1e-4 to 1e-8 (10^4 smaller) the error must
    shrink at least 100 times.  A controller of the error per step gives
    error ~ tol (10^4), one of the error per unit step error ~ tol^(p/(p+1))
    (~1600 for p = 5); 100 (error ~ tol^0.5) is the least that can be called
    converging with the tolerance.  The event-located scipy solvers reach
    ~5000 here."""
    assert errors_by_tolerance[1e-8] <= errors_by_tolerance[1e-4] / 100.0


# ---------------------------------------------------------------------------
# free vibration and the natural frequency


@pytest.mark.parametrize("F_pre", [0.0, 165.0])
def test_free_vibration_frequency_matches_f_natural(run, report, F_pre):
    """x0 = 0, phi_start = 0.5 deg, 4 s at the default tolerance.

    * f_natural (calculated parameter) equals the closed form of
      reference_model.f_natural_analytic (F_pre = 0: only the stretched fibre
      acts, K = k_v (a d / l_eq)^2 - m g l/2; F_pre = 165 N: both fibres
      taut plus the preload's geometric term) to 1e-6 relative (room for a
      numerically differentiated linearization), and for F_pre = 0 it is the
      paper's 5.04 Hz to the 0.005 Hz of its last digit.
    * The frequency from the zero crossings of phi matches f_natural within
      0.5 %.  Expected deviation: F_pre = 0, -0.16 % (softening of the
      one-sided fibre at 0.5 deg, see test_reference_model); F_pre = 165 N,
      both fibres stay taut (the 0.5 deg swing stretches them by 5.5 mm
      against a 20 mm preload stretch), < 0.01 %.  The crossing times are
      interpolated between 1 ms samples (error << 1e-5 s per crossing)."""
    p = P.with_(x0=0.0, phi_start=0.5 * DEG, F_pre=F_pre)
    res = run(stop_time=4.0, step=STEP, tol=1e-4, start_values={"x0": 0.0, "phi_start": p.phi_start, "F_pre": F_pre},
              output=("phi", "f_natural", "l_v0"))
    f_nat = float(res["f_natural"][0])
    assert np.all(res["f_natural"] == f_nat)  # a parameter: constant
    assert res["l_v0"][0] == pytest.approx(p.l_v0, rel=1e-14)
    f_meas = frequency_from_crossings(res["time"], res["phi"])
    report[f"free vibration F_pre={F_pre:g} N: f_natural FMU / analytic, measured [Hz]"] = [
        f_nat, rm.f_natural_analytic(p), f_meas]
    assert f_nat == pytest.approx(rm.f_natural_analytic(p), rel=1e-6)
    if F_pre == 0.0:
        assert f_nat == pytest.approx(5.04, abs=0.005)
    assert f_meas == pytest.approx(f_nat, rel=0.005)


def test_f_natural_is_zero_when_upright_is_unstable(run):
    """Contract of f_natural: 0 when the linearized upright equilibrium is
    unstable.  k_v = 100 N/m: k_v (a d / l_eq)^2 = 40 N m < m g l/2 = 48 N m."""
    p = P.with_(k_v=100.0)
    assert rm.f_natural_analytic(p) == 0.0
    res = run(stop_time=0.01, step=STEP, tol=1e-4, start_values={"k_v": 100.0}, output=("f_natural",))
    assert res["f_natural"][0] == 0.0


# ---------------------------------------------------------------------------
# quasi-static excitation


def test_quasi_static_extremes_match_static_equilibrium(run, report):
    """f = 0.1 Hz, 20 s (tol 1e-8, step 1e-2).  Extremes after 10 s
    (maximum at 12.5 s, minimum at 17.5 s) against the exact static angle
    for anchors at +-x0 (root of the static torque with only the stretched
    fibre taut).  Tolerance reference_model.quasi_static_bound: dynamic
    amplification phi_s (f/f_n)^2 = 6e-4 deg plus what is left after 10 s
    of the free vibration started by the excitation (~0.03 deg e^-2.5),
    doubled: 0.006 deg; plus the solver budget accuracy_bound(1e-8) and the
    sampling of the peak, 1 - cos(pi f dt) ~ 5e-6 relative (both
    negligible)."""
    p = P.with_(f=0.1)
    res = run(stop_time=20.0, step=1e-2, tol=1e-8, start_values={"f": 0.1}, output=("phi",))
    late = res["time"] >= 10.0
    phi_max = float(res["phi"][late].max())
    phi_min = float(res["phi"][late].min())
    phi_s = rm.static_equilibrium(p.x0, p)
    bound = rm.quasi_static_bound(p, 10.0) + accuracy_bound(1e-8) + phi_s * (1 - math.cos(math.pi * p.f * 1e-2))
    report["quasi-static 0.1 Hz: FMU max / min, static [deg]"] = [phi_max / DEG, phi_min / DEG, phi_s / DEG]
    report["quasi-static 0.1 Hz: tolerance used [deg]"] = bound / DEG
    assert abs(phi_max - phi_s) <= bound
    assert abs(phi_min + phi_s) <= bound


def test_quasi_static_extremes_are_close_to_the_paper(run, report):
    """Paper, section 4: +-1.52 deg at quasi-static loading (x0 = 0.02 m).

    1.52 deg is close to the rigid-fibre small-angle value x0/d = 1.528 deg.
    The massless model's static angle is larger: fibre 2 (which holds the
    pendulum once fibre 1 goes slack) reaches its free length only at
    1.541 deg, and it has to stretch to hold gravity (+0.023 deg): 1.5645
    deg.  So |extreme - 1.52| may be up to (static - x0/d) + |x0/d - 1.52|
    (0.045 deg) plus the quasi-static tolerance of the previous test; this
    documents the paper comparison, the tight check is the previous test."""
    p = P.with_(f=0.1)
    res = run(stop_time=20.0, step=1e-2, tol=1e-8, start_values={"f": 0.1}, output=("phi",))
    late = res["time"] >= 10.0
    phi_s = rm.static_equilibrium(p.x0, p)
    paper = 1.52 * DEG
    rigid = p.x0 / p.d
    allowed = (phi_s - rigid) + abs(rigid - paper) + rm.quasi_static_bound(p, 10.0)
    for extreme in (float(res["phi"][late].max()), -float(res["phi"][late].min())):
        report.setdefault("quasi-static: |extreme| - paper's 1.52 deg [deg]", []).append((extreme - paper) / DEG)
        assert abs(extreme - paper) <= allowed


# ---------------------------------------------------------------------------
# independence of the communication step


@pytest.mark.parametrize("tol", [1e-4, 1e-8])
def test_result_does_not_depend_on_communication_step(run, report, tol):
    """Default case, 0..2 s, communication steps 1e-3 and 1e-2 s, compared at
    the common points (every 10 ms).  The internal steps are chosen by the
    solver, so only the solver error may differ: each run is within
    accuracy_bound(tol) of the true solution, so they are within twice that
    of each other.  (A comm-step-held excitation would differ by ~1e-1 rad,
    a solver stepping with the comm step by far more than 2 accuracy_bound.)"""
    fine = run(stop_time=T_CMP, step=1e-3, tol=tol)
    coarse = run(stop_time=T_CMP, step=1e-2, tol=tol)
    assert np.max(np.abs(fine["time"][::10] - coarse["time"])) < 1e-9
    diff = float(np.max(np.abs(fine["phi"][::10] - coarse["phi"])))
    report[f"comm step 1e-3 vs 1e-2 at tol {tol:g}: max |dphi| [rad]"] = diff
    assert diff <= 2.0 * accuracy_bound(tol)
