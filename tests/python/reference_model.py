"""Independent reference implementation of the massless-fibre inverted pendulum.

Written from the paper (eqs. 1-4) and the FMU's interface description only; it
shares no code with the Rust FMU, so agreement between the two is evidence that
both implement the same equations.

Geometry (plane, y up): pivot A at the origin, fibre attachment
D = d (sin phi, cos phi), anchors B = (a + x_B, 0) and C = (-a + x_C, 0) with

    x_B(t) = x + x0 sin(2 pi f t),   x_C(t) = x + x0 sin(2 pi f t + psi).

Fibre i pulls D towards its anchor with the force of eq. 2,

    F_i = [k_v (l_i - l_v0) + b_v dl_i/dt] * H(l_i - l_v0),

(H of the elongation only: a taut fibre's damping may make F_i negative), with
l_v0 = l_eq - F_pre / k_v and l_eq = sqrt(a^2 + d^2).  With ``clamp_force``
(the FMU's parameter of that name: a fibre cannot push) the force is
max(F_i, 0) instead: zero where the damping term would make it negative.
That is continuous (a kink where F_i crosses 0), so it needs no event.

The generalized force of fibre i on phi is F_i (unit vector D->anchor) . dD/dphi:

    Q_1 = +F_1 d (a + x_B) cos(phi) / l_1,
    Q_2 = -F_2 d (a - x_C) cos(phi) / l_2,

which is eq. 1 (F d sin(alpha)) for |phi| < 90 deg, and gravity adds
m g (l/2) sin(phi).  So

    I_A phi'' = Q_1 + Q_2 + m g (l/2) sin(phi).

The input ``x`` of the FMU is piecewise constant in co-simulation, its time
derivative is taken as 0 (zero-order hold); ``simulate`` reproduces this with
``x_hold=(t_k, x_k)``.

Integration: the Heaviside switch makes the right-hand side discontinuous (with
b_v > 0 the force jumps by b_v dl/dt when a fibre becomes taut).  Instead of
relying on the step-size control to resolve the jump, the integrator runs in
segments with a fixed set of taut fibres (a smooth ODE) and locates every
slack/taut transition with an event function, then restarts in the new mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Optional, Sequence, Tuple

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Params:
    """Model parameters; defaults are the paper's values (section 3) and the
    FMU's start values."""

    l: float = 1.0  # pendulum length [m]
    a: float = 1.2  # horizontal distance of each anchor from A [m]
    d: float = 0.75  # distance A-D [m]
    I_A: float = 3.288  # moment of inertia about A [kg m^2]
    m: float = 9.864  # pendulum mass [kg]
    g: float = 9.81  # gravity [m/s^2]
    k_v: float = 8.264e3  # fibre stiffness [N/m]
    b_v: float = 5e-4 * 8.264e3  # fibre damping [N s/m] (= 4.132)
    F_pre: float = 0.0  # preload [N]
    clamp_force: bool = False  # F_i = max(eq. 2, 0): a fibre only pulls
    x0: float = 0.02  # excitation amplitude [m]
    f: float = 5.0  # excitation frequency [Hz]
    psi: float = 0.0  # phase shift of anchor C [rad] (FMU input)
    x: float = 0.0  # common anchor displacement [m] (FMU input), constant
    phi_start: float = 0.0  # [rad]
    omega_start: float = 0.0  # [rad/s]

    @property
    def l_eq(self) -> float:
        return math.hypot(self.a, self.d)

    @property
    def l_v0(self) -> float:
        return self.l_eq - self.F_pre / self.k_v

    def with_(self, **kw) -> "Params":
        return replace(self, **kw)


# --------------------------------------------------------------------------
# kinematics and forces


def anchors(t: float, p: Params, x_in: Optional[float] = None) -> Tuple[float, float, float, float]:
    """x_B, x_C and their time derivatives.  The input x is held (ZOH): its
    derivative is 0, only the harmonic part contributes to the velocity."""
    x = p.x if x_in is None else x_in
    w = 2.0 * math.pi * p.f
    x_B = x + p.x0 * math.sin(w * t)
    x_C = x + p.x0 * math.sin(w * t + p.psi)
    v_B = p.x0 * w * math.cos(w * t)
    v_C = p.x0 * w * math.cos(w * t + p.psi)
    return x_B, x_C, v_B, v_C


def fibre_lengths(t: float, phi: float, p: Params, x_in: Optional[float] = None) -> Tuple[float, float]:
    """Eq. 3: l_1 = |B - D|, l_2 = |C - D|."""
    x_B, x_C, _, _ = anchors(t, p, x_in)
    s, c = math.sin(phi), math.cos(phi)
    l1 = math.hypot(p.a + x_B - p.d * s, p.d * c)
    l2 = math.hypot(-p.a + x_C - p.d * s, p.d * c)
    return l1, l2


def fibre_state(t: float, phi: float, omega: float, p: Params, x_in: Optional[float] = None):
    """Lengths, length rates and lever arms of both fibres.

    Returns (l1, l2, dl1, dl2, r1, r2) with the generalized force of fibre i
    on phi being F_i * r_i (r_1 = d (a + x_B) cos(phi) / l_1,
    r_2 = -d (a - x_C) cos(phi) / l_2)."""
    x_B, x_C, v_B, v_C = anchors(t, p, x_in)
    s, c = math.sin(phi), math.cos(phi)
    d = p.d
    # fibre 1: vector D->B = (a + x_B - d s, -d c)
    u1 = p.a + x_B - d * s
    l1 = math.hypot(u1, d * c)
    # l1 dl1/dt = u1 (v_B - d c omega) + (d c)(-d s omega)... rearranged:
    dl1 = (u1 * v_B - d * (p.a + x_B) * c * omega) / l1
    r1 = d * (p.a + x_B) * c / l1
    # fibre 2: vector D->C = (-a + x_C - d s, -d c)
    u2 = -p.a + x_C - d * s
    l2 = math.hypot(u2, d * c)
    dl2 = (u2 * v_C + d * (p.a - x_C) * c * omega) / l2
    r2 = -d * (p.a - x_C) * c / l2
    return l1, l2, dl1, dl2, r1, r2


def fibre_forces(t: float, phi: float, omega: float, p: Params, x_in: Optional[float] = None,
                 taut: Optional[Tuple[bool, bool]] = None) -> Tuple[float, float]:
    """Eq. 2.  ``taut`` overrides the Heaviside switch (used by the segment-wise
    integrator); by default H(l_i - l_v0) with H(0) = 0."""
    l1, l2, dl1, dl2, _, _ = fibre_state(t, phi, omega, p, x_in)
    if taut is None:
        taut = (l1 > p.l_v0, l2 > p.l_v0)
    return _eq2(l1, dl1, taut[0], p), _eq2(l2, dl2, taut[1], p)


def _eq2(length: float, rate: float, taut: bool, p: Params) -> float:
    """Eq. 2 of one fibre (clamped at 0 with p.clamp_force)."""
    if not taut:
        return 0.0
    force = p.k_v * (length - p.l_v0) + p.b_v * rate
    return max(force, 0.0) if p.clamp_force else force


def rhs(t: float, y, p: Params, x_in: Optional[float] = None,
        taut: Optional[Tuple[bool, bool]] = None):
    """d/dt (phi, omega)."""
    phi, omega = float(y[0]), float(y[1])
    l1, l2, dl1, dl2, r1, r2 = fibre_state(t, phi, omega, p, x_in)
    if taut is None:
        taut = (l1 > p.l_v0, l2 > p.l_v0)
    F1, F2 = _eq2(l1, dl1, taut[0], p), _eq2(l2, dl2, taut[1], p)
    torque = F1 * r1 + F2 * r2 + p.m * p.g * 0.5 * p.l * math.sin(phi)
    return [omega, torque / p.I_A]


def potential_energy(t: float, phi: float, p: Params, x_in: Optional[float] = None) -> float:
    """Gravity + elastic energy of the taut fibres (for b_v = 0 checks)."""
    l1, l2 = fibre_lengths(t, phi, p, x_in)
    e = p.m * p.g * 0.5 * p.l * math.cos(phi)
    for li in (l1, l2):
        if li > p.l_v0:
            e += 0.5 * p.k_v * (li - p.l_v0) ** 2
    return e


def energy(t: float, phi: float, omega: float, p: Params, x_in: Optional[float] = None) -> float:
    return 0.5 * p.I_A * omega**2 + potential_energy(t, phi, p, x_in)


# --------------------------------------------------------------------------
# integration


_HYST = 1e-14


def _mode(t, phi, omega, p, x_in):
    """Which fibres are taut at (t, phi, omega): elongation > 0, or == 0 and
    growing (a fibre exactly at its free length that is being stretched)."""
    l1, l2, dl1, dl2, _, _ = fibre_state(t, phi, omega, p, x_in)
    e1, e2 = l1 - p.l_v0, l2 - p.l_v0
    eps = _HYST * p.l_eq
    t1 = e1 > eps or (abs(e1) <= eps and dl1 > 0)
    t2 = e2 > eps or (abs(e2) <= eps and dl2 > 0)
    return (t1, t2)


def simulate(t_eval: Sequence[float], p: Params = Params(), *, x_hold: Optional[Tuple[Sequence[float], Sequence[float]]] = None,
             rtol: float = 1e-10, atol: float = 1e-10, max_step: float = 1e-3, method: str = "DOP853"):
    """Simulate from t_eval[0] with (p.phi_start, p.omega_start).

    x_hold=(t_k, x_k): the input x is x_k on [t_k, t_{k+1}) with zero
    derivative (the FMU's zero-order hold in co-simulation); otherwise x = p.x.

    Returns a dict of numpy arrays: t, phi, omega, F_v1, F_v2, l_v1, l_v2.
    """
    t_eval = np.asarray(t_eval, dtype=float)
    t_start, t_stop = float(t_eval[0]), float(t_eval[-1])
    if x_hold is None:
        breaks = np.array([t_start, t_stop])
        values = np.array([p.x])
    else:
        tk = np.asarray(x_hold[0], dtype=float)
        xk = np.asarray(x_hold[1], dtype=float)
        keep = (tk >= t_start) & (tk < t_stop)
        breaks = np.concatenate([tk[keep], [t_stop]])
        values = xk[keep]
        if breaks[0] > t_start:
            raise ValueError("x_hold must start at t_eval[0]")

    y = np.array([p.phi_start, p.omega_start], dtype=float)
    ts, ys = [np.array([t_start])], [y.reshape(2, 1)]
    for k in range(len(values)):
        t0, t1 = float(breaks[k]), float(breaks[k + 1])
        y_end, out_t, out_y = _integrate_piece(t0, t1, y, p, float(values[k]), t_eval, rtol, atol, max_step, method)
        ts.extend(out_t)
        ys.extend(out_y)
        y = y_end
    t_all = np.concatenate(ts)
    y_all = np.concatenate(ys, axis=1)
    # keep one sample per requested time (a restart exactly on a t_eval
    # point could duplicate it)
    _, idx = np.unique(t_all, return_index=True)
    t_all, y_all = t_all[idx], y_all[:, idx]
    if t_all.size != t_eval.size or np.max(np.abs(t_all - t_eval)) > 1e-12 * max(1.0, abs(t_stop)):
        raise RuntimeError("reference integration did not produce every requested time")
    x_at = np.full(t_all.size, p.x) if x_hold is None else values[np.clip(np.searchsorted(breaks, t_all, side="right") - 1, 0, len(values) - 1)]
    F1 = np.empty(t_all.size)
    F2 = np.empty(t_all.size)
    L1 = np.empty(t_all.size)
    L2 = np.empty(t_all.size)
    for i, (tt, ph, om, xi) in enumerate(zip(t_all, y_all[0], y_all[1], x_at)):
        F1[i], F2[i] = fibre_forces(tt, ph, om, p, xi)
        L1[i], L2[i] = fibre_lengths(tt, ph, p, xi)
    return {"t": t_all, "phi": y_all[0], "omega": y_all[1], "F_v1": F1, "F_v2": F2, "l_v1": L1, "l_v2": L2}


def _next_mode(t, y, p, x_in, mode, k):
    """Mode after the located transition of fibre k: fibre k flips; the other
    fibre keeps its mode unless its elongation is already beyond the
    hysteresis band on the other side (both fibres reach their free length at
    the same angle when x_B = x_C, e.g. at phi = 0 without excitation: the two
    events are then only ~1e-14 s apart and the second one might be missed)."""
    ls = fibre_lengths(t, y[0], p, x_in)
    band = _HYST * p.l_eq
    new = []
    for i, m in enumerate(mode):
        if i == k:
            new.append(not m)
        else:
            e = ls[i] - p.l_v0
            new.append(True if e > band else False if e < -band else m)
    return tuple(new)


def _integrate_piece(t0, t1, y0, p, x_in, t_eval, rtol, atol, max_step, method):
    """Integrate [t0, t1] (constant input), restarting at slack/taut
    transitions; returns (y(t1), list of sample times, list of samples) for
    the t_eval points in (t0, t1]."""
    y = np.array(y0, dtype=float)
    t = t0
    out_t, out_y = [], []
    n_restarts = 0
    # taut/slack from the state at the start of the piece; afterwards every
    # located transition flips the mode of the fibre that caused it (deciding
    # from the state at the event would be ambiguous: there the elongation
    # is zero to rounding)
    mode = _mode(t, y[0], y[1], p, x_in)
    while True:

        def make_event(i, taut_now):
            # a hysteresis of _HYST (1e-14 l_eq, a force of ~1e-10 N) keeps
            # the event function strictly on the current mode's side at the
            # start of a segment, so that a fibre resting exactly at its free
            # length (e.g. the upright equilibrium) cannot trigger an event
            # at the start of every restart
            off = _HYST * p.l_eq if taut_now else -_HYST * p.l_eq

            def g(tt, yy, *_args):
                return fibre_lengths(tt, yy[0], p, x_in)[i] - p.l_v0 + off

            g.terminal = True
            g.direction = -1.0 if taut_now else 1.0
            return g

        events = [make_event(0, mode[0]), make_event(1, mode[1])]
        sol = solve_ivp(rhs, (t, t1), y, method=method, rtol=rtol, atol=atol,
                        max_step=max_step, events=events, args=(p, x_in, mode),
                        dense_output=True)
        if sol.status < 0:
            raise RuntimeError(sol.message)
        t_end = float(sol.t[-1])
        # samples requested in (t, t_end]
        sel = t_eval[(t_eval > t) & (t_eval <= t_end)]
        if sel.size:
            out_t.append(sel)
            out_y.append(sol.sol(sel))
        if sol.status == 1:
            hits = [(float(sol.t_events[k][0]), k) for k in (0, 1) if sol.t_events[k].size]
            t_hit, k = min(hits)
            y = np.array(sol.y_events[k][0], dtype=float)
            t = t_hit
            mode = _next_mode(t, y, p, x_in, mode, k)
            n_restarts += 1
            if n_restarts > 200000:
                raise RuntimeError("too many slack/taut transitions")
            if t >= t1:
                return y, out_t, out_y
        else:
            return np.array(sol.y[:, -1], dtype=float), out_t, out_y


# --------------------------------------------------------------------------
# analytic results


def lever_gain(p: Params) -> float:
    """|dl_i/dphi| at the upright equilibrium with x = 0: a d / l_eq."""
    return p.a * p.d / p.l_eq


def f_natural_analytic(p: Params) -> float:
    """Natural frequency [Hz] of the system linearized about phi = 0, x = 0.

    Fibre i has length l_i(phi) with |dl_i/dphi| = a d / l_eq at phi = 0 and
    lever arm r_i = +-a d cos(phi) / l_i.

    F_pre = 0: both fibres are exactly at their free length, so for phi > 0
    only fibre 2 (stretched) acts, for phi < 0 only fibre 1; either side has
    the same stiffness k_v (a d / l_eq)^2, and the piecewise-linear
    oscillator has the frequency of that stiffness:
        K = k_v (a d / l_eq)^2 - m g l / 2.
    F_pre > 0: both fibres taut; each contributes k_v (a d/l_eq)^2 and the
    preload's geometric term d(F_pre r_i)/dphi = -F_pre (a d)^2 / l_eq^3:
        K = 2 k_v (a d / l_eq)^2 - 2 F_pre (a d)^2 / l_eq^3 - m g l / 2.
    Returns 0 when K <= 0 (upright equilibrium unstable)."""
    G = lever_gain(p)
    K_grav = p.m * p.g * 0.5 * p.l
    if p.F_pre <= 0.0:
        K = p.k_v * G**2 - K_grav
    else:
        K = 2.0 * p.k_v * G**2 - 2.0 * p.F_pre * (p.a * p.d) ** 2 / p.l_eq**3 - K_grav
    if K <= 0.0:
        return 0.0
    return math.sqrt(K / p.I_A) / (2.0 * math.pi)


def static_torque(phi: float, x_shift: float, p: Params) -> float:
    """Static torque (omega = 0, no damping) with both anchors displaced by
    x_shift (x_B = x_C = x_shift) and the Heaviside switch of eq. 2."""
    q = p.with_(x0=0.0, x=x_shift, b_v=0.0)
    return rhs(0.0, [phi, 0.0], q)[1] * p.I_A


def static_equilibrium(x_shift: float, p: Params = Params()) -> float:
    """Static equilibrium angle [rad] for anchors displaced by x_shift.

    For F_pre = 0 and x_shift > 0 the fibre to B is slack at the equilibrium
    and only the fibre to C is stretched: it must hold back both the
    displacement and gravity, so the angle is slightly larger than the
    rigid-fibre geometric value."""
    sgn = 1.0 if x_shift >= 0 else -1.0
    # bracket: the torque is >= 0 (gravity, fibre to B) at phi = 0 and
    # strongly restoring at 3x the geometric angle
    hi = 3.0 * abs(x_shift) / p.d + 1e-6
    return sgn * brentq(lambda ph: static_torque(sgn * ph, x_shift, p) * sgn, 0.0, hi, xtol=1e-15, rtol=1e-14)


def geometric_angles(x_shift: float, p: Params = Params()) -> Tuple[float, float]:
    """Rigid-fibre angles for anchors displaced by x_shift > 0 (F_pre = 0):
    the angle at which fibre 1 reaches its free length (it is slack beyond)
    and at which fibre 2 does (it is stretched beyond).  Their mean is close
    to the small-angle value x0 / d."""
    a, d, x = p.a, p.d, x_shift
    s1 = x * (2 * a + x) / (2 * (a + x) * d)
    s2 = x * (2 * a - x) / (2 * (a - x) * d)
    return math.asin(s1), math.asin(s2)


def quasi_static_bound(p: Params, t_from: float) -> float:
    """Bound [rad] on |extreme of phi - static angle| for harmonic excitation
    at f << f_n, looking at extremes after t_from:

    * dynamic amplification: the response of an oscillator at f/f_n is the
      static one times 1/(1 - (f/f_n)^2), i.e. phi_s (f/f_n)^2 above it;
    * free-vibration transient: the pendulum starts at rest while the
      quasi-static motion starts with velocity phi_s 2 pi f, which excites a
      free vibration of amplitude phi_s 2 pi f / omega_n; it decays with
      sigma = c / (2 I_A), c = b_v (a d / l_eq)^2 the damping of the one taut
      fibre, to exp(-sigma t_from) of that.
    The sum is doubled: the damping estimate ignores the gravity-only dead
    zone near the slack/slack crossing and the geometric nonlinearity."""
    phi_s = static_equilibrium(p.x0, p)
    fn = f_natural_analytic(p)
    wn = 2 * math.pi * fn
    amplification = phi_s * (p.f / fn) ** 2
    sigma = p.b_v * lever_gain(p) ** 2 / (2 * p.I_A)
    transient = phi_s * 2 * math.pi * p.f / wn * math.exp(-sigma * t_from)
    return 2.0 * (amplification + transient)
