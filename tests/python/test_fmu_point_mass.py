"""The point-mass fibre model of the FMU (the default, 10 masses of steel
wire) against the independent numpy implementation reference_point_mass.py.

Early times only: the fibres' transverse modes are undamped and the motion
is sensitive to every rounding, so late-time values of the point-mass model
are not converged at practical tolerances in any method (docs/solver.md, the prototype study);
over the first 0.5 s both converge."""

from __future__ import annotations

import numpy as np
import pytest


T_END = 0.5  # [s]
STEP = 1e-3  # [s]


@pytest.fixture(scope="module")
def reference(point_mass_reference):
    assert (point_mass_reference.t[-1], point_mass_reference.t[1]) == (T_END, STEP)
    return point_mass_reference


@pytest.fixture(scope="module")
def fmu_at(run):
    def _at(tol):
        return run(stop_time=T_END, step=STEP, tol=tol, start_values={"n_masses": 10})

    return _at


@pytest.mark.parametrize("tol, bound_phi, bound_force", [(1e-4, 5e-3, 100.0), (1e-8, 5e-7, 0.01)])
def test_point_mass_model_matches_the_reference(fmu_at, reference, report, tol, bound_phi, bound_force):
    """phi within 50 tol (the budget of accuracy_bound, conftest), the fibre
    forces within 50 tol times 2e4 N/rad (a fibre's force per radian of
    swing, k_v a d / l_eq ~ 5.3e3 N/rad, times ~4 for the segments' damping
    and the chain's dynamics). The reference is DOP853 at rtol 1e-10; its RHS
    is non-smooth at the switches it does not locate, yet at that tolerance
    it stays far below these bounds (measured: 3e-10 rad, 0.017 N at 1e-4;
    7e-13 rad, 4e-5 N at 1e-8: the FMU's explicit steps are bounded by
    stability, ~3e-5 s, not by the tolerance)."""
    res = fmu_at(tol)
    assert np.max(np.abs(res["time"] - reference.t)) < 1e-9
    d_phi = float(np.max(np.abs(res["phi"] - reference.phi)))
    d_f = float(max(np.max(np.abs(res["F_v1"] - reference.F_v1)), np.max(np.abs(res["F_v2"] - reference.F_v2))))
    report[f"point mass, 0..{T_END} s, tol {tol:g}: max |dphi| [rad], max |dF| [N]"] = [d_phi, d_f]
    assert d_phi <= bound_phi
    assert d_f <= bound_force
