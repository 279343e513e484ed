"""Independent numpy reference of the point-mass fibre model of the FMU.

Written from the model specification (not from the Rust sources), as a careful
user would write it: one vectorised right-hand side over all segments of both
fibres, integrated with ``scipy.integrate.solve_ivp``.  Used by the pytest
suite (tests/python) and by the benchmark benches/compare.py.

Geometry (plane, y up): pivot A at the origin, the pendulum angle phi is
measured from the upright vertical, positive towards anchor B, and the fibre
attachment is D = d (sin phi, cos phi).  The anchors move horizontally:

    B = (a + x_B, 0),  x_B = x + x0 sin(2 pi f t)
    C = (-a + x_C, 0), x_C = x + x0 sin(2 pi f t + psi)

(x is the FMU input, held constant here).  Each fibre is a chain
D - m_1 - ... - m_n - anchor of n = n_masses point masses of m_v / n each and
n + 1 tension-only spring-dampers with

    T = [k_s (L - L0) + b_s dL/dt] H(L - L0),
    k_s = (n + 1) k_v,  b_s = (n + 1) b_v,  L0 = l_v0 / (n + 1),
    l_v0 = sqrt(a^2 + d^2) - F_pre / k_v,

so that the chain has the stiffness, damping and free length of one fibre of
the massless model (eqs. 1-4 of the paper, which is n = 0 here).  H(0) = 0 and
a taut segment's damping may make T negative (the FMU's clamp_force = false);
with ``clamp_force`` T = max(T, 0) (a segment only pulls).
Gravity -g acts on the point masses.  The pendulum obeys

    I_A phi'' = sum_fibres (D_y F_x - D_x F_y) + m g (l/2) sin phi,

with F = T_0 * (unit vector from D towards the fibre's first mass) the force
of the first segment on D (phi grows clockwise, hence the sign of the moment).
At t = 0 the masses are at rest, evenly spaced on the straight lines D-B and
D-C.  ``F_v1``/``F_v2`` are the first-segment tensions T_0 of fibres 1 (to B)
and 2 (to C).  ``F_pre`` is the FMU's parameter of that name (the static
tension of a fibre at the upright equilibrium, called F_static in the spec).

State layout (chain order, so that the Jacobian is banded):

    y = [fibre 1 masses n, n-1, ..., 1 | phi, omega | fibre 2 masses 1, ..., n]

with 4 entries (x, y, vx, vy) per mass: mass n of fibre 1 (next to B) comes
first, then along fibre 1 to D, the pendulum, then along fibre 2 to C.  Every
row couples only to the neighbouring masses, which gives the lower/upper
bandwidths of ``jacobian_bandwidth``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp


@dataclass(frozen=True)
class Params:
    """Model parameters; the defaults are the paper's steel-wire case and the
    FMU's start values (names as in modelDescription.xml)."""

    l: float = 1.0  # pendulum length [m]
    a: float = 1.2  # horizontal distance of each anchor from A [m]
    d: float = 0.75  # distance A-D [m]
    I_A: float = 3.288  # moment of inertia about A [kg m^2]
    m: float = 9.864  # pendulum mass [kg]
    g: float = 9.81  # gravitational acceleration [m/s^2]
    k_v: float = 8264.0  # axial stiffness of one fibre [N/m]
    b_v: float = 4.132  # axial damping of one fibre [N s/m]
    m_v: float = 0.017783  # mass of one fibre [kg]
    n_masses: int = 10  # point masses per fibre (0: massless fibres)
    F_pre: float = 0.0  # static tension at the upright equilibrium [N]
    clamp_force: bool = False  # T = max(T, 0): a segment only pulls
    x0: float = 0.02  # excitation amplitude [m]
    f: float = 5.0  # excitation frequency [Hz]
    psi: float = 0.0  # phase of anchor C against B [rad] (FMU input)
    x: float = 0.0  # common anchor displacement [m] (FMU input), constant
    phi_start: float = 0.0  # [rad]
    omega_start: float = 0.0  # [rad/s]

    @property
    def l_eq(self) -> float:
        """Fibre length D-B at the upright equilibrium."""
        return math.hypot(self.a, self.d)

    @property
    def l_v0(self) -> float:
        """Free length of one fibre."""
        return self.l_eq - self.F_pre / self.k_v

    @property
    def n_segments(self) -> int:
        return self.n_masses + 1

    @property
    def k_s(self) -> float:
        return self.n_segments * self.k_v

    @property
    def b_s(self) -> float:
        return self.n_segments * self.b_v

    @property
    def L0(self) -> float:
        """Free length of one segment."""
        return self.l_v0 / self.n_segments

    @property
    def m_point(self) -> float:
        """Mass of one point mass (0 for the massless model)."""
        return self.m_v / self.n_masses if self.n_masses else 0.0

    @property
    def n_states(self) -> int:
        return 2 + 8 * self.n_masses

    def start_values(self) -> dict[str, Any]:
        """The same case as FMU start values (for fmpy's ``start_values``);
        the inputs x and psi are not parameters and are left out."""
        names = "l a d I_A m g k_v b_v m_v F_pre x0 f phi_start omega_start".split()
        values: dict[str, Any] = {name: getattr(self, name) for name in names}
        values["n_masses"] = self.n_masses
        values["clamp_force"] = self.clamp_force
        return values


def jacobian_bandwidth(n_masses: int) -> tuple[int, int]:
    """(lower, upper) bandwidth of d rhs / d y in the chain-ordered layout.

    A mass row (vx', vy') depends on the positions and velocities of its two
    neighbours, 4..7 columns away: lower 7 (vy' on the previous mass's x),
    upper 5 (vx' on the next mass's vy).  omega' depends on the first mass of
    each fibre (lower 5, upper 4), the first masses on phi and omega (up to 5).
    """
    if n_masses == 0:
        return 1, 1
    if n_masses == 1:
        return 5, 4
    return 7, 5


@dataclass
class Chain:
    """Nodes of both fibres at one instant: index 0 = fibre 1 (to B),
    1 = fibre 2 (to C); along axis 1 from D (node 0) through the masses to
    the anchor (node n + 1)."""

    pos: np.ndarray  # (2, n + 2, 2)
    vel: np.ndarray  # (2, n + 2, 2)


@dataclass
class Segments:
    length: np.ndarray  # (2, n + 1)
    unit: np.ndarray  # (2, n + 1, 2), from node j towards node j + 1
    tension: np.ndarray  # (2, n + 1)


class PointMassModel:
    """Right-hand side, initial state and derived quantities for ``Params``."""

    def __init__(self, params: Params = Params()):
        if params.n_masses < 0:
            raise ValueError(f"n_masses = {params.n_masses} must be >= 0")
        self.p = params
        self.n = params.n_masses
        self.omega_f = 2.0 * math.pi * params.f
        self.gravity = np.array([0.0, -params.g])

    # ------------------------------------------------------------ layout

    def unpack(self, y: np.ndarray) -> tuple[float, float, np.ndarray]:
        """phi, omega and the masses as an array (2 fibres, n, 4: x y vx vy),
        each fibre ordered from D towards its anchor."""
        n = self.n
        f1 = y[: 4 * n].reshape(n, 4)[::-1]
        f2 = y[4 * n + 2 :].reshape(n, 4)
        return y[4 * n], y[4 * n + 1], np.stack((f1, f2))

    def pack(self, phi: float, omega: float, masses: np.ndarray) -> np.ndarray:
        """Inverse of ``unpack``."""
        n = self.n
        y = np.empty(self.p.n_states)
        y[: 4 * n] = masses[0][::-1].ravel()
        y[4 * n] = phi
        y[4 * n + 1] = omega
        y[4 * n + 2 :] = masses[1].ravel()
        return y

    def state_index(self, fibre: int, mass: int, component: int) -> int:
        """Index in y of ``component`` (0..3 = x, y, vx, vy) of point mass
        ``mass`` (1..n from D) of ``fibre`` (1 to B, 2 to C)."""
        n = self.n
        if fibre == 1:
            return 4 * (n - mass) + component
        return 4 * n + 2 + 4 * (mass - 1) + component

    # ------------------------------------------------------------ kinematics

    def anchors(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities of B and C, shape (2, 2) each."""
        p = self.p
        arg = self.omega_f * t
        x_b = p.x + p.x0 * math.sin(arg)
        x_c = p.x + p.x0 * math.sin(arg + p.psi)
        v_b = p.x0 * self.omega_f * math.cos(arg)
        v_c = p.x0 * self.omega_f * math.cos(arg + p.psi)
        pos = np.array([[p.a + x_b, 0.0], [-p.a + x_c, 0.0]])
        vel = np.array([[v_b, 0.0], [v_c, 0.0]])
        return pos, vel

    def attachment(self, phi: float, omega: float) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity of D."""
        s, c = math.sin(phi), math.cos(phi)
        d = self.p.d
        return np.array([d * s, d * c]), np.array([d * omega * c, -d * omega * s])

    def chain(self, t: float, y: np.ndarray) -> Chain:
        phi, omega, masses = self.unpack(y)
        d_pos, d_vel = self.attachment(phi, omega)
        a_pos, a_vel = self.anchors(t)
        pos = np.empty((2, self.n + 2, 2))
        vel = np.empty((2, self.n + 2, 2))
        pos[:, 0], vel[:, 0] = d_pos, d_vel
        pos[:, 1:-1], vel[:, 1:-1] = masses[..., :2], masses[..., 2:]
        pos[:, -1], vel[:, -1] = a_pos, a_vel
        return Chain(pos, vel)

    def segments(self, chain: Chain) -> Segments:
        p = self.p
        e = chain.pos[:, 1:] - chain.pos[:, :-1]
        length = np.sqrt(np.einsum("fsk,fsk->fs", e, e))
        unit = e / length[..., None]
        rate = np.einsum("fsk,fsk->fs", unit, chain.vel[:, 1:] - chain.vel[:, :-1])
        taut = length > p.L0
        tension = np.where(taut, p.k_s * (length - p.L0) + p.b_s * rate, 0.0)
        if p.clamp_force:
            tension = np.maximum(tension, 0.0)
        return Segments(length, unit, tension)

    # ------------------------------------------------------------ dynamics

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt in the chain-ordered layout."""
        p = self.p
        chain = self.chain(t, y)
        seg = self.segments(chain)
        force = seg.tension[..., None] * seg.unit  # on node j, towards j + 1
        d_pos = chain.pos[0, 0]
        f0 = force[:, 0].sum(axis=0)  # both first segments pull on D
        moment = d_pos[1] * f0[0] - d_pos[0] * f0[1]
        alpha = (moment + p.m * p.g * 0.5 * p.l * math.sin(y[4 * self.n])) / p.I_A
        deriv = np.empty((2, self.n, 4))
        if self.n:
            deriv[..., :2] = chain.vel[:, 1:-1]
            deriv[..., 2:] = (force[:, 1:] - force[:, :-1]) / p.m_point + self.gravity
        return self.pack(y[4 * self.n + 1], alpha, deriv)

    def initial_state(self) -> np.ndarray:
        """Pendulum at phi_start/omega_start, masses at rest evenly spaced on
        the straight lines from D to the anchors at t = 0."""
        p = self.p
        d_pos, _ = self.attachment(p.phi_start, p.omega_start)
        a_pos, _ = self.anchors(0.0)
        frac = np.arange(1, self.n + 1) / (self.n + 1)
        masses = np.zeros((2, self.n, 4))
        for i in range(2):
            masses[i, :, :2] = d_pos + frac[:, None] * (a_pos[i] - d_pos)
        return self.pack(p.phi_start, p.omega_start, masses)

    def first_segment_tensions(self, t: float, y: np.ndarray) -> np.ndarray:
        """(F_v1, F_v2): tension of the segment at D of each fibre."""
        return self.segments(self.chain(t, y)).tension[:, 0]

    def energy(self, t: float, y: np.ndarray) -> float:
        """Mechanical energy: kinetic energy of pendulum and masses, gravity
        of the pendulum (m g l/2 cos phi) and the masses, elastic energy of
        the taut segments.  Conserved for b_v = 0 and fixed anchors (x0 = 0)."""
        p = self.p
        phi, omega, masses = self.unpack(y)
        seg = self.segments(self.chain(t, y))
        stretch = np.maximum(seg.length - p.L0, 0.0)
        kinetic = 0.5 * p.I_A * omega**2 + 0.5 * p.m_point * np.sum(masses[..., 2:] ** 2)
        gravity = p.m * p.g * 0.5 * p.l * math.cos(phi) + p.m_point * p.g * np.sum(masses[..., 1])
        return float(kinetic + gravity + 0.5 * p.k_s * np.sum(stretch**2))


def massless_tensions_paper(t: float, phi: float, omega: float, p: Params) -> np.ndarray:
    """(F_v1, F_v2) of eqs. 2-4 of the paper, written out in scalars (valid for
    psi = 0, where both anchors move by the same x(t))."""
    w = 2.0 * math.pi * p.f
    x = p.x + p.x0 * math.sin(w * t)
    xdot = p.x0 * w * math.cos(w * t)
    s, c = math.sin(phi), math.cos(phi)
    dc, ds = p.d * c, p.d * s
    h1, h2 = p.a + x - ds, p.a - x + ds
    l1, l2 = math.hypot(dc, h1), math.hypot(dc, h2)
    # d/dt of eq. 3: d(dc)/dt = -ds omega, d(h1)/dt = xdot - dc omega
    l1dot = (dc * (-ds * omega) + h1 * (xdot - dc * omega)) / l1
    l2dot = (dc * (-ds * omega) + h2 * (-xdot + dc * omega)) / l2
    out = []
    for length, rate in ((l1, l1dot), (l2, l2dot)):
        taut = length > p.l_v0
        out.append((p.k_v * (length - p.l_v0) + p.b_v * rate) if taut else 0.0)
    return np.array(out)


@dataclass
class Result:
    t: np.ndarray
    phi: np.ndarray
    F_v1: np.ndarray
    F_v2: np.ndarray
    y: np.ndarray  # (n_states, len(t))
    nfev: int
    njev: int
    status: int
    message: str
    extra: dict = field(default_factory=dict)


def simulate(
    t_eval: np.ndarray,
    method: str = "LSODA",
    rtol: float = 1e-4,
    atol: float = 1e-4,
    params: Params = Params(),
    **solve_ivp_options: Any,
) -> Result:
    """Integrates from t = 0 to t_eval[-1] with solve_ivp and samples phi and
    the first-segment tensions at t_eval (solve_ivp's dense output, the
    integrator does not stop at the samples).  Raises if the solver fails."""
    t_eval = np.asarray(t_eval, dtype=float)
    model = PointMassModel(params)
    sol = solve_ivp(
        model.rhs,
        (0.0, float(t_eval[-1])),
        model.initial_state(),
        method=method,
        t_eval=t_eval,
        rtol=rtol,
        atol=atol,
        **solve_ivp_options,
    )
    if sol.status != 0:
        raise RuntimeError(f"solve_ivp({method}) failed: {sol.message}")
    tensions = np.array([model.first_segment_tensions(t, yk) for t, yk in zip(sol.t, sol.y.T)])
    return Result(
        t=sol.t,
        phi=sol.y[4 * params.n_masses],
        F_v1=tensions[:, 0],
        F_v2=tensions[:, 1],
        y=sol.y,
        nfev=int(sol.nfev),
        njev=int(sol.njev),
        status=int(sol.status),
        message=str(sol.message),
    )


def with_params(base: Params = Params(), **changes: Any) -> Params:
    """``base`` with some fields changed (dataclasses.replace)."""
    return replace(base, **changes)
