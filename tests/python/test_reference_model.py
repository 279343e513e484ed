"""Sanity checks of the reference model itself (no FMU needed).

The FMU tests trust reference_model.py, so it is checked here against closed
form results and against a second integration strategy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import reference_model as rm
from conftest import accuracy_bound, frequency_from_crossings

DEG = rm.DEG
P = rm.Params()


def test_paper_parameters():
    """Section 3 of the paper: b_v = 5e-4 k_v; l_eq from the geometry."""
    assert P.b_v == pytest.approx(4.132, rel=1e-12)
    assert P.l_eq == pytest.approx(math.sqrt(1.2**2 + 0.75**2), rel=1e-15)
    assert P.l_v0 == P.l_eq  # no preload


def test_fibre_lengths_are_eq3():
    """Eq. 3 of the paper, written independently of fibre_lengths()."""
    for t, phi in [(0.0, 0.0), (0.013, 0.1), (0.07, -0.4), (0.21, 1.0)]:
        x = P.x0 * math.sin(2 * math.pi * P.f * t)
        l1 = math.sqrt((P.d * math.cos(phi)) ** 2 + (P.a + x - P.d * math.sin(phi)) ** 2)
        l2 = math.sqrt((P.d * math.cos(phi)) ** 2 + (P.a - x + P.d * math.sin(phi)) ** 2)
        assert rm.fibre_lengths(t, phi, P) == pytest.approx((l1, l2), rel=1e-14)


def test_torque_is_eq1_for_small_angles():
    """For |phi| < 90 deg the signed torque equals eq. 1,
    F1 d sin(alpha1) - F2 d sin(alpha2) + m g l/2 sin(phi), with alpha_i the
    angle between the pendulum (A->D) and the fibre (D->anchor)."""
    for t, phi, omega in [(0.011, 0.02, 0.3), (0.05, -0.03, -1.0), (0.1, 0.5, 2.0)]:
        F1, F2 = rm.fibre_forces(t, phi, omega, P.with_(b_v=0.0))
        x_B, x_C, _, _ = rm.anchors(t, P)
        D = np.array([P.d * math.sin(phi), P.d * math.cos(phi)])
        B = np.array([P.a + x_B, 0.0])
        C = np.array([-P.a + x_C, 0.0])

        def sin_angle(u, v):
            return abs(u[0] * v[1] - u[1] * v[0]) / (np.linalg.norm(u) * np.linalg.norm(v))

        s1 = sin_angle(D, B - D)
        s2 = sin_angle(D, C - D)
        eq1 = F1 * P.d * s1 - F2 * P.d * s2 + P.m * P.g * P.l / 2 * math.sin(phi)
        acc = rm.rhs(t, [phi, omega], P.with_(b_v=0.0))[1]
        assert acc * P.I_A == pytest.approx(eq1, rel=1e-12, abs=1e-9)


def test_damping_can_make_a_taut_fibre_pull_negative():
    """Eq. 2 taken literally: H depends on the elongation only, so a taut
    fibre that shortens fast enough has a negative force."""
    phi = 1e-5  # fibre 2 stretched by ~ a d/l_eq * 1e-5 = 6.4e-6 m
    F1, F2 = rm.fibre_forces(0.0, phi, -1.0, P.with_(x0=0.0))
    assert F1 == 0.0
    assert F2 < 0.0


def test_f_natural_analytic_is_paper_value():
    """Paper, section 3: natural frequency of the linearized system 5.04 Hz
    (stated to 3 digits: tolerance 0.005 Hz = half a unit of the last digit)."""
    assert rm.f_natural_analytic(P) == pytest.approx(5.04, abs=0.005)


@pytest.mark.parametrize("F_pre", [0.0, 165.0])
def test_f_natural_analytic_matches_numerical_linearization(F_pre):
    """The closed form K of f_natural_analytic against a finite-difference
    derivative of the right-hand side (one-sided for F_pre = 0, where the
    torque has a kink at phi = 0).  Step 1e-7 rad: truncation error
    ~ 1e-7 relative (one-sided), rounding ~ 1e-16/1e-7; tolerance 1e-5."""
    p = P.with_(x0=0.0, b_v=0.0, F_pre=F_pre)
    h = 1e-7
    if F_pre == 0.0:
        k_plus = -rm.rhs(0.0, [h, 0.0], p)[1] / h
        k_minus = -rm.rhs(0.0, [-h, 0.0], p)[1] / -h
        assert k_plus == pytest.approx(k_minus, rel=1e-5)  # symmetric stiffness
        k = k_plus
    else:
        k = -(rm.rhs(0.0, [h, 0.0], p)[1] - rm.rhs(0.0, [-h, 0.0], p)[1]) / (2 * h)
    f_num = math.sqrt(k) / (2 * math.pi)
    assert f_num == pytest.approx(rm.f_natural_analytic(p), rel=1e-5)


def test_preload_raises_f_natural_like_the_paper():
    """Paper, section 4: at 165 N preload the excitation frequency of the
    extreme response rises to 7 Hz.  The linearized frequency with both fibres
    taut is 7.10 Hz; the paper's resonance value is read from a figure of a
    nonlinear (point-mass) model, so only 0.25 Hz agreement is expected."""
    assert rm.f_natural_analytic(P.with_(F_pre=165.0)) == pytest.approx(7.0, abs=0.25)


def test_two_integration_strategies_agree():
    """The event-located reference (restart at every slack/taut switch)
    against plain DOP853 at rtol = atol = 1e-13 that integrates across the
    switches: agreement to 1e-10 rad shows the event handling is right (the
    plain run's own error at 1e-13 was measured at ~5e-12)."""
    t = np.linspace(0.0, 2.0, 2001)
    ref = rm.simulate(t, P)
    plain = solve_ivp(rm.rhs, (0.0, 2.0), [0.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-13, t_eval=t, args=(P,))
    assert np.max(np.abs(plain.y[0] - ref["phi"])) < 1e-10
    # Radau (implicit, different error estimator) through the same events
    radau = rm.simulate(t, P, method="Radau")
    assert np.max(np.abs(radau["phi"] - ref["phi"])) < 1e-9


def test_reference_solver_error_scales_with_tolerance(report):
    """Backs up conftest.accuracy_bound: event-located scipy solvers run at
    rtol = atol = tol have a global error / tol ratio C well below 50 on the
    default case (first 2 s)."""
    t = np.linspace(0.0, 2.0, 2001)
    ref = rm.simulate(t, P)
    ratios = {}
    for method in ("DOP853", "RK45", "LSODA"):
        for tol in (1e-4, 1e-6, 1e-8):
            sol = rm.simulate(t, P, rtol=tol, atol=tol, method=method, max_step=np.inf)
            err = float(np.max(np.abs(sol["phi"] - ref["phi"])))
            ratios[f"{method}@{tol:g}"] = err / tol
            assert err <= accuracy_bound(tol) / 2.5, (method, tol, err)
    report["reference: scipy global error / tol (event-located)"] = {k: round(v, 2) for k, v in ratios.items()}


def test_energy_conserved_without_damping():
    """b_v = 0, no excitation: gravity and the fibres are conservative, so
    the total energy stays constant through the slack/taut switches.  5 deg
    amplitude (the fibres switch twice a period); with rtol = atol = 1e-10
    and ~2500 steps the relative drift stays < 1e-9 of the energy scale
    K phi0^2 / 2 ~ 12 J."""
    p = P.with_(b_v=0.0, x0=0.0, phi_start=5 * DEG)
    t = np.linspace(0.0, 5.0, 5001)
    sol = rm.simulate(t, p)
    e = np.array([rm.energy(tt, ph, om, p) for tt, ph, om in zip(t, sol["phi"], sol["omega"])])
    scale = rm.potential_energy(0.0, p.phi_start, p) - rm.potential_energy(0.0, 0.0, p)
    assert scale > 10.0
    assert np.max(np.abs(e - e[0])) / scale < 1e-9
    # it does oscillate through both fibres
    assert sol["F_v1"].max() > 0 and sol["F_v2"].max() > 0


def test_free_vibration_frequency_of_reference(report):
    """x0 = 0, phi_start = 0.5 deg.  The measured frequency is below the
    linearized one by the amplitude-dependent softening of a one-sided
    fibre: the torque of the stretched fibre is K phi (1 - beta |phi|) with
    beta = 1.5 (a d / l_eq) / l_eq (elongation and lever arm both shrink
    with phi), which lowers the frequency by (4 / 3 pi) beta A (first-order
    averaging; A <= 0.5 deg decays with zeta ~ 0.008).  The damping shift
    zeta^2 / 2 ~ 3e-5 is negligible."""
    p = P.with_(x0=0.0, phi_start=0.5 * DEG)
    t = np.linspace(0.0, 4.0, 4001)
    sol = rm.simulate(t, p)
    f = frequency_from_crossings(t, sol["phi"])
    fn = rm.f_natural_analytic(p)
    beta = 1.5 * rm.lever_gain(p) / p.l_eq
    max_shift = 4.0 / (3.0 * math.pi) * beta * p.phi_start
    shift = f / fn - 1.0
    report["reference: free vibration 0.5 deg frequency [Hz]"] = f
    assert -max_shift - 1e-4 <= shift <= 0.0
    assert abs(shift) < 0.005


def test_static_equilibrium_properties(report):
    """Static angle for anchors displaced by +-x0: zero torque, fibre 1
    slack and fibre 2 stretched (for +x0), symmetric, and beyond the
    rigid-fibre angle of fibre 2 by the stretch that holds gravity:
    dphi ~ (m g l/2 sin phi) / (k_v (d (a - x0) / l)^2)."""
    x0 = P.x0
    phi_s = rm.static_equilibrium(x0, P)
    assert rm.static_equilibrium(-x0, P) == pytest.approx(-phi_s, rel=1e-12)
    assert abs(rm.static_torque(phi_s, x0, P)) < 1e-9
    l1, l2 = rm.fibre_lengths(0.0, phi_s, P.with_(x0=0.0, x=x0))
    assert l1 < P.l_v0 < l2
    g1, g2 = rm.geometric_angles(x0, P)
    assert g1 < x0 / P.d < g2
    lever = P.d * (P.a - x0) / P.l_eq
    dphi = P.m * P.g * P.l / 2 * math.sin(g2) / (P.k_v * lever**2)
    assert phi_s - g2 == pytest.approx(dphi, rel=0.05)
    report["static equilibrium angle for x = x0 [deg]"] = phi_s / DEG
    report["rigid-fibre angles (fibre 1 / fibre 2 at free length), x0/d [deg]"] = [g1 / DEG, g2 / DEG, x0 / P.d / DEG]


def test_reference_quasi_static_extremes():
    """The quasi-static bound (used for the FMU) holds for the reference."""
    p = P.with_(f=0.1)
    t = np.linspace(0.0, 20.0, 2001)
    sol = rm.simulate(t, p)
    phi_s = rm.static_equilibrium(p.x0, p)
    late = t >= 10.0
    bound = rm.quasi_static_bound(p, 10.0)
    assert abs(sol["phi"][late].max() - phi_s) < bound
    assert abs(sol["phi"][late].min() + phi_s) < bound


def test_reference_zero_order_hold_error_is_first_order():
    """Input x(t) = x0 sin(2 pi f t) held over steps h (derivative 0) vs the
    internal excitation, b_v = 0 (so that neglecting dx/dt in the damping
    does not matter): the hold delays the excitation by h/2 on average, the
    error is proportional to h, and halving h halves it (to within the
    next-order term ~ omega h ~ 3 %; accepted: ratio 2 +- 10 %)."""
    p = P.with_(b_v=0.0)
    common = np.linspace(0.0, 2.0, 1001)
    internal = rm.simulate(common, p)
    errs = []
    for h in (1e-3, 5e-4):
        n = int(round(2.0 / h))
        tk = np.linspace(0.0, 2.0, n + 1)
        xk = p.x0 * np.sin(2 * math.pi * p.f * tk)
        held = rm.simulate(tk, p.with_(x0=0.0), x_hold=(tk, xk))
        errs.append(np.max(np.abs(np.interp(common, tk, held["phi"]) - internal["phi"])))
    assert 1.8 < errs[0] / errs[1] < 2.2
