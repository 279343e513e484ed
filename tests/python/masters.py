"""One adapter per FMI master, all with the same tiny interface:

    run(fmu, params, step, stop, x_input=None) -> Samples

runs the Co-Simulation FMU from 0 to ``stop`` with the communication step
``step``, with the start values ``params`` (name -> Python value of the
variable's type: float, int for Integer, bool for Boolean), and returns the
outputs after each fmi2DoStep (k = 1 .. N, N = stop/step).  ``x_input(t)``,
when given, is set as the input ``x`` at each communication point t_k = k*step
before the step from t_k (all three masters do it that way, see the table
of docs/masters.md); it is evaluated on that nominal grid, not on a master's
own clock, so every master sets bit-identical input values.  x(t_0) is also
a start value (set before fmi2ExitInitializationMode): the point-mass fibres
start on the straight lines to the anchors displaced by it.  fmpy does that by
itself (it applies its input signal in initialization mode); libcosim and Ecos
only when x is given as an initial value or in the parameter set, which the
adapters do unless ``x_start=False``.

Masters:
* fmpy 0.3.32 (``simulate_fmu``): passes the tolerance it is given;
* libcosim (Open Simulation Platform, libcosimpy 0.0.6): passes no tolerance;
* Ecos (ecospy 0.7.2): passes no tolerance.
The FMU falls back to 1e-4 without a tolerance, so ``TOLERANCE`` = 1e-4 is
what fmpy is given here: then all three solve with the same tolerance.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Optional

import numpy as np

TOLERANCE = 1e-4  # the FMU's fallback (and its DefaultExperiment tolerance)
OUTPUTS = ("phi", "F_v1", "F_v2", "x_B")


@dataclasses.dataclass(frozen=True)
class Samples:
    """Outputs at the communication points t_1 .. t_N (the master's time)."""

    t: np.ndarray
    phi: np.ndarray
    F_v1: np.ndarray
    F_v2: np.ndarray
    x_B: np.ndarray

    @classmethod
    def from_rows(cls, t, rows) -> "Samples":
        cols = np.asarray(rows, dtype=np.float64).reshape(-1, len(OUTPUTS)).T
        return cls(np.asarray(t, dtype=np.float64), *cols)


XInput = Optional[Callable[[float], float]]


def steps(step: float, stop: float) -> int:
    n = round(stop / step)
    if abs(n * step - stop) > 1e-9 * stop:
        raise ValueError(f"stop = {stop} s is not a multiple of step = {step} s")
    return n


def nominal_inputs(x_input: XInput, step: float, n: int) -> Optional[np.ndarray]:
    """x(t_k) for k = 0 .. n-1, the values set before each step."""
    if x_input is None:
        return None
    return np.array([x_input(k * step) for k in range(n)])


def run_fmpy(fmu, params: dict, step: float, stop: float, x_input: XInput = None,
             tolerance: float = TOLERANCE) -> Samples:
    """fmpy's simulate_fmu: one fmi2DoStep per output_interval; an input
    signal sampled at the communication points is set exactly at them (its
    linear interpolation is evaluated at the sample times)."""
    from fmpy import simulate_fmu

    n = steps(step, stop)
    signal = None
    xs = nominal_inputs(x_input, step, n + 1)
    if xs is not None:
        signal = np.zeros(n + 1, dtype=[("time", np.float64), ("x", np.float64)])
        signal["time"] = grid_clock(step, n)[0]  # fmpy's own communication points
        signal["x"] = xs
    res = simulate_fmu(str(fmu), stop_time=stop, output_interval=step, relative_tolerance=tolerance,
                       start_values=dict(params), input=signal, output=list(OUTPUTS))
    return Samples.from_rows(res["time"][1:], np.column_stack([res[name][1:] for name in OUTPUTS]))


def start_values(params: dict, x_input: XInput, x_start: bool) -> dict:
    """params, plus x = x(t_0) when the input is driven and x_start is set."""
    return {**params, "x": float(x_input(0.0))} if x_input is not None and x_start else dict(params)


def run_libcosim(fmu, params: dict, step: float, stop: float, x_input: XInput = None,
                 x_start: bool = True) -> Samples:
    """libcosim's fixed-step execution (time in integer nanoseconds); start
    values as initial values, the input through an override manipulator,
    outputs from a last-value observer after each step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    n = steps(step, stop)
    step_ns = round(step * 1e9)
    execution = CosimExecution.from_step_size(step_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu), instance_name="pendulum")
    index = execution.add_local_slave(slave)
    observer = CosimObserver.create_last_value()
    manipulator = CosimManipulator.create_override()
    if not (execution.add_observer(observer) and execution.add_manipulator(manipulator)):
        raise RuntimeError("libcosim: could not add the observer or the manipulator")
    vr = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    setters = {bool: execution.boolean_initial_value, int: execution.integer_initial_value,
               float: execution.real_initial_value}
    for name, value in start_values(params, x_input, x_start).items():
        if not setters[type(value)](index, vr[name], value):
            raise RuntimeError(f"libcosim refused the initial value {name} = {value!r}")
    out_vrs = [vr[name] for name in OUTPUTS]
    xs = nominal_inputs(x_input, step, n)
    t, rows = [], []
    for k in range(n):
        if xs is not None and not manipulator.slave_real_values(index, [vr["x"]], [xs[k]]):
            raise RuntimeError("libcosim: could not override x")
        if not execution.step(1):
            raise RuntimeError(f"libcosim: step {k} failed: {execution.status()}")
        t.append(execution.status().current_time / 1e9)
        rows.append(observer.last_real_values(index, out_vrs))
    return Samples.from_rows(t, rows)


def run_ecos(fmu, params: dict, step: float, stop: float, x_input: XInput = None,
             x_start: bool = True) -> Samples:
    """Ecos' fixed-step simulation; start values as a parameter set (applied
    in initialization mode), the input set before each step, outputs read
    after it, variables named ``instance::variable``."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    n = steps(step, stop)
    structure = EcosSimulationStructure()
    structure.add_model("pendulum", str(fmu))
    structure.add_parameter_set(
        "start", {f"pendulum::{k}": v for k, v in start_values(params, x_input, x_start).items()})
    xs = nominal_inputs(x_input, step, n)
    t, rows = [], []
    with EcosSimulation(structure=structure, step_size=step) as sim:
        if not sim.init(parameter_set="start"):
            raise RuntimeError("Ecos: initialization failed")
        for k in range(n):
            if xs is not None:
                sim.set_real("pendulum::x", float(xs[k]))
            t.append(sim.step())
            rows.append([sim.get_real(f"pendulum::{name}") for name in OUTPUTS])
        sim.terminate()
    structure.free()
    return Samples.from_rows(t, rows)


MASTERS = {"fmpy": run_fmpy, "libcosim": run_libcosim, "ecos": run_ecos}


# ---------------------------------------------------------------------------
# what each master passes to the FMU (observed, see the table of docs/masters.md)


@dataclasses.dataclass(frozen=True)
class Calls:
    """The arguments a master gives the FMU: the tolerance of
    fmi2SetupExperiment (None: not defined), whether it defines the stop
    time, and its clock, the communication points t_0 .. t_N with the step
    sizes h_k of fmi2DoStep(t_k, h_k)."""

    tolerance: Optional[float]
    stop_time_defined: bool
    clock: Callable[[float, int], tuple[np.ndarray, np.ndarray]]


def grid_clock(step: float, n: int):
    """fmpy: t_k = k*step, h_k = t_{k+1} - t_k (rounded)."""
    t = np.arange(n + 1) * step
    return t, np.diff(t)


def nanosecond_clock(step: float, n: int):
    """libcosim: integer nanoseconds k*step_ns, converted to seconds as
    std::chrono does (count / 1e9); h_k = t_{k+1} - t_k."""
    step_ns = round(step * 1e9)
    t = np.arange(n + 1, dtype=np.int64) * step_ns / 1e9
    return t, np.diff(t)


def accumulated_clock(step: float, n: int):
    """Ecos: t_{k+1} = t_k + step, h_k = step."""
    t = np.zeros(n + 1)
    for k in range(n):
        t[k + 1] = t[k] + step
    return t, np.full(n, step)


CALLS = {
    "fmpy": Calls(tolerance=TOLERANCE, stop_time_defined=True, clock=grid_clock),
    "libcosim": Calls(tolerance=None, stop_time_defined=False, clock=nanosecond_clock),
    "ecos": Calls(tolerance=None, stop_time_defined=False, clock=accumulated_clock),
}


def replay(fmu_dir, model_description, calls: Calls, params: dict, step: float, stop: float,
           x_input: XInput = None, x_start: bool = True) -> Samples:
    """The call sequence of a master, made directly through fmpy's FMU2Slave:
    start values before initialization, x(t_k) before fmi2DoStep(t_k, h_k),
    outputs after it, with the master's clock and experiment arguments."""
    from fmpy.fmi2 import FMU2Slave

    n = steps(step, stop)
    t, h = calls.clock(step, n)
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=fmu_dir,
                    modelIdentifier=model_description.coSimulation.modelIdentifier, instanceName="replay")
    fmu.instantiate()
    fmu.setupExperiment(tolerance=calls.tolerance, startTime=0.0,
                        stopTime=stop if calls.stop_time_defined else None)
    setters = {bool: fmu.setBoolean, int: fmu.setInteger, float: fmu.setReal}
    for name, value in start_values(params, x_input, x_start).items():
        setters[type(value)]([vr[name]], [value])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    xs = nominal_inputs(x_input, step, n)
    out_vrs = [vr[name] for name in OUTPUTS]
    rows = []
    for k in range(n):
        if xs is not None:
            fmu.setReal([vr["x"]], [xs[k]])
        fmu.doStep(currentCommunicationPoint=t[k], communicationStepSize=h[k])
        rows.append(fmu.getReal(out_vrs))
    fmu.terminate()
    fmu.freeInstance()
    return Samples.from_rows(t[1:], rows)
