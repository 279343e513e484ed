#!/usr/bin/env python3
"""The closed loop of examples/closed_loop.py with both FMUs as FMI 3.0.

FibrePendulum-fmi3.fmu and PdController-fmi3.fmu (``cargo run --release -p
fmu-build`` and ``-- --controller`` package both beside their FMI 2.0 FMUs) are
coupled here in a Python master over fmpy's ``FMU3Slave``, with libcosim's
coupling (examples/closed_loop_cosim.py: a Jacobi master that steps both FMUs
over [t_k, t_k+1], then transfers phi, omega -> controller and x -> pendulum;
the first command law(s_0) is set in initialization mode; the clock counts
nanoseconds).  The pendulum's ``n_masses`` (a structural parameter in FMI 3.0)
is set in Configuration Mode.  The controller FMU computes the command, not
Python.  Both FMI versions run the same model code, so the FMI 3.0 loop must
give libcosim's FMI 2.0 trajectory to the last bit
(tests/python/test_closed_loop_fmi3.py; Ecos, which runs FMI 3.0 too, is
checked there with the SSP of examples/closed_loop_ssp.py).

    python examples/closed_loop_fmi3.py                   # paper's point-mass model, 5 deg
    python examples/closed_loop_fmi3.py --n-masses 0      # massless fibres
"""

from __future__ import annotations

import argparse
import math
import shutil
import tempfile
from contextlib import ExitStack, contextmanager
from pathlib import Path

import numpy as np

import closed_loop as cl

PENDULUM_FMU3 = cl.REPO_ROOT / "target" / "fmu" / "FibrePendulum-fmi3.fmu"
CONTROLLER_FMU3 = cl.REPO_ROOT / "target" / "fmu" / "PdController-fmi3.fmu"


class Slave:
    """One FMI 3.0 Co-Simulation instance, its variables by name."""

    def __init__(self, fmu: Path, instance_name: str, unzipdir: str):
        from fmpy import read_model_description
        from fmpy.fmi3 import FMU3Slave

        md = read_model_description(str(fmu))
        if md.fmiVersion != "3.0":
            raise ValueError(f"{fmu} is an FMI {md.fmiVersion} FMU: this loop runs FMI 3.0 FMUs")
        self.variables = {v.name: v for v in md.modelVariables}
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
        self.fmu.instantiate()

    def vr(self, *names: str) -> list[int]:
        return [self.variables[n].valueReference for n in names]

    def set(self, values: dict) -> None:
        """Start values: structural parameters in Configuration Mode, the others as they are."""
        structural = {n: v for n, v in values.items() if self.variables[n].causality == "structuralParameter"}
        if structural:
            self.fmu.enterConfigurationMode()
            self._set(structural)
            self.fmu.exitConfigurationMode()
        self._set({n: v for n, v in values.items() if n not in structural})

    def _set(self, values: dict) -> None:
        for name, value in values.items():
            setter = getattr(self.fmu, f"set{self.variables[name].type}")
            setter(self.vr(name), [value])

    def get(self, *names: str) -> list[float]:
        return list(self.fmu.getFloat64(self.vr(*names)))

    def step(self, t: float, h: float) -> None:
        _, terminate, _, _ = self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if terminate:
            raise RuntimeError(f"{self.fmu.instanceName}: the FMU asked to terminate at t = {t} s")


@contextmanager
def instance(fmu: Path, name: str):
    unzipdir = tempfile.mkdtemp(prefix=f"closed-loop-fmi3-{name}-")
    from fmpy import extract

    extract(str(fmu), unzipdir=unzipdir)
    slave = Slave(fmu, name, unzipdir)
    try:
        yield slave
        slave.fmu.terminate()
    finally:
        slave.fmu.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)


def simulate(pendulum_fmu: Path, controller_fmu: Path, gains: cl.Gains, start_values: dict,
             stop_time: float = cl.STOP_TIME, step: float = cl.STEP) -> cl.Trajectory:
    """The loop with libcosim's coupling; phi, omega at t_0 .. t_N and x at t_k, the command the
    pendulum holds over [t_k, t_k+1] (x_k = law(s_k-1), x_0 = x_1 = law(s_0))."""
    t = cl.communication_points(stop_time, step)
    h = np.diff(t)
    with ExitStack() as stack:
        pendulum = stack.enter_context(instance(pendulum_fmu, "pendulum"))
        controller = stack.enter_context(instance(controller_fmu, "controller"))
        pendulum.set(start_values)
        controller.set({"Kp": gains.kp, "Kd": gains.kd, "x_max": gains.x_max})
        for slave in (pendulum, controller):
            slave.fmu.enterInitializationMode(startTime=0.0)  # no tolerance: the FMU's default, as libcosim
        s = np.empty((t.size, 2))
        x = np.empty(t.size)
        s[0] = pendulum.get("phi", "omega")
        controller.set({"phi": s[0, 0], "omega": s[0, 1]})
        x[0] = controller.get("x")[0]
        pendulum.set({"x": x[0]})
        for slave in (pendulum, controller):
            slave.fmu.exitInitializationMode()
        for k in range(t.size - 1):
            pendulum.step(t[k], h[k])
            controller.step(t[k], h[k])
            s[k + 1] = pendulum.get("phi", "omega")
            x[k + 1] = controller.get("x")[0]  # law(s_k): its inputs are still those of the step
            pendulum.set({"x": x[k + 1]})
            controller.set({"phi": s[k + 1, 0], "omega": s[k + 1, 1]})
    return cl.Trajectory(t=t, phi=s[:, 0], omega=s[:, 1], x=x)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=Path, default=PENDULUM_FMU3)
    parser.add_argument("--controller", type=Path, default=CONTROLLER_FMU3)
    parser.add_argument("--n-masses", type=int, default=10, help="0: massless fibres (default: 10, the paper's)")
    parser.add_argument("--phi-start-deg", type=float, default=math.degrees(cl.PHI_START))
    args = parser.parse_args(argv)

    case = cl.closed_loop_case(args.n_masses, math.radians(args.phi_start_deg))
    gains = cl.design(cl.Plant.from_parameters(cl.fmu_parameters(args.fmu, case)))
    r = simulate(args.fmu, args.controller, gains, case)
    bound = cl.SETTLED_FRACTION * case["phi_start"]
    print(f"FMI 3.0 loop: phi(2 s) = {r.phi[-1]:.6g} rad, max |x| = {np.max(np.abs(r.x)):.4g} m, "
          f"settled (|phi| < {bound:.3g} rad) after {r.settling_time(bound):.3f} s")


if __name__ == "__main__":
    main()
