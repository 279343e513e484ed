#!/usr/bin/env python3
"""Closed loop: a PD controller stabilises FibrePendulum after an initial deflection.

The controller moves both anchors together through the FMU's input ``x``
(``x0 = 0``: no harmonic excitation) with the law of the PdController FMU,

    x = clamp(-(Kp phi + Kd omega), -x_max, x_max),

whose gains are placed on the pendulum's linearised model (derivation: module
doc of examples/pd_controller/src/lib.rs and docs/examples.md, "Closed loop"):

    I_A phi'' = -K phi - c omega + B x,
    K = k_v (a d/l_eq)^2 - m g l/2,  c = b_v (a d/l_eq)^2,  B = k_v (a d/l_eq)^2 / d,
    Kp = (I_A w_c^2 - K)/B,  Kd = (2 zeta w_c I_A - c)/B,  w_c = 4/(zeta t_s).

Here the loop runs in Python over fmpy's ``FMU2Slave``, with a fixed
communication step and the controller evaluated between steps.  By default it
reproduces the coupling of a Jacobi master such as libcosim exactly
(``delay=1``): the pendulum steps over [t_k, t_k+1] with the command computed
from its outputs at t_k-1 (at t_0 and t_1 from the initial state, which the
master also sets during initialization), so examples/closed_loop_cosim.py,
the same loop through libcosim and PdController.fmu, gives the same
trajectory to the last bit.  ``delay=0`` uses the outputs at t_k.

    python examples/closed_loop.py                       # paper's point-mass model, 5 deg
    python examples/closed_loop.py --n-masses 0 --phi-start-deg 10 --out /tmp/cl.png

It prints the gains, the closed-loop poles (continuous design and the
sampled loop with its delay), the settling times and the peak effort, and
plots phi (controlled and uncontrolled) and the effort x(t) to ``--out``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shutil
import tempfile
from pathlib import Path

import numpy as np
from scipy.linalg import expm

REPO_ROOT = Path(__file__).resolve().parents[1]
PENDULUM_FMU = REPO_ROOT / "target" / "fmu" / "FibrePendulum.fmu"
CONTROLLER_FMU = REPO_ROOT / "target" / "fmu" / "PdController.fmu"

#: The design: damping ratio and 2 % settling time 4/(zeta w_c) of the closed loop.
ZETA = 0.7
SETTLING_TIME = 0.15  # [s]
#: Actuator limit [m]: 4 % of a, so the lever arms a +- x stay near the linear model's.
X_MAX = 0.05
#: The closed-loop case: deflection, communication step, duration.
PHI_START = math.radians(5.0)
STEP = 1e-3  # [s]
STOP_TIME = 2.0  # [s]
#: "Settled": |phi| below 2 % of the initial deflection.
SETTLED_FRACTION = 0.02


# ---------------------------------------------------------------------------
# design on the linearised model


@dataclasses.dataclass(frozen=True)
class Plant:
    """I_A phi'' = -K phi - c omega + B x about the upright position (no preload)."""

    i_a: float  # [kg m^2]
    k: float  # [N m/rad]
    c: float  # [N m s/rad]
    b: float  # [N m/m]

    @classmethod
    def from_parameters(cls, p: dict) -> Plant:
        """From the FMU's parameters (names of modelDescription.xml).

        With F_pre = 0 only the stretched fibre is taut and both give the same
        moment, so the moment is linear with one fibre's stiffness; a preload
        would make both act (another model), so it is refused here."""
        if p.get("F_pre", 0.0) != 0.0 or p.get("F_pre_paper", 0.0) != 0.0:
            raise ValueError("the linear model is derived for F_pre = F_pre_paper = 0")
        a, d = p["a"], p["d"]
        lever = a * d / math.hypot(a, d)  # dl/dphi of either fibre, and its lever arm about A
        return cls(
            i_a=p["I_A"],
            k=p["k_v"] * lever**2 - p["m"] * p["g"] * p["l"] / 2.0,
            c=p["b_v"] * lever**2,
            b=p["k_v"] * lever**2 / d,
        )

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """State-space A, b of s = (phi, omega), input x."""
        a = np.array([[0.0, 1.0], [-self.k / self.i_a, -self.c / self.i_a]])
        return a, np.array([0.0, self.b / self.i_a])


@dataclasses.dataclass(frozen=True)
class Gains:
    kp: float  # [m/rad]
    kd: float  # [m s/rad]
    x_max: float = X_MAX  # [m]

    def command(self, phi: float, omega: float) -> float:
        """The PdController law, in the same floating-point operations as its Rust code."""
        return min(max(-(self.kp * phi + self.kd * omega), -self.x_max), self.x_max)


def design(plant: Plant, zeta: float = ZETA, settling_time: float = SETTLING_TIME) -> Gains:
    """Gains that place the closed-loop poles at damping ratio ``zeta`` and natural frequency
    w_c = 4/(zeta t_s): I_A phi'' + (c + B Kd) omega + (K + B Kp) phi = 0."""
    w_c = 4.0 / (zeta * settling_time)
    return Gains(
        kp=(plant.i_a * w_c**2 - plant.k) / plant.b,
        kd=(2.0 * zeta * w_c * plant.i_a - plant.c) / plant.b,
    )


def continuous_poles(plant: Plant, gains: Gains | None) -> np.ndarray:
    """Eigenvalues [1/s] of the linear loop x = -(Kp phi + Kd omega) (open loop for None)."""
    a, b = plant.matrices()
    if gains is not None:
        a = a - np.outer(b, [gains.kp, gains.kd])
    return np.linalg.eigvals(a)


def sampled_poles(plant: Plant, gains: Gains, step: float, delay: int) -> np.ndarray:
    """Equivalent continuous poles log(z)/h [1/s] of the sampled loop: x held over each step
    (as the FMU holds its input, dx/dt = 0) and computed from the state ``delay`` steps
    earlier: the eigenvalues z of the discrete loop."""
    n = 2
    phi, gamma = discretise(plant, step)
    f = np.array([gains.kp, gains.kd])
    # State (s_k, s_k-1, ..., s_k-delay); x_k = -F s_k-delay.
    size = n * (delay + 1)
    loop = np.zeros((size, size))
    loop[:n, :n] = phi
    loop[:n, n * delay :] += -np.outer(gamma, f)
    loop[n:, :-n] = np.eye(n * delay)
    z = np.linalg.eigvals(loop)
    return np.log(z[np.abs(z) > 1e-12].astype(complex)) / step


def discretise(plant: Plant, step: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma): s_k+1 = Phi s_k + Gamma x_k for x held over the step, exactly:
    exp([[A, b], [0, 0]] h) = [[Phi, Gamma], [0, 1]]."""
    a, b = plant.matrices()
    m = np.zeros((3, 3))
    m[:2, :2], m[:2, 2] = a, b
    e = expm(m * step)
    return e[:2, :2], e[:2, 2]


def damping(poles: np.ndarray) -> tuple[float, float]:
    """(natural frequency [rad/s], damping ratio) of the slowest complex pair."""
    pair = poles[np.imag(poles) > 0]
    p = pair[np.argmax(np.real(pair))]
    return abs(p), -p.real / abs(p)


# ---------------------------------------------------------------------------
# simulation


def communication_points(stop_time: float, step: float) -> np.ndarray:
    """t_k = k h as libcosim's clock counts it (integer nanoseconds, converted to seconds)."""
    step_ns = round(step * 1e9)
    return np.arange(round(stop_time * 1e9) // step_ns + 1) * step_ns / 1e9


@dataclasses.dataclass
class Trajectory:
    t: np.ndarray  # communication points [s]
    phi: np.ndarray  # [rad] at t
    omega: np.ndarray  # [rad/s] at t
    x: np.ndarray  # [m]: the input held over [t_k, t_k+1] (last entry: the next command)

    def settling_time(self, bound: float) -> float:
        """First time after which |phi| stays below ``bound`` (inf if it never does)."""
        above = np.nonzero(np.abs(self.phi) >= bound)[0]
        if above.size == 0:
            return float(self.t[0])
        return float(self.t[above[-1] + 1]) if above[-1] + 1 < self.t.size else math.inf


def simulate_linear(
    plant: Plant, gains: Gains, phi_start: float, t: np.ndarray, delay: int = 1
) -> Trajectory:
    """The linear model in the same sampled loop as ``simulate`` (same hold, delay, clamp)."""
    phi, gamma = discretise(plant, t[1] - t[0])
    s = np.zeros((t.size, 2))
    s[0, 0] = phi_start
    x = np.zeros(t.size)
    x[0] = gains.command(*s[0])
    for k in range(t.size - 1):
        s[k + 1] = phi @ s[k] + gamma * x[k]
        x[k + 1] = gains.command(*s[max(k + 1 - delay, 0)])
    return Trajectory(t=t, phi=s[:, 0], omega=s[:, 1], x=x)


def fmu_parameters(fmu: Path, start_values: dict) -> dict:
    """Start values of the FMU's Real parameters, with ``start_values`` applied."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    p = {v.name: float(v.start) for v in md.modelVariables
         if v.causality == "parameter" and v.type in ("Real", "Float64")}  # FMI 2.0, FMI 3.0
    p.update({k: float(v) for k, v in start_values.items() if k in p})
    return p


def simulate(
    fmu: Path,
    gains: Gains | None,
    start_values: dict,
    stop_time: float = STOP_TIME,
    step: float = STEP,
    delay: int = 1,
    *,
    x_in_initialization: bool = True,
    transfer_before_first_step: bool = True,
    clock=None,
) -> Trajectory:
    """The loop over fmpy's FMU2Slave (``gains=None``: uncontrolled, x = 0).

    As libcosim does: no tolerance in fmi2SetupExperiment (the FMU's default,
    1e-4), start values before initialization, the first command set in
    initialization mode from the initial outputs, then x_k = law(s_max(k-delay, 0)).

    The other masters' couplings (tests/python/test_closed_loop_ssp.py):
    ``x_in_initialization=False``: the pendulum initializes with x = 0 (its point
    masses start on the lines to the undisplaced anchors) and gets the first
    command at the first step (Ecos, which transfers the connections once in
    initialization, while the controller's output is still law(0, 0) of its
    start inputs); ``transfer_before_first_step=False``: the
    controller sees zero inputs in its first step, so x = law(0, 0) = 0 until the
    first transfer after it (fmpy's simulate_ssp, which also does not set x in
    initialization).  ``clock(step, n) -> (t_k, h_k)``: the master's communication
    points and step sizes (default: libcosim's nanoseconds, communication_points)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    kinds = {v.name: v.type for v in md.modelVariables}
    unzipdir = extract(str(fmu), unzipdir=tempfile.mkdtemp(prefix="closed-loop-"))
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="pendulum",
    )
    try:
        slave.instantiate()
        for name, value in start_values.items():
            setter = {"Real": slave.setReal, "Integer": slave.setInteger, "Boolean": slave.setBoolean}[kinds[name]]
            setter([vr[name]], [value])
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        if clock is None:
            t = communication_points(stop_time, step)
            h = np.diff(t)
        else:
            t, h = clock(step, round(stop_time / step))
        s = np.empty((t.size, 2))
        x = np.zeros(t.size)
        s[0] = slave.getReal([vr["phi"], vr["omega"]])
        law = gains.command if gains is not None else (lambda phi, omega: 0.0)

        def seen(j: int) -> np.ndarray:
            """What the controller computes its command from: s_j (zeros before a first transfer)."""
            return s[j] if j > 0 or transfer_before_first_step else np.zeros(2)

        x[0] = law(*seen(0))
        if x_in_initialization:
            slave.setReal([vr["x"]], [x[0]])
        slave.exitInitializationMode()
        for k in range(t.size - 1):
            slave.setReal([vr["x"]], [x[k]])
            slave.doStep(currentCommunicationPoint=t[k], communicationStepSize=h[k])
            s[k + 1] = slave.getReal([vr["phi"], vr["omega"]])
            x[k + 1] = law(*seen(max(k + 1 - delay, 0)))
        slave.terminate()
        return Trajectory(t=t, phi=s[:, 0], omega=s[:, 1], x=x)
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)


def closed_loop_case(n_masses: int, phi_start: float) -> dict:
    """Start values of the case: no excitation, deflected by ``phi_start``."""
    return {"x0": 0.0, "phi_start": phi_start, "n_masses": n_masses}


# ---------------------------------------------------------------------------
# report and plot


def plot(controlled: Trajectory, free: Trajectory, gains: Gains, bound: float, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_phi, ax_x) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax_phi.plot(free.t, np.degrees(free.phi), color="0.6", lw=1, label="uncontrolled (x = 0)")
    ax_phi.plot(controlled.t, np.degrees(controlled.phi), color="C0", lw=1.5, label="PD controlled")
    for sign in (1, -1):
        ax_phi.axhline(sign * math.degrees(bound), color="C3", lw=0.8, ls=":")
    ax_phi.set_ylabel("phi [deg]")
    ax_phi.legend(loc="upper right")
    ax_phi.set_title(f"Kp = {gains.kp:.4g} m/rad, Kd = {gains.kd:.4g} m s/rad, |x| <= {gains.x_max:g} m")
    ax_x.step(controlled.t, 1e3 * controlled.x, where="post", color="C1", lw=1.2)
    for sign in (1, -1):
        ax_x.axhline(sign * 1e3 * gains.x_max, color="C3", lw=0.8, ls="--")
    ax_x.set_ylabel("controller effort x [mm]")
    ax_x.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=Path, default=PENDULUM_FMU)
    parser.add_argument("--n-masses", type=int, default=10, help="0: massless fibres (default: 10, the paper's)")
    parser.add_argument("--phi-start-deg", type=float, default=math.degrees(PHI_START))
    parser.add_argument("--stop-time", type=float, default=STOP_TIME)
    parser.add_argument("--step", type=float, default=STEP)
    parser.add_argument("--delay", type=int, default=1, choices=(0, 1), help="steps between output and command")
    parser.add_argument("--out", type=Path, default=Path("closed_loop.png"))
    args = parser.parse_args(argv)

    case = closed_loop_case(args.n_masses, math.radians(args.phi_start_deg))
    plant = Plant.from_parameters(fmu_parameters(args.fmu, case))
    gains = design(plant)
    w_n, zeta_0 = damping(continuous_poles(plant, None))
    print(f"plant: K = {plant.k:.2f} N m/rad, c = {plant.c:.4f} N m s/rad, B = {plant.b:.1f} N m/m")
    print(f"open loop: w_n = {w_n:.3f} rad/s ({w_n / (2 * math.pi):.3f} Hz), zeta = {zeta_0:.5f}")
    print(f"gains: Kp = {gains.kp!r} m/rad, Kd = {gains.kd!r} m s/rad, x_max = {gains.x_max} m")
    for label, poles in [
        ("continuous design", continuous_poles(plant, gains)),
        (f"sampled, h = {args.step:g} s, delay {args.delay}", sampled_poles(plant, gains, args.step, args.delay)),
    ]:
        w, z = damping(poles)
        shown = ", ".join(f"{p.real:.3f}{p.imag:+.3f}j" for p in sorted(poles, key=lambda p: p.imag))
        print(f"poles ({label}): {shown} [1/s]; w = {w:.3f} rad/s, zeta = {z:.4f}")

    bound = SETTLED_FRACTION * abs(case["phi_start"])
    controlled = simulate(args.fmu, gains, case, args.stop_time, args.step, args.delay)
    free = simulate(args.fmu, None, case, args.stop_time, args.step)
    print(
        f"|phi| < {math.degrees(bound):.3g} deg ({SETTLED_FRACTION:.0%} of phi_start) from "
        f"t = {controlled.settling_time(bound):.3f} s controlled, {free.settling_time(bound):.3f} s uncontrolled"
    )
    linear = simulate_linear(plant, gains, case["phi_start"], controlled.t, args.delay)
    deviation = np.max(np.abs(controlled.phi - linear.phi)) / abs(case["phi_start"])
    print(f"linear model of the same sampled loop: max |phi_FMU - phi_linear| = {deviation:.2%} of phi_start")
    print(f"peak effort |x| = {1e3 * np.max(np.abs(controlled.x)):.2f} mm (limit {1e3 * gains.x_max:g} mm)")
    plot(controlled, free, gains, bound, args.out)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
