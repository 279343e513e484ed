"""Self-tests of the numpy point-mass reference (reference_point_mass.py).

They check the reference against physics, not against the FMU: conservation
of mechanical energy without damping and excitation, the massless-fibre limit
for a vanishing fibre mass, the scalar formulas of the paper for n = 0, and
the Jacobian bandwidth that banded solvers rely on.
"""

from __future__ import annotations

import numpy as np
import pytest

import reference_point_mass as ref

# A preload that keeps both fibres taut for the whole run (their tension stays
# between ~330 N and ~450 N at f = 2 Hz): the massless model has no state of
# its own for a slack fibre, so the n = 1 chain can only approach it there.
TAUT = {"F_pre": 400.0, "f": 2.0}


def energy_drift(params: ref.Params, t_end: float, rtol: float) -> float:
    """max |E(t) - E(0)| over a DOP853 run at ``rtol`` (atol = rtol / 100)."""
    model = ref.PointMassModel(params)
    sol = ref.solve_ivp(
        model.rhs,
        (0.0, t_end),
        model.initial_state(),
        method="DOP853",
        rtol=rtol,
        atol=1e-2 * rtol,
    )
    assert sol.status == 0, sol.message
    energy = np.array([model.energy(t, y) for t, y in zip(sol.t, sol.y.T)])
    return float(np.abs(energy - energy[0]).max())


CONSERVATIVE = ref.with_params(b_v=0.0, x0=0.0, phi_start=0.05, omega_start=0.3, n_masses=3)


def test_energy_is_conserved_without_damping_and_excitation():
    """With b_v = 0 and fixed anchors the model is conservative.

    The start (phi = 0.05 rad, 0.3 rad/s) stretches fibre 2 by ~4 J of
    elastic energy; the masses, released on straight lines, sag and swing,
    so segments go slack and taut (1 to 7 of 8 taut) and ~4 J move between
    kinetic, gravitational and elastic energy in 0.2 s.  A defect in the
    coupling (sign of the moment on the pendulum, k_s vs the elastic energy,
    the mass of a point) breaks the balance by a fraction of those 4 J.
    Integration error does not vanish: DOP853 at rtol = 1e-8 drifts by
    1.4e-6 J here (1.1e-4 J at 1e-6, 5e-9 J at 1e-10, so the drift is the
    integrator's and shrinks with the tolerance).  The tolerance 1e-5 J is 7x
    the measured drift and 2.5e-6 of the energy exchanged.
    """
    drift = energy_drift(CONSERVATIVE, 0.2, 1e-8)
    assert drift < 1e-5


def test_energy_test_detects_dissipation():
    """Negative control: the same run with the paper's damping loses far more
    than the tolerance of the conservation test (so that test can fail)."""
    drift = energy_drift(ref.with_params(CONSERVATIVE, b_v=4.132), 0.2, 1e-6)
    assert drift > 1e-2


def first_segment_mismatch(m_v: float, t: np.ndarray, massless: ref.Result) -> float:
    """max |F_v(n = 1, m_v) - F_v(massless)| over both fibres after 10 ms
    (the start transient of the chain decays at k_v/b_v = 2000 1/s)."""
    chain = ref.simulate(t, "LSODA", 1e-8, 1e-10, ref.with_params(n_masses=1, m_v=m_v, **TAUT))
    late = t >= 0.01
    return max(
        float(np.abs(chain.F_v1 - massless.F_v1)[late].max()),
        float(np.abs(chain.F_v2 - massless.F_v2)[late].max()),
    )


def test_single_mass_chain_approaches_massless_fibre():
    """n = 1: two Kelvin-Voigt segments of 2 k_v, 2 b_v in series act like one
    of k_v, b_v (the massless formula, eq. 2) when the middle mass vanishes.
    The difference is the d'Alembert and weight force of the mass, so it is
    first order in m_v: 2.4e-2 N at 1 g, 2.4e-3 N at 0.1 g (of ~400 N)."""
    t = np.linspace(0.0, 0.3, 301)
    massless = ref.simulate(t, "DOP853", 1e-10, 1e-12, ref.with_params(n_masses=0, **TAUT))
    assert min(massless.F_v1.min(), massless.F_v2.min()) > 100.0  # taut throughout
    heavy = first_segment_mismatch(1e-3, t, massless)
    light = first_segment_mismatch(1e-4, t, massless)
    assert light < 1e-2  # 2.5e-5 of the tension
    assert 5.0 < heavy / light < 20.0  # ~10: linear convergence in m_v


def massless_trajectory(params: ref.Params) -> tuple[ref.PointMassModel, ref.Result]:
    t = np.linspace(0.0, 2.0, 2001)
    return ref.PointMassModel(params), ref.simulate(t, "DOP853", 1e-8, 1e-10, params)


@pytest.mark.parametrize("case", [TAUT, {}], ids=["taut", "paper-default"])
def test_massless_tension_matches_scalar_formulas_of_the_paper(case):
    """n = 0: the vectorised chain (one segment of k_v, b_v, l_v0) gives the
    tensions of eqs. 2-3 along a trajectory.  In the paper's default case the
    fibres go slack; samples within 1e-9 m of l_v0 are skipped, where
    rounding decides H(0) and the tension jumps by b_v dl/dt."""
    model, run = massless_trajectory(ref.with_params(n_masses=0, **case))
    for t, y in zip(run.t, run.y.T):
        lengths = model.segments(model.chain(t, y)).length[:, 0]
        if np.abs(lengths - model.p.l_v0).min() < 1e-9:
            continue
        paper = ref.massless_tensions_paper(t, y[0], y[1], model.p)
        np.testing.assert_allclose(model.first_segment_tensions(t, y), paper, rtol=1e-12, atol=1e-9)


def numerical_bandwidth(n_masses: int) -> tuple[int, int]:
    """Bandwidth of a forward-difference Jacobian at a state with every
    segment taut (preloaded, masses shifted by up to 0.1 mm and moving)."""
    model = ref.PointMassModel(ref.with_params(n_masses=n_masses, F_pre=400.0))
    rng = np.random.default_rng(7)
    y = model.initial_state() + 1e-4 * rng.standard_normal(model.p.n_states)
    f0 = model.rhs(0.013, y)
    jac = np.empty((y.size, y.size))
    for j in range(y.size):
        step = 1e-7 * max(1.0, abs(y[j]))
        yj = y.copy()
        yj[j] += step
        jac[:, j] = (model.rhs(0.013, yj) - f0) / step
    rows, cols = np.nonzero(jac)
    return int((rows - cols).max()), int((cols - rows).max())


@pytest.mark.parametrize("n_masses", [1, 2, 10])
def test_jacobian_bandwidth_of_chain_ordering(n_masses):
    assert numerical_bandwidth(n_masses) == ref.jacobian_bandwidth(n_masses)


def test_initial_state_is_at_rest_on_straight_fibres():
    params = ref.with_params(phi_start=0.1, omega_start=0.2)
    model = ref.PointMassModel(params)
    y0 = model.initial_state()
    phi, omega, masses = model.unpack(y0)
    assert (phi, omega) == (0.1, 0.2)
    assert np.all(masses[..., 2:] == 0.0)
    seg = model.segments(model.chain(0.0, y0))
    # equal segments on each fibre, pointing the same way
    np.testing.assert_allclose(seg.length, seg.length[:, :1].repeat(params.n_segments, 1))
    np.testing.assert_allclose(seg.unit, seg.unit[:, :1].repeat(params.n_segments, 1), atol=1e-14)
    assert model.state_index(1, 1, 0) == 4 * (params.n_masses - 1)
    assert y0[model.state_index(2, 1, 1)] == masses[1, 0, 1]
