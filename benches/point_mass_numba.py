"""numba-compiled right-hand side of the point-mass model for SUNDIALS CVODE
(scikit-sundae), in the chain-ordered state layout of
tests/python/reference_point_mass.py:

    y = [fibre 1 masses n .. 1 | phi, omega | fibre 2 masses 1 .. n],
    4 entries (x, y, vx, vy) per mass,

so that the Jacobian is banded (``reference_point_mass.jacobian_bandwidth``).
The same physics as the numpy reference, written as one loop along each fibre
without temporaries; ``check_against_reference`` compares the two.

The parameters travel in one float64 array whose last entry counts the calls
(every RHS evaluation, the ones of CVODE's difference-quotient Jacobian
included).  scikit-sundae 1.2.0 tests ``if userdata`` and so rejects a bare
numpy array as userdata: it is passed as a 1-tuple ``(values,)``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

import reference_point_mass as ref

(
    P_N,
    P_A,
    P_D,
    P_I_A,
    P_M,
    P_G,
    P_L,
    P_KS,
    P_BS,
    P_L0,
    P_MP,
    P_X0,
    P_W,
    P_PSI,
    P_X,
    P_CALLS,
) = range(16)


def pack_params(p: ref.Params) -> np.ndarray:
    """The parameter array of ``rhs`` (call counter at 0)."""
    values = np.zeros(16)
    values[P_N] = p.n_masses
    values[P_A] = p.a
    values[P_D] = p.d
    values[P_I_A] = p.I_A
    values[P_M] = p.m
    values[P_G] = p.g
    values[P_L] = p.l
    values[P_KS] = p.k_s
    values[P_BS] = p.b_s
    values[P_L0] = p.L0
    values[P_MP] = p.m_point
    values[P_X0] = p.x0
    values[P_W] = 2.0 * math.pi * p.f
    values[P_PSI] = p.psi
    values[P_X] = p.x
    return values


@njit(cache=False, fastmath=False)
def rhs(t, y, yp, userdata):
    """CVODE right-hand side f(t, y, yp, userdata): fills yp in place;
    userdata = (pack_params(...),)."""
    p = userdata[0]
    p[P_CALLS] += 1.0
    n = int(p[P_N])
    d, k_s, b_s, L0, m_p, g = p[P_D], p[P_KS], p[P_BS], p[P_L0], p[P_MP], p[P_G]
    phi = y[4 * n]
    omega = y[4 * n + 1]
    s, c = math.sin(phi), math.cos(phi)
    dx, dy, dvx, dvy = d * s, d * c, d * omega * c, -d * omega * s
    w = p[P_W]
    moment = 0.0
    for fibre in range(2):
        shift = 0.0 if fibre == 0 else p[P_PSI]
        anchor_x = (p[P_A] if fibre == 0 else -p[P_A]) + p[P_X] + p[P_X0] * math.sin(w * t + shift)
        anchor_vx = p[P_X0] * w * math.cos(w * t + shift)
        # node j (0 = D) and the force of segment j - 1 on it (towards j - 1)
        px, py, pvx, pvy = dx, dy, dvx, dvy
        back_x = back_y = 0.0
        for j in range(n + 1):
            if j < n:  # node j + 1 is mass j + 1 of this fibre
                k = 4 * (n - 1 - j) if fibre == 0 else 4 * n + 2 + 4 * j
                qx, qy, qvx, qvy = y[k], y[k + 1], y[k + 2], y[k + 3]
            else:
                qx, qy, qvx, qvy = anchor_x, 0.0, anchor_vx, 0.0
            ex, ey = qx - px, qy - py
            length = math.sqrt(ex * ex + ey * ey)
            ux, uy = ex / length, ey / length
            tension = 0.0
            if length > L0:
                tension = k_s * (length - L0) + b_s * (ux * (qvx - pvx) + uy * (qvy - pvy))
            fx, fy = tension * ux, tension * uy  # on node j, towards j + 1
            if j == 0:
                moment += dy * fx - dx * fy
            else:
                i = 4 * (n - j) if fibre == 0 else 4 * n + 2 + 4 * (j - 1)
                yp[i] = pvx
                yp[i + 1] = pvy
                yp[i + 2] = (fx - back_x) / m_p
                yp[i + 3] = (fy - back_y) / m_p - g
            back_x, back_y = fx, fy
            px, py, pvx, pvy = qx, qy, qvx, qvy
    yp[4 * n] = omega
    yp[4 * n + 1] = (moment + p[P_M] * g * 0.5 * p[P_L] * s) / p[P_I_A]


def check_against_reference(params: ref.Params, samples: int = 5, seed: int = 3) -> float:
    """Largest relative difference between this RHS and the numpy reference
    at the initial state and at perturbed states (also compiles ``rhs``)."""
    model = ref.PointMassModel(params)
    values = pack_params(params)
    rng = np.random.default_rng(seed)
    y0 = model.initial_state()
    worst = 0.0
    for k in range(samples):
        y = y0 if k == 0 else y0 + 1e-3 * rng.standard_normal(y0.size)
        t = 0.0137 * k
        expected = model.rhs(t, y)
        got = np.empty_like(y)
        rhs(t, y, got, (values,))
        scale = np.abs(expected).max() + 1e-300
        worst = max(worst, float(np.abs(got - expected).max() / scale))
    return worst
