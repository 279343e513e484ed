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

The same adapters serve other FMUs and the cross-check importers
(examples/cross_check.py): ``outputs`` names the variables to record,
``inputs`` maps input names to functions of t (``x_input`` is
``inputs={"x": x_input}``), ``instance`` names the instance, and
``with_start=True`` records the outputs at t_0 too (after initialization).
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Optional

import numpy as np

TOLERANCE = 1e-4  # the FMU's fallback (and its DefaultExperiment tolerance)
OUTPUTS = ("phi", "F_v1", "F_v2", "x_B")


@dataclasses.dataclass(frozen=True)
class Samples:
    """Outputs at the communication points t_1 .. t_N (the master's time; t_0 .. t_N
    with ``with_start``): ``values[name]``, also readable as ``samples.name``."""

    t: np.ndarray
    values: dict

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__["values"][name]
        except KeyError:
            raise AttributeError(name) from None

    @classmethod
    def from_rows(cls, t, rows, names=OUTPUTS) -> "Samples":
        cols = np.asarray(rows, dtype=np.float64).reshape(-1, len(names)).T
        return cls(np.asarray(t, dtype=np.float64), dict(zip(names, cols)))


XInput = Optional[Callable[[float], float]]
Inputs = Optional[dict]  # input name -> function of t


def input_functions(x_input: XInput, inputs: Inputs) -> dict:
    """The driven inputs by name: ``inputs``, plus ``x`` from ``x_input``."""
    functions = dict(inputs or {})
    if x_input is not None:
        functions["x"] = x_input
    return functions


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
             tolerance: float = TOLERANCE, *, inputs: Inputs = None, signal=None, outputs=OUTPUTS,
             fmi_type: Optional[str] = None, with_start: bool = False) -> Samples:
    """fmpy's simulate_fmu: one fmi2DoStep per output_interval; an input
    signal sampled at the communication points is set exactly at them (its
    linear interpolation is evaluated at the sample times).  ``signal``, a
    structured array (time, inputs...), is passed to fmpy as it is instead,
    e.g. a cross-check _in.csv with repeated time stamps at its jumps, which
    fmpy applies right-continuously (after the event), also in Model Exchange
    (``fmi_type="ModelExchange"``: fmpy's CVODE at ``tolerance``, outputs at
    the communication points only, not at events)."""
    from fmpy import simulate_fmu

    n = steps(step, stop)
    functions = input_functions(x_input, inputs)
    if signal is None and functions:
        signal = np.zeros(n + 1, dtype=[("time", np.float64)] + [(name, np.float64) for name in functions])
        signal["time"] = grid_clock(step, n)[0]  # fmpy's own communication points
        for name, function in functions.items():
            signal[name] = nominal_inputs(function, step, n + 1)
    me = {"solver": "CVode", "record_events": False} if fmi_type == "ModelExchange" else {}
    res = simulate_fmu(str(fmu), stop_time=stop, output_interval=step, relative_tolerance=tolerance,
                       start_values=dict(params), input=signal, output=list(outputs), fmi_type=fmi_type, **me)
    first = 0 if with_start else 1
    return Samples.from_rows(res["time"][first:], np.column_stack([res[name][first:] for name in outputs]), outputs)


def start_values(params: dict, functions: dict, x_start: bool) -> dict:
    """params, plus each driven input's value at t_0 when x_start is set."""
    if not x_start:
        return dict(params)
    return {**params, **{name: float(function(0.0)) for name, function in functions.items()}}


def run_libcosim(fmu, params: dict, step: float, stop: float, x_input: XInput = None,
                 x_start: bool = True, *, inputs: Inputs = None, outputs=OUTPUTS, instance: str = "pendulum",
                 with_start: bool = False) -> Samples:
    """libcosim's fixed-step execution (time in integer nanoseconds); start
    values as initial values, the inputs through an override manipulator,
    outputs from a last-value observer after each step (at t_0 from a time
    series, whose step 0 holds the values after initialization)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    n = steps(step, stop)
    step_ns = round(step * 1e9)
    execution = CosimExecution.from_step_size(step_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu), instance_name=instance)
    index = execution.add_local_slave(slave)
    observer = CosimObserver.create_last_value()
    manipulator = CosimManipulator.create_override()
    if not (execution.add_observer(observer) and execution.add_manipulator(manipulator)):
        raise RuntimeError("libcosim: could not add the observer or the manipulator")
    vr = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    setters = {bool: execution.boolean_initial_value, int: execution.integer_initial_value,
               float: execution.real_initial_value}
    functions = input_functions(x_input, inputs)
    for name, value in start_values(params, functions, x_start).items():
        if not setters[type(value)](index, vr[name], value):
            raise RuntimeError(f"libcosim refused the initial value {name} = {value!r}")
    out_vrs = [vr[name] for name in outputs]
    series = None
    if with_start:
        series = CosimObserver.create_time_series()
        execution.add_observer(series)
        for reference in out_vrs:
            series.start_time_series(index, reference, CosimVariableType.REAL)
    in_vrs = [vr[name] for name in functions]
    xs = np.array([nominal_inputs(function, step, n) for function in functions.values()]).T
    t, rows = [], []
    for k in range(n):
        if in_vrs and not manipulator.slave_real_values(index, in_vrs, [float(v) for v in xs[k]]):
            raise RuntimeError(f"libcosim: could not override {list(functions)}")
        if not execution.step(1):
            raise RuntimeError(f"libcosim: step {k} failed: {execution.status()}")
        if series is not None and k == 0:
            t.append(0.0)
            rows.append([initial_sample(series, index, reference) for reference in out_vrs])
        t.append(execution.status().current_time / 1e9)
        rows.append(observer.last_real_values(index, out_vrs))
    return Samples.from_rows(t, rows, outputs)


def initial_sample(series, index: int, reference: int) -> float:
    """The value of step 0 (after initialization) from a libcosim time series.
    libcosimpy 0.0.6 trims an answer by the number of zero step numbers in it
    (examples/closed_loop_cosim.samples), so ask for two samples from step 0."""
    times, step_numbers, values = series.time_series_real_samples(index, reference, 0, 2)
    if not times or times[0] != 0 or step_numbers[0] != 0:
        raise RuntimeError(f"libcosim: no sample of step 0 for value reference {reference}")
    return values[0]


def run_ecos(fmu, params: dict, step: float, stop: float, x_input: XInput = None,
             x_start: bool = True, *, inputs: Inputs = None, outputs=OUTPUTS, instance: str = "pendulum",
             with_start: bool = False) -> Samples:
    """Ecos' fixed-step simulation; start values as a parameter set (applied
    in initialization mode), the inputs set before each step, outputs read
    after it (and after initialization), variables named ``instance::variable``."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    n = steps(step, stop)
    structure = EcosSimulationStructure()
    structure.add_model(instance, str(fmu))
    functions = input_functions(x_input, inputs)
    structure.add_parameter_set(
        "start", {f"{instance}::{k}": v for k, v in start_values(params, functions, x_start).items()})
    xs = {name: nominal_inputs(function, step, n) for name, function in functions.items()}
    t, rows = [], []

    def record(time: float) -> None:
        t.append(time)
        rows.append([sim.get_real(f"{instance}::{name}") for name in outputs])

    with EcosSimulation(structure=structure, step_size=step) as sim:
        if not sim.init(parameter_set="start"):
            raise RuntimeError("Ecos: initialization failed")
        if with_start:
            record(0.0)
        for k in range(n):
            for name, values in xs.items():
                sim.set_real(f"{instance}::{name}", float(values[k]))
            record(sim.step())
        sim.terminate()
    structure.free()
    return Samples.from_rows(t, rows, outputs)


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
    for name, value in start_values(params, input_functions(x_input, None), x_start).items():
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
