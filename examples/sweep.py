#!/usr/bin/env python3
"""Extremes-vs-frequency sweeps of the FibrePendulum FMU on a dask cluster.

For every excitation frequency ``f`` the packaged FMU is simulated from 0 to
``--stop-time`` with the communication step ``--step``; the extremes of the
pendulum angle phi and the peaks of the fibre forces F_v1, F_v2 over every
communication point of the run go into one CSV row.

    python examples/sweep.py --freqs 0.1:10:0.1 --set F_pre=0 --set n_masses=0 \\
        --out /tmp/p0.csv --plot /tmp/p0.png
    python examples/sweep.py --freqs log:0.1:200:50 --scheduler tcp://HOST:8786 --out p.csv

The runs go to ``dask.distributed``: a ``LocalCluster`` on this machine's
cores (one process per core, one thread each) or, with ``--scheduler``, an
existing cluster.  Each worker receives the FMU once (a worker plugin carries
its bytes), extracts it, instantiates one ``fmpy.fmi2.FMU2Slave``, calls
``reset()`` between runs and frees the instance when the worker (or the
sweep) ends.  A run drives that instance with ``doStep`` on the same
communication points as ``fmpy.simulate_fmu(output_interval=step)``.

CSV columns: f [Hz], phi_min_deg, phi_max_deg, F_v1_max [N], F_v2_max [N],
flipped (|phi| > 90 deg at a communication point), one column per ``--set``
parameter, stop_time, step, tolerance, and t_end (= stop_time unless the FMU
discarded a step).  Rows are appended to ``--out`` as the runs complete
(flushed per row); a rerun with the same arguments computes only the
frequencies that the file does not already hold for the same parameter
values, stop time, step and tolerance.  Without ``--out`` the CSV goes to
stdout.  Progress and the summary go to stderr; a mistake (bad name or value,
unreachable scheduler) is one line there and exit status 1.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import difflib
import hashlib
import io
import logging
import math
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import uuid
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import TextIO

from distributed import WorkerPlugin
from fmpy.fmi1 import FMICallException

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = REPO_ROOT / "target" / "fmu" / "FibrePendulum.fmu"
DEG_PER_RAD = 180.0 / math.pi
FLIP_DEG = 90.0
SWEPT = "f"
OUTPUTS = ("phi", "F_v1", "F_v2")
RESULT_COLUMNS = ("f", "phi_min_deg", "phi_max_deg", "F_v1_max", "F_v2_max", "flipped")
SETTING_COLUMNS = ("stop_time", "step", "tolerance")
TRAILING_COLUMNS = ("t_end",)
CONNECT_TIMEOUT = 5.0
WORKER_WAIT = 30.0
PROG = "sweep.py"


class SweepError(Exception):
    """A problem the user can fix: reported as one line, exit status 1."""


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One ``--set NAME=VALUE``, parsed to the variable's FMI type."""

    name: str
    vr: int
    kind: str  # "Real", "Integer" or "Boolean"
    value: float | int | bool
    unit: str = ""
    given: str = ""  # the text of the command line, for messages

    @property
    def option(self) -> str:
        """``--set NAME=VALUE`` as the user typed it."""
        return f"--set {self.name}={self.given or self.text}"

    @property
    def text(self) -> str:
        """The value as written to the CSV (canonical: reparses to itself)."""
        return format_value(self.kind, self.value)


@dataclasses.dataclass(frozen=True)
class Settings:
    """Experiment settings shared by every run of a sweep."""

    stop_time: float
    step: float
    tolerance: float


# ---------------------------------------------------------------------------
# command-line values


def _round_sig(x: float, digits: int = 12) -> float:
    """x rounded to ``digits`` significant digits (0.30000000000000004 -> 0.3)."""
    return float(f"{x:.{digits}g}")


FREQ_FORMS = "START:STOP:STEP, log:START:STOP:N or a number"


def _numbers(spec: str, parts: Sequence[str], count: int) -> list[float]:
    """``count`` numbers of a ``--freqs`` value, or a SweepError."""
    try:
        if len(parts) != count:
            raise ValueError
        return [float(p) for p in parts]
    except ValueError:
        raise SweepError(f"--freqs {spec}: expected {FREQ_FORMS}") from None


def parse_freq_spec(spec: str) -> list[float]:
    """Frequencies [Hz] of one ``--freqs`` value.

    ``START:STOP:STEP`` is START, START+STEP, ... up to STOP inclusive;
    ``log:START:STOP:N`` is N log-spaced points from START to STOP inclusive;
    a single number is that frequency.
    """
    parts = spec.strip().split(":")
    if parts[0].lower() == "log":
        start, stop, n = _numbers(spec, parts[1:], 3)
        if not (0 < start < stop) or n != int(n) or n < 2:
            raise SweepError(f"--freqs {spec}: need 0 < START < STOP and an integer N >= 2")
        ratio = (stop / start) ** (1.0 / (n - 1))
        return [_round_sig(start * ratio**i) for i in range(int(n) - 1)] + [stop]
    if len(parts) == 1:
        return _numbers(spec, parts, 1)
    start, stop, step = _numbers(spec, parts, 3)
    if step <= 0 or stop < start:
        raise SweepError(f"--freqs {spec}: need STEP > 0 and STOP >= START")
    count = math.floor((stop - start) / step + 1e-9) + 1
    return [_round_sig(start + i * step) for i in range(count)]


def parse_freqs(specs: Iterable[str]) -> list[float]:
    """Sorted, de-duplicated union of all ``--freqs`` values."""
    freqs: set[float] = set()
    for spec in specs:
        freqs.update(parse_freq_spec(spec))
    if not freqs:
        raise SweepError("no frequencies: give at least one --freqs START:STOP:STEP")
    bad = [f for f in freqs if not math.isfinite(f) or f < 0]
    if bad:
        raise SweepError(f"--freqs: frequencies must be finite and >= 0, got {min(bad):g}")
    return sorted(freqs)


def format_value(kind: str, value) -> str:
    """Canonical text of a value of FMI type ``kind``."""
    if kind == "Boolean":
        return "true" if value else "false"
    if kind == "Integer":
        return str(int(value))
    return repr(float(value))


def parse_value(kind: str, text: str, name: str) -> float | int | bool:
    """``text`` parsed as a value of FMI type ``kind`` for variable ``name``."""
    t = text.strip().lower()
    if kind == "Boolean" and t in ("true", "1", "false", "0"):
        return t in ("true", "1")
    try:
        if kind == "Real":
            return float(t)
        if kind == "Integer":
            return int(t)
    except ValueError:
        pass
    hint = {"Real": "a number", "Integer": "an integer", "Boolean": "true or false"}.get(kind, "a value")
    article = "an" if kind[0] in "AEIOU" else "a"
    raise SweepError(f"--set {name}={text}: {name} is {article} {kind} parameter, expected {hint}")


def _not_a_parameter(item: str, name: str, var, settable: Sequence[str]) -> SweepError:
    """The error for ``--set`` of an unknown name or a non-parameter, with
    the closest parameter names (or all of them)."""
    if var is not None:
        article = "an" if var.causality[0] in "aeiou" else "a"
        what = f"{name} is {article} {var.causality}, not a parameter"
    else:
        what = f"unknown parameter {name!r}"
    close = difflib.get_close_matches(name, settable, n=4, cutoff=0.5)
    if close:
        return SweepError(f"--set {item}: {what} (close matches: {', '.join(close)})")
    return SweepError(f"--set {item}: {what} (parameters: {', '.join(settable)})")


def parse_sets(items: Sequence[str], model_description) -> list[Parameter]:
    """``--set NAME=VALUE`` items as Parameters, in model-description order
    (so the CSV's columns do not depend on the order of the options).

    Unknown names get the closest parameter names in the message; outputs,
    calculated parameters and the swept frequency are refused.
    """
    variables = {v.name: v for v in model_description.modelVariables}
    settable = [v.name for v in model_description.modelVariables if v.causality == "parameter" and v.name != SWEPT]
    chosen: dict[str, Parameter] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise SweepError(f"--set {item}: expected NAME=VALUE")
        if name == SWEPT:
            raise SweepError(f"--set {item}: {SWEPT} is the swept frequency, give it with --freqs")
        var = variables.get(name)
        if var is None or var.causality != "parameter":
            raise _not_a_parameter(item, name, var, settable)
        if var.type not in ("Real", "Integer", "Boolean"):
            raise SweepError(f"--set {item}: {name} is of type {var.type}, which this sweep cannot set")
        value = parse_value(var.type, text, name)
        chosen[name] = Parameter(name, var.valueReference, var.type, value, var.unit or "", text.strip())
    order = {v.name: i for i, v in enumerate(model_description.modelVariables)}
    return sorted(chosen.values(), key=lambda p: order[p.name])


def experiment_settings(args, model_description) -> Settings:
    """Settings from the command line, defaults from the DefaultExperiment."""
    exp = model_description.defaultExperiment
    step = args.step if args.step is not None else (exp.stepSize if exp and exp.stepSize else 1e-3)
    tol = args.tolerance if args.tolerance is not None else (exp.tolerance if exp and exp.tolerance else 1e-4)
    settings = Settings(float(args.stop_time), float(step), float(tol))
    if not (settings.stop_time > 0 and math.isfinite(settings.stop_time)):
        raise SweepError(f"--stop-time {args.stop_time}: must be > 0")
    if not (0 < settings.step <= settings.stop_time):
        raise SweepError(f"--step {settings.step:g}: must be > 0 and <= the stop time")
    if not (settings.tolerance > 0):
        raise SweepError(f"--tolerance {settings.tolerance:g}: must be > 0")
    return settings


# ---------------------------------------------------------------------------
# one FMU instance and its runs


def communication_points(stop_time: float, step: float) -> Iterable[tuple[float, float]]:
    """(t, h) of each doStep from 0 to stop_time, as fmpy's simulate_fmu
    computes them for a co-simulation FMU with ``output_interval=step`` (the
    same arithmetic, so both give the same step sequence and results)."""
    t, n = 0.0, 0
    while not (t > stop_time or math.isclose(t, stop_time)):
        regular = (n + 1) * step
        nxt = regular
        if nxt > stop_time and not math.isclose(nxt, stop_time):
            nxt = stop_time
        yield t, nxt - t
        t = nxt
        if math.isclose(t, regular):
            n += 1


def _logger_callbacks(log: Callable) -> object:
    """fmi2CallbackFunctions whose logger calls ``log(env, instance, status,
    category, message)`` with the message formatted (fmpy's printf proxy)."""
    from ctypes import byref

    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    return cb


class Extremes:
    """Running min/max of phi and maxima of F_v1, F_v2 over the sampled points."""

    def __init__(self, phi: float, f1: float, f2: float):
        self.lo = self.hi = phi
        self.f1_max, self.f2_max = f1, f2

    def add(self, phi: float, f1: float, f2: float) -> None:
        self.lo, self.hi = min(self.lo, phi), max(self.hi, phi)
        self.f1_max, self.f2_max = max(self.f1_max, f1), max(self.f2_max, f2)

    def columns(self) -> dict:
        """The CSV's result columns (numbers) except f."""
        lo, hi = self.lo * DEG_PER_RAD, self.hi * DEG_PER_RAD
        return {
            "phi_min_deg": lo,
            "phi_max_deg": hi,
            "F_v1_max": self.f1_max,
            "F_v2_max": self.f2_max,
            "flipped": max(abs(lo), abs(hi)) > FLIP_DEG,
        }


class FmuRunner:
    """One extracted FMU with one FMU2Slave instance, reused for every run.

    ``run()`` resets the instance (after its first run), sets the
    parameters, initializes and steps; the FMU's log messages of a failed
    call are kept and become the message of the SweepError raised.
    """

    def __init__(self, fmu_bytes: bytes, instance_name: str = "sweep"):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.tmpdir = tempfile.mkdtemp(prefix="fibre-sweep-")
        self.slave = None
        self.log: list[str] = []
        try:
            fmu_file = Path(self.tmpdir, "FibrePendulum.fmu")
            fmu_file.write_bytes(fmu_bytes)
            self.unzipdir = extract(str(fmu_file), unzipdir=str(Path(self.tmpdir, "fmu")))
            md = read_model_description(self.unzipdir)
            self.vrs = {v.name: v.valueReference for v in md.modelVariables}
            self.callbacks = _logger_callbacks(self._log)  # kept: C holds pointers into it
            self.slave = FMU2Slave(
                guid=md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
            self.slave.instantiate(loggingOn=False, callbacks=self.callbacks)
        except BaseException:
            self.close()
            raise
        self.instance_id = uuid.uuid4().hex
        self.runs = 0
        self._used = False

    def _log(self, env, instance, status, category, message) -> None:
        """FMI logger callback: keep the message for error reports."""
        text = message.decode("utf-8", "replace") if message else ""
        self.log.append(text)

    def _fmi_error(self, what: str, exc: Exception) -> SweepError:
        """SweepError with the FMU's log messages since the last start."""
        detail = "; ".join(m for m in self.log if m) or str(exc)
        return SweepError(f"{what}: {detail}")

    def start(self, f: float, params: Sequence[Parameter], settings: Settings) -> None:
        """Reset (if used), set up the experiment, set f and the parameters
        (checking each call's status) and initialize."""
        s = self.slave
        self.log.clear()
        if self._used:
            s.reset()
        self._used = True
        try:
            s.setupExperiment(tolerance=settings.tolerance, startTime=0.0, stopTime=settings.stop_time)
        except FMICallException as exc:
            raise self._fmi_error(f"the FMU rejected tolerance {settings.tolerance:g}", exc) from None
        for p in (*params, Parameter(SWEPT, self.vrs[SWEPT], "Real", float(f))):
            setter = {"Real": s.setReal, "Integer": s.setInteger, "Boolean": s.setBoolean}[p.kind]
            try:
                setter([p.vr], [p.value])
            except FMICallException as exc:
                what = f"the FMU rejected {p.option}" if p.name != SWEPT else f"the FMU rejected f = {f:g} Hz"
                raise self._fmi_error(what, exc) from None
        try:
            s.enterInitializationMode()
            s.exitInitializationMode()
        except FMICallException as exc:
            given = " ".join(p.option for p in params) or "default parameters"
            raise self._fmi_error(f"the FMU rejected the parameters ({given})", exc) from None

    def run(self, f: float, params: Sequence[Parameter], settings: Settings) -> dict:
        """Simulate one frequency; extremes over every communication point.

        Returns a dict with the CSV's result columns (numbers), ``t_end``
        (stop time, or the last successful time of a discarded step) and
        ``_instance``, ``_runs``, ``_unzipdir`` that identify the instance.
        """
        from fmpy.fmi2 import fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated

        self.start(f, params, settings)
        s = self.slave
        vrs = [self.vrs[name] for name in OUTPUTS]
        ext = Extremes(*s.getReal(vrs))
        t_end = 0.0
        for t, h in communication_points(settings.stop_time, settings.step):
            try:
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t_end = t + h
            except FMICallException as exc:
                if exc.status != fmi2Discard or not s.getBooleanStatus(fmi2Terminated):
                    raise self._fmi_error(f"doStep at t = {t:g} s failed (f = {f:g} Hz)", exc) from None
                t_end = s.getRealStatus(fmi2LastSuccessfulTime)
                ext.add(*s.getReal(vrs))
                break
            ext.add(*s.getReal(vrs))
        with contextlib.suppress(FMICallException):
            s.terminate()  # a discarded run may refuse; reset() at the next start clears it
        self.runs += 1
        return {
            "f": float(f),
            **ext.columns(),
            "t_end": t_end,
            "_instance": self.instance_id,
            "_runs": self.runs,
            "_unzipdir": self.unzipdir,
        }

    def check(self, freqs: Sequence[float], params: Sequence[Parameter], settings: Settings) -> None:
        """Raise SweepError with the FMU's message if it rejects a parameter
        value, a frequency or the tolerance (no step is taken)."""
        for f in (freqs[0], freqs[-1]):
            self.start(f, params, settings)

    def close(self) -> None:
        """Free the instance, unload the library, delete the extraction."""
        if self.slave is not None:
            try:
                self.slave.freeInstance()
            finally:
                self.slave = None
        shutil.rmtree(self.tmpdir, ignore_errors=True)


class FmuWorkerPlugin(WorkerPlugin):
    """Gives each dask worker one FmuRunner: created when the plugin is
    attached to the worker, freed when the worker ends or the plugin is
    unregistered.  Carries the FMU's bytes, so workers need no shared disk."""

    def __init__(self, fmu_bytes: bytes):
        self.fmu_bytes = fmu_bytes
        self.name = "fibre-pendulum-" + hashlib.sha256(fmu_bytes).hexdigest()[:16]
        self.runner: FmuRunner | None = None
        self.lock = threading.Lock()

    def __getstate__(self):
        return {"fmu_bytes": self.fmu_bytes, "name": self.name}

    def __setstate__(self, state):
        self.__init__(state["fmu_bytes"])

    def setup(self, worker=None) -> None:
        """Extract the FMU and instantiate it once for this worker."""
        name = getattr(worker, "name", None) or os.getpid()
        self.runner = FmuRunner(self.fmu_bytes, instance_name=f"sweep-{name}")

    def teardown(self, worker=None) -> None:
        """fmi2FreeInstance, unload the library, remove the extraction."""
        with self.lock:
            if self.runner is not None:
                self.runner.close()
                self.runner = None


def run_on_worker(plugin_name: str, f: float, params: Sequence[Parameter], settings: Settings) -> dict:
    """Task: one run on the calling worker's FMU instance (serialized by a
    lock, should the worker have several threads)."""
    from distributed import get_worker

    plugin = get_worker().plugins[plugin_name]
    with plugin.lock:
        if plugin.runner is None:
            raise SweepError("the worker's FMU instance was freed (plugin unregistered)")
        result = plugin.runner.run(f, params, settings)
    result["_worker"] = os.getpid()
    return result


# ---------------------------------------------------------------------------
# CSV


def csv_columns(params: Sequence[Parameter]) -> list[str]:
    """Header: results, one column per parameter set, settings, t_end."""
    return [*RESULT_COLUMNS, *(p.name for p in params), *SETTING_COLUMNS, *TRAILING_COLUMNS]


def row_key(f, param_texts: Sequence[str], settings: Settings) -> tuple:
    """Identity of a run: frequency, parameter values and settings."""
    return (float(f), tuple(param_texts), settings.stop_time, settings.step, settings.tolerance)


def csv_row(result: dict, params: Sequence[Parameter], settings: Settings) -> dict:
    """The CSV row (strings) of one run's result."""
    row = {
        "f": repr(float(result["f"])),
        "phi_min_deg": repr(float(result["phi_min_deg"])),
        "phi_max_deg": repr(float(result["phi_max_deg"])),
        "F_v1_max": repr(float(result["F_v1_max"])),
        "F_v2_max": repr(float(result["F_v2_max"])),
        "flipped": format_value("Boolean", result["flipped"]),
    }
    row.update({p.name: p.text for p in params})
    row.update(stop_time=repr(settings.stop_time), step=repr(settings.step), tolerance=repr(settings.tolerance))
    row["t_end"] = repr(float(result["t_end"]))
    return row


def read_rows(path: Path, columns: Sequence[str], params: Sequence[Parameter]) -> tuple[list[dict], int]:
    """Rows of an existing CSV and the number of unreadable lines skipped.

    A last line cut off by an interrupted write (no newline) is removed from
    the file, so that appending continues on a fresh line.  A header other
    than ``columns`` is an error: that file belongs to another sweep.
    """
    if not path.exists() or path.stat().st_size == 0:
        return [], 0
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        with open(path, "r+b") as fh:
            fh.truncate(cut)
        data = data[:cut]
    reader = csv.DictReader(io.StringIO(data.decode("utf-8")))
    if reader.fieldnames is None:
        return [], 0
    if list(reader.fieldnames) != list(columns):
        raise SweepError(
            f"{path} has the columns {','.join(reader.fieldnames)} but this sweep writes "
            f"{','.join(columns)} (other --set names): use another --out, or the same --set names"
        )
    rows, bad = [], 0
    for row in reader:
        try:
            _parsed_key(row, params)
            rows.append(row)
        except (TypeError, ValueError, SweepError):
            bad += 1
    return rows, bad


def _parsed_key(row: dict, params: Sequence[Parameter]) -> tuple:
    """row_key of a CSV row (values reparsed, so 5 and 5.0 compare equal);
    ValueError or TypeError for a row with a missing or malformed value."""
    texts = [format_value(p.kind, parse_value(p.kind, row[p.name], p.name)) for p in params]
    settings = Settings(float(row["stop_time"]), float(row["step"]), float(row["tolerance"]))
    for col in RESULT_COLUMNS[1:5]:
        float(row[col])
    return row_key(row["f"], texts, settings)


def rows_of_sweep(rows: Iterable[dict], params: Sequence[Parameter], settings: Settings) -> list[dict]:
    """The rows that belong to this parameter set and these settings."""
    want = (tuple(p.text for p in params), settings.stop_time, settings.step, settings.tolerance)
    return [r for r in rows if _parsed_key(r, params)[1:] == want]


class CsvSink:
    """Appends rows to a CSV (or a text stream), flushed after each row."""

    def __init__(self, stream: TextIO, columns: Sequence[str], write_header: bool):
        self.stream = stream
        self.writer = csv.DictWriter(stream, fieldnames=list(columns), lineterminator="\n")
        if write_header:
            self.writer.writeheader()
            stream.flush()

    def __call__(self, row: dict) -> None:
        self.writer.writerow(row)
        self.stream.flush()


# ---------------------------------------------------------------------------
# dask


def open_client(scheduler: str | None, workers: int | None, timeout: float = CONNECT_TIMEOUT):
    """(client, cluster): a client of the scheduler at ``scheduler``, or of
    a new LocalCluster (one process per core, one thread per worker)."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout=timeout)
        except Exception as exc:  # OSError, TimeoutError, ValueError (bad address)
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise SweepError(f"cannot reach the dask scheduler at {scheduler} ({first})") from None
        try:
            client.wait_for_workers(1, timeout=WORKER_WAIT)
        except Exception:
            client.close()
            raise SweepError(f"no dask worker joined the scheduler at {scheduler} within {WORKER_WAIT:g} s") from None
        return client, None
    n = workers or len(os.sched_getaffinity(0))
    with sigint_ignored():  # inherited by the worker processes: Ctrl-C is the client's
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},  # its HTTP endpoint: loopback, any port
            silence_logs=logging.CRITICAL,  # e.g. heartbeats racing the shutdown after Ctrl-C
        )
    return Client(cluster), cluster


@contextlib.contextmanager
def sigint_ignored():
    """Ignore SIGINT while starting child processes, which keep ignoring it:
    a Ctrl-C then interrupts only this client, which closes the cluster,
    instead of every LocalCluster worker printing its traceback."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


class _CallOnLoad:
    """``fn(*args)``, called where this object is unpickled.

    A task ``cloudpickle.loads(cloudpickle.dumps(_CallOnLoad(fn, ...)))``
    runs ``fn`` on a worker with ``fn`` pickled by value, so the worker needs
    only cloudpickle, not this script.  dask itself pickles a task's function
    by reference unless it is defined in ``__main__`` (dask/distributed#8607),
    which fails on workers when this file is imported (as the tests do)."""

    def __init__(self, fn: Callable, *args):
        self.fn, self.args = fn, args

    def __reduce__(self):
        return self.fn, self.args


def _register_module_by_value() -> None:
    """Let workers unpickle this file's functions and classes although they
    cannot import it (it is a script, not an installed module)."""
    if __name__ != "__main__":
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])


def run_sweep(
    client,
    fmu_bytes: bytes,
    freqs: Sequence[float],
    params: Sequence[Parameter],
    settings: Settings,
    on_result: Callable[[dict], None],
    progress: bool = True,
) -> int:
    """Run every frequency on the cluster; ``on_result(result)`` is called
    in completion order.  Returns the number of runs."""
    from distributed import as_completed
    from tqdm import tqdm

    _register_module_by_value()
    plugin = FmuWorkerPlugin(fmu_bytes)
    client.register_plugin(plugin, name=plugin.name)
    futures = []
    try:
        import cloudpickle

        futures = [
            client.submit(
                cloudpickle.loads,
                cloudpickle.dumps(_CallOnLoad(run_on_worker, plugin.name, f, params, settings)),
                key=f"fibre-pendulum-f={f!r}-{uuid.uuid4().hex[:8]}",
            )
            for f in freqs
        ]
        f_of = {fut.key: f for fut, f in zip(futures, freqs, strict=True)}
        desc = "sweep" + "".join(f" {p.name}={p.given or p.text}" for p in params)
        with tqdm(total=len(futures), desc=desc, unit="run", disable=not progress, file=sys.stderr) as bar:
            for fut in as_completed(futures):
                try:
                    result = fut.result()
                except SweepError:
                    raise
                except Exception as exc:
                    raise SweepError(f"the run at f = {f_of[fut.key]:g} Hz failed: {exc}") from None
                on_result(result)
                bar.update()
        return len(futures)
    finally:
        for fut in futures:
            if not fut.done():
                fut.cancel()
        with contextlib.suppress(Exception):  # the scheduler may be gone already
            client.unregister_worker_plugin(plugin.name)


# ---------------------------------------------------------------------------
# plot


def use_log_x(freqs: Sequence[float]) -> bool:
    """Log frequency axis when the (positive) frequencies span > a decade."""
    pos = [f for f in freqs if f > 0]
    return bool(pos) and len(pos) == len(freqs) and max(pos) / min(pos) > 10.0


def describe(params: Sequence[Parameter], settings: Settings) -> str:
    """'F_pre = 661 N, n_masses = 0' (or 'default parameters') plus the settings."""
    parts = []
    for p in params:
        val = f"{p.value:g}" if p.kind == "Real" else p.text
        parts.append(f"{p.name} = {val}" + (f" {p.unit}" if p.unit else ""))
    given = ", ".join(parts) if parts else "default parameters"
    return f"{given}; 0–{settings.stop_time:g} s, step {settings.step:g} s, tolerance {settings.tolerance:g}"


def plot_sweep(rows: Sequence[dict], params: Sequence[Parameter], settings: Settings, path: Path) -> Path:
    """PNG of phi_min and phi_max [deg] vs f [Hz]; flipped runs marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = sorted(
        (float(r["f"]), float(r["phi_min_deg"]), float(r["phi_max_deg"]), r["flipped"] == "true") for r in rows
    )
    if not pts:
        raise SweepError(f"--plot {path}: no results to plot")
    f = [p[0] for p in pts]
    lo = [p[1] for p in pts]
    hi = [p[2] for p in pts]
    style = {"marker": "o", "markersize": 3} if len(pts) <= 60 else {}
    fig, ax = plt.subplots(figsize=(9, 5.5), dpi=120, layout="constrained")
    ax.plot(f, hi, color="tab:red", label="φ max", lw=1.4, **style)
    ax.plot(f, lo, color="tab:blue", label="φ min", lw=1.4, **style)
    flips = [(x, a, b) for x, a, b, fl in pts if fl]
    if flips:
        ax.axhline(FLIP_DEG, color="0.4", ls=":", lw=1)
        ax.axhline(-FLIP_DEG, color="0.4", ls=":", lw=1)
        fx = [x for x, _, _ in flips]
        ax.plot(fx, [b for _, _, b in flips], "kx", ms=6, label="|φ| > 90° (flipped)")
        ax.plot(fx, [a for _, a, _ in flips], "kx", ms=6)
    ax.axhline(0.0, color="k", lw=0.6)
    if use_log_x(f):
        ax.set_xscale("log")
    ax.set_xlabel("excitation frequency f [Hz]")
    ax.set_ylabel("pendulum angle φ [deg]")
    ax.set_title(f"FibrePendulum: extremes of φ vs excitation frequency\n{describe(params, settings)}", fontsize=11)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------
# main


def build_parser() -> argparse.ArgumentParser:
    """The command line."""
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Extremes of phi and peak fibre forces vs excitation frequency of the FibrePendulum FMU, "
        "run on dask.distributed (a LocalCluster here, or --scheduler ADDRESS).",
    )
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help="the packaged FMU (default: %(default)s)")
    p.add_argument(
        "--freqs",
        action="append",
        default=[],
        metavar="SPEC",
        help="frequencies [Hz]: START:STOP:STEP (STOP included), log:START:STOP:N (N log-spaced points) "
        "or a number; repeatable",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set an FMU parameter (Real, Integer or Boolean), e.g. F_pre=661, n_masses=10; repeatable",
    )
    p.add_argument("--stop-time", type=float, default=10.0, help="simulated time [s] (default: %(default)s)")
    p.add_argument(
        "--step", type=float, default=None, help="communication step [s] (default: DefaultExperiment stepSize)"
    )
    p.add_argument(
        "--tolerance", type=float, default=None, help="solver tolerance (default: DefaultExperiment tolerance)"
    )
    p.add_argument("--scheduler", metavar="ADDRESS", help="existing dask scheduler, e.g. tcp://10.0.0.5:8786")
    p.add_argument(
        "--workers", type=int, default=None, help="LocalCluster worker processes (default: the usable cores)"
    )
    p.add_argument("--timeout", type=float, default=CONNECT_TIMEOUT, help="seconds to reach --scheduler (default: 5)")
    p.add_argument("--out", type=Path, help="CSV to append to (resumable); default: CSV on stdout")
    p.add_argument("--plot", type=Path, help="PNG of the extremes of phi vs f")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def load_fmu(path: Path):
    """(bytes, model description) of the FMU at ``path``."""
    from fmpy import read_model_description

    if not path.is_file():
        hint = " (build it: cargo run --release -p fmu-build)" if path == DEFAULT_FMU else ""
        raise SweepError(f"--fmu {path}: no such file{hint}")
    try:
        md = read_model_description(str(path))
    except Exception as exc:
        raise SweepError(f"--fmu {path}: not a readable FMU ({exc})") from None
    if md.coSimulation is None:
        raise SweepError(f"--fmu {path}: the FMU does not support co-simulation")
    names = {v.name for v in md.modelVariables}
    missing = [n for n in (SWEPT, *OUTPUTS) if n not in names]
    if missing:
        raise SweepError(f"--fmu {path}: no variable {', '.join(missing)} (not a FibrePendulum FMU?)")
    return path.read_bytes(), md


@dataclasses.dataclass
class Plan:
    """A checked sweep: the FMU, its frequencies, parameters and settings."""

    fmu_bytes: bytes
    freqs: list[float]
    params: list[Parameter]
    settings: Settings


def make_plan(args) -> Plan:
    """Parse and check the command line, values included: the FMU itself
    (instantiated here once) accepts or rejects the parameters."""
    fmu_bytes, md = load_fmu(args.fmu)
    plan = Plan(fmu_bytes, parse_freqs(args.freqs), parse_sets(args.set, md), experiment_settings(args, md))
    if args.workers is not None and args.workers < 1:
        raise SweepError(f"--workers {args.workers}: must be >= 1")
    runner = FmuRunner(fmu_bytes, instance_name="sweep-check")
    try:
        runner.check(plan.freqs, plan.params, plan.settings)
    finally:
        runner.close()
    return plan


def pending(plan: Plan, rows: Iterable[dict]) -> list[float]:
    """The frequencies of the plan that ``rows`` do not hold yet."""
    done = {_parsed_key(r, plan.params) for r in rows}
    texts = [p.text for p in plan.params]
    return [f for f in plan.freqs if row_key(f, texts, plan.settings) not in done]


def compute(args, plan: Plan, todo: Sequence[float]) -> tuple[list[dict], int]:
    """Run ``todo`` on the cluster, appending each row to --out (or stdout)
    as it completes.  Returns (new rows, number of workers)."""
    new_rows: list[dict] = []
    discarded: list[tuple[float, float]] = []
    columns = csv_columns(plan.params)
    stop = plan.settings.stop_time

    client, cluster = open_client(args.scheduler, args.workers, args.timeout)
    stream = sys.stdout
    try:
        if args.out is not None:
            args.out.parent.mkdir(parents=True, exist_ok=True)
            stream = open(args.out, "a", newline="", encoding="utf-8")
        sink = CsvSink(stream, columns, write_header=stream is sys.stdout or stream.tell() == 0)

        def on_result(result: dict) -> None:
            row = csv_row(result, plan.params, plan.settings)
            sink(row)
            new_rows.append(row)
            if result["t_end"] < stop and not math.isclose(result["t_end"], stop):
                discarded.append((result["f"], result["t_end"]))

        nworkers = len(client.scheduler_info(n_workers=-1)["workers"])
        run_sweep(client, plan.fmu_bytes, todo, plan.params, plan.settings, on_result, not args.no_progress)
    finally:
        if stream is not sys.stdout:
            stream.close()
        client.close()
        if cluster is not None:
            cluster.close()
    for f, t_end in discarded:
        print(f"{PROG}: warning: f = {f:g} Hz: the FMU discarded a step at t = {t_end:g} s", file=sys.stderr)
    return new_rows, nworkers


def sweep(args) -> int:
    """Everything after parsing; raises SweepError for the user's mistakes."""
    started = time.perf_counter()
    plan = make_plan(args)
    old_rows: list[dict] = []
    if args.out is not None:
        old_rows, bad = read_rows(args.out, csv_columns(plan.params), plan.params)
        if bad:
            print(f"{PROG}: warning: skipped {bad} unreadable rows of {args.out}", file=sys.stderr)
    todo = pending(plan, old_rows)
    new_rows, nworkers = compute(args, plan, todo) if todo else ([], 0)
    if args.plot is not None:
        rows = rows_of_sweep([*old_rows, *new_rows], plan.params, plan.settings)
        plot_sweep(rows, plan.params, plan.settings, args.plot)

    where = f"the scheduler at {args.scheduler}" if args.scheduler else "a LocalCluster"
    held = f", {len(plan.freqs) - len(todo)} already in {args.out}" if args.out is not None else ""
    ran = f" on {nworkers} workers of {where}" if todo else ""
    plotted = f"; plot: {args.plot}" if args.plot else ""
    wall = time.perf_counter() - started
    print(
        f"{PROG}: {len(plan.freqs)} frequencies: {len(todo)} computed{held}{ran}, {wall:.1f} s wall{plotted}",
        file=sys.stderr,
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: exit status 0, 1 (SweepError, one line) or 130 (Ctrl-C)."""
    args = build_parser().parse_args(argv)
    logging.getLogger("distributed").setLevel(logging.CRITICAL)  # problems arrive as exceptions
    try:
        return sweep(args)
    except SweepError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        out = f"; the rows computed so far are in {args.out}, rerun the same command to continue" if args.out else ""
        print(f"{PROG}: interrupted{out}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
