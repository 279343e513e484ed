#!/usr/bin/env python3
"""The closed loop of examples/closed_loop.py as an SSP (System Structure and Parameterization) archive.

    python examples/closed_loop_ssp.py                 # writes target/fmu/closed_loop.ssp, runs it in 3 masters
    python examples/closed_loop_ssp.py --out X.ssp --no-run [--n-masses 0] [--consistent-inputs]

The archive holds FibrePendulum.fmu and PdController.fmu (``cargo run --release
-p fmu-build`` and ``-- --controller``) under resources/, their connections in
SystemStructure.ssd (pendulum.phi, pendulum.omega -> controller; controller.x ->
pendulum.x) and the parameter set ``closed_loop`` (resources/closed_loop.ssv,
bound to the system in the .ssd): the case of closed_loop.closed_loop_case (the
paper's point-mass fibres, no excitation, phi_start = 5 deg) and the gains of
closed_loop.design.  It runs unchanged in

* libcosim: ``CosimExecution.from_ssp_file(path, step_size=ns)`` (it applies the
  .ssd's parameter binding itself);
* Ecos: ``EcosSimulation(step_size=h, ssp_path=path)``, then
  ``sim.init(parameter_set="closed_loop")`` (a named set applies only so);
* fmpy: ``fmpy.ssp.simulation.simulate_ssp(path, ..., parameter_set=read_ssv(path,
  "resources/closed_loop.ssv"))`` (fmpy ignores the .ssd's bindings).

All three are Jacobi masters (the pendulum holds law(s_k-1) over [t_k, t_k+1]),
but they start differently: libcosim initializes the pendulum with the first
command law(s_0), Ecos with law(0, 0) = 0 (one transfer in initialization, from
the controller's start inputs), fmpy with 0 and holds 0 for two steps.  With the
point-mass fibres the initial state depends on x, so the trajectories differ by
~1e-3 rad; ``--consistent-inputs`` starts the controller's inputs at phi_start,
omega_start, and Ecos then agrees with libcosim.  Measured, with bit-exact
replays of each coupling: tests/python/test_closed_loop_ssp.py, docs/cross-check.md.
"""

from __future__ import annotations

import argparse
import math
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

import closed_loop as cl

SSP = cl.REPO_ROOT / "target" / "fmu" / "closed_loop.ssp"
PARAMETER_SET = "closed_loop"


def ssv_path(instance: str) -> str:
    return f"resources/{instance}.ssv"


NS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"')
#: instance -> (FMU in resources/, its connectors: name -> kind)
COMPONENTS = {
    "pendulum": ("FibrePendulum.fmu", {"x": "input", "phi": "output", "omega": "output"}),
    "controller": ("PdController.fmu", {"phi": "input", "omega": "input", "x": "output"}),
}
#: (start element, connector) -> (end element, connector)
CONNECTIONS = [
    (("pendulum", "phi"), ("controller", "phi")),
    (("pendulum", "omega"), ("controller", "omega")),
    (("controller", "x"), ("pendulum", "x")),
]


def parameters(pendulum_fmu: Path, case: dict, consistent_inputs: bool = False) -> dict:
    """instance -> {variable: value}: the case's start values and the designed gains.
    ``consistent_inputs``: also the controller's inputs phi, omega, as the pendulum's
    initial outputs (phi_start, omega_start), for a master that transfers the
    connections only once in initialization (Ecos: the pendulum then initializes
    with the first command instead of law(0, 0) = 0)."""
    gains = cl.design(cl.Plant.from_parameters(cl.fmu_parameters(pendulum_fmu, case)))
    controller = {"Kp": gains.kp, "Kd": gains.kd, "x_max": gains.x_max}
    if consistent_inputs:
        controller.update(phi=case.get("phi_start", 0.0), omega=case.get("omega_start", 0.0))
    return {"pendulum": dict(case), "controller": controller}


def ssv(values: dict) -> str:
    def typed(value) -> str:
        if isinstance(value, bool):
            return f'<ssv:Boolean value="{str(value).lower()}"/>'
        if isinstance(value, int):
            return f'<ssv:Integer value="{value}"/>'
        return f'<ssv:Real value="{float(value)!r}"/>'

    rows = "\n".join(f"    <ssv:Parameter name={quoteattr(name)}>{typed(v)}</ssv:Parameter>" for name, v in values.items())
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<ssv:ParameterSet {NS} version="1.0" name="{PARAMETER_SET}">\n'
            f"  <ssv:Parameters>\n{rows}\n  </ssv:Parameters>\n</ssv:ParameterSet>\n")


def ssd(stop_time: float) -> str:
    def component(name: str, fmu: str, connectors: dict) -> str:
        rows = "\n".join(f'          <ssd:Connector name="{c}" kind="{kind}"><ssc:Real/></ssd:Connector>'
                         for c, kind in connectors.items())
        return (f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="resources/{fmu}">\n'
                f"        <ssd:Connectors>\n{rows}\n        </ssd:Connectors>\n"
                "        <ssd:ParameterBindings>\n"
                f'          <ssd:ParameterBinding type="application/x-ssp-parameter-set" source="{ssv_path(name)}"/>\n'
                "        </ssd:ParameterBindings>\n      </ssd:Component>")

    elements = "\n".join(component(name, fmu, conns) for name, (fmu, conns) in COMPONENTS.items())
    connections = "\n".join(
        f'      <ssd:Connection startElement="{a}" startConnector="{ac}" endElement="{b}" endConnector="{bc}"/>'
        for (a, ac), (b, bc) in CONNECTIONS)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" {NS}
    version="1.0" name="ClosedLoop">
  <ssd:System name="ClosedLoop" description="FibrePendulum stabilised by PdController through its input x">
    <ssd:Elements>
{elements}
    </ssd:Elements>
    <ssd:Connections>
{connections}
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time!r}"/>
</ssd:SystemStructureDescription>
"""


def write_ssp(out: Path, pendulum_fmu: Path, controller_fmu: Path, case: dict, stop_time: float = cl.STOP_TIME,
              consistent_inputs: bool = False) -> Path:
    """Writes the .ssp archive (deterministic: fixed member order and dates)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    members = [("SystemStructure.ssd", ssd(stop_time).encode())]
    members += [(ssv_path(instance), ssv(values).encode())
                for instance, values in parameters(pendulum_fmu, case, consistent_inputs).items()]
    members += [(f"resources/{fmu}", path.read_bytes())
                for (fmu, _), path in zip(COMPONENTS.values(), (pendulum_fmu, controller_fmu))]
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members:
            z.writestr(zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0)), data, zipfile.ZIP_DEFLATED)
    return out


# ---------------------------------------------------------------------------
# the three masters


def run_libcosim(ssp: Path, step: float = cl.STEP, stop_time: float = cl.STOP_TIME) -> cl.Trajectory:
    """libcosim: phi, omega of the pendulum and x of the controller at t_0 .. t_N."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    from closed_loop_cosim import samples

    log_output_level(CosimLogLevel.WARNING)
    t = cl.communication_points(stop_time, step)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=round(step * 1e9))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    vr = {(i, v.name.decode()): v.reference for i in index.values() for v in execution.slave_variables(i)}
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    recorded = [("pendulum", "phi"), ("pendulum", "omega"), ("controller", "x")]
    for instance, name in recorded:
        observer.start_time_series(index[instance], vr[(index[instance], name)], CosimVariableType.REAL)
    if not execution.simulate_until(round(stop_time * 1e9)):
        raise RuntimeError("libcosim: the simulation failed (see its log)")
    series = {}
    for instance, name in recorded:
        times, values = samples(observer, index[instance], vr[(index[instance], name)], t.size)
        if not np.array_equal(np.asarray(times) / 1e9, t):
            raise RuntimeError(f"libcosim recorded {instance}.{name} at other times than t_k = k h")
        series[name] = np.asarray(values)
    return cl.Trajectory(t=t, phi=series["phi"], omega=series["omega"], x=series["x"])


def run_ecos(ssp: Path, step: float = cl.STEP, stop_time: float = cl.STOP_TIME) -> cl.Trajectory:
    """Ecos: the same, read after initialization and after each step."""
    from ecospy import EcosSimulation

    n = round(stop_time / step)
    t, rows = [], []
    with EcosSimulation(step_size=step, ssp_path=str(ssp)) as sim:
        if not sim.init(parameter_set=PARAMETER_SET):
            raise RuntimeError("Ecos: initialization failed")
        for k in range(n + 1):
            if k:
                sim.step()
            t.append(sim.get_time() if hasattr(sim, "get_time") else k * step)
            rows.append([sim.get_real("pendulum::phi"), sim.get_real("pendulum::omega"), sim.get_real("controller::x")])
        sim.terminate()
    phi, omega, x = np.array(rows).T
    return cl.Trajectory(t=np.array(t), phi=phi, omega=omega, x=x)


def run_fmpy(ssp: Path, step: float = cl.STEP, stop_time: float = cl.STOP_TIME) -> cl.Trajectory:
    """fmpy's simulate_ssp with the archive's parameter sets (fmpy reads none from
    the .ssd: merged here into one set with instance-prefixed names, as it expects).
    Its row k holds the connector values after the step from t_k (the outputs at
    t_k+1) and no row holds the initial outputs: returned at t_1 .. t_N."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    merged = None
    for instance in COMPONENTS:  # one set with the names prefixed by the instance, as simulate_ssp expects
        own = read_ssv(str(ssp), ssv_path(instance))
        for parameter in own.parameters:
            parameter.name = f"{instance}.{parameter.name}"
        if merged is None:
            merged = own
        else:
            merged.parameters += own.parameters
    res = simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=merged)
    # Its clock adds h per step (t_k is 1.1e-13 s below k h after 2000 steps of 1 ms), and
    # it steps while t < stop_time: one step more than stop_time/h.  Keep N = stop_time/h.
    res = res[: round(stop_time / step)]
    t = res["time"] + step
    return cl.Trajectory(t=t, phi=res["pendulum.phi"], omega=res["pendulum.omega"], x=res["controller.x"])


MASTERS = {"libcosim": run_libcosim, "ecos": run_ecos, "fmpy": run_fmpy}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=Path, default=cl.PENDULUM_FMU)
    parser.add_argument("--controller", type=Path, default=cl.CONTROLLER_FMU)
    parser.add_argument("--n-masses", type=int, default=10, help="0: massless fibres (default: 10, the paper's)")
    parser.add_argument("--phi-start-deg", type=float, default=math.degrees(cl.PHI_START))
    parser.add_argument("--out", type=Path, default=SSP)
    parser.add_argument("--consistent-inputs", action="store_true",
                        help="start the controller's inputs at the pendulum's initial outputs (Ecos then agrees with libcosim)")
    parser.add_argument("--no-run", action="store_true", help="only write the archive")
    args = parser.parse_args(argv)

    case = cl.closed_loop_case(args.n_masses, math.radians(args.phi_start_deg))
    write_ssp(args.out, args.fmu, args.controller, case, consistent_inputs=args.consistent_inputs)
    print(f"wrote {args.out}")
    if args.no_run:
        return
    runs = {name: run(args.out) for name, run in MASTERS.items()}
    base = runs["libcosim"]
    for name, r in runs.items():
        d = np.max(np.abs(r.phi - base.phi[base.t.size - r.t.size:]))  # fmpy starts at t_1
        print(f"{name:8s}: phi(2 s) = {r.phi[-1]:.6g} rad, max |x| = {np.max(np.abs(r.x)):.4g} m, "
              f"max |phi - phi_libcosim| = {d:.3g} rad")


if __name__ == "__main__":
    main()
