"""Low-level FMI 2.0 checks through fmpy.fmi2.FMU2Slave: misuse is rejected
with an error status and a log message that names the problem, and the
instance stays usable afterwards."""

from __future__ import annotations

import math
from ctypes import byref

import pytest
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Error,
)
from fmpy.logging import addLoggerProxy

UNKNOWN_VR = 999_999


class LoggedSlave:
    """An FMU2Slave whose logger callback records (status, category,
    message); fmpy's native proxy formats the printf-style message first."""

    def __init__(self, fmu_dir, model_description, guid=None, name="test"):
        self.messages: list[tuple[int, str, str]] = []

        def logger(_component, _instance, status, category, message):
            self.messages.append((status, (category or b"").decode(errors="replace"),
                                  (message or b"").decode(errors="replace")))

        # keep references: the FMU calls these for as long as it lives
        self._logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.slave = FMU2Slave(guid=guid or model_description.guid, unzipDirectory=fmu_dir,
                               modelIdentifier=model_description.coSimulation.modelIdentifier, instanceName=name)
        self.instantiated = False

    def instantiate(self):
        self.slave.instantiate(callbacks=self.callbacks, loggingOn=True)
        self.instantiated = True

    def initialize(self, tol=1e-4):
        self.slave.setupExperiment(tolerance=tol, startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def errors_since(self, n):
        """Messages logged with status >= fmi2Error after the first n."""
        return [m for m in self.messages[n:] if m[0] >= fmi2Error]

    def close(self):
        if self.instantiated:
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()


@pytest.fixture
def slave(fmu_dir, model_description):
    s = LoggedSlave(fmu_dir, model_description)
    s.instantiate()
    yield s
    s.close()


def assert_steps_normally(s: LoggedSlave, vrs, t=0.0, h=1e-3):
    """After a rejected call the instance still works: a normal step
    succeeds and gives finite outputs (initializes first if needed)."""
    s.slave.doStep(t, h)
    phi, omega = s.slave.getReal([vrs["phi"], vrs["omega"]])
    assert math.isfinite(phi) and math.isfinite(omega)


def test_all_fmi2_functions_are_exported(fmu_dir, model_description):
    """fmpy resolves every FMI 2.0 function by name when it loads the
    binary (requireFunctions=True): a missing export raises here."""
    s = LoggedSlave(fmu_dir, model_description)
    try:
        for name in ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2DoStep", "fmi2GetRealStatus",
                     "fmi2SetRealInputDerivatives", "fmi2GetFMUstate", "fmi2SerializeFMUstate"):
            assert name in s.slave._functions
        assert s.slave.getVersion() == "2.0"
        assert s.slave.getTypesPlatform() == "default"
    finally:
        s.close()


def test_wrong_guid_is_rejected_with_a_message(fmu_dir, model_description, vrs):
    """fmi2Instantiate with a GUID that is not the binary's returns NULL
    (fmpy raises) after logging an error that mentions the GUID; a correct
    instance in the same process works afterwards."""
    bad = LoggedSlave(fmu_dir, model_description, guid="{00000000-0000-0000-0000-000000000000}", name="bad")
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            bad.instantiate()
        errors = bad.errors_since(0)
        assert errors, bad.messages
        assert any("guid" in m[2].lower() for m in errors), errors
    finally:
        bad.close()
    good = LoggedSlave(fmu_dir, model_description, name="good")
    try:
        good.instantiate()
        good.initialize()
        assert_steps_normally(good, vrs)
    finally:
        good.close()


@pytest.mark.parametrize("call", ["getReal", "setReal"])
def test_unknown_value_reference_is_rejected(slave, vrs, call):
    """getReal/setReal of a value reference the FMU does not have: fmi2Error
    (fmpy raises FMICallException) and a message naming the reference."""
    slave.initialize()
    n = len(slave.messages)
    with pytest.raises(FMICallException) as info:
        if call == "getReal":
            slave.slave.getReal([UNKNOWN_VR])
        else:
            slave.slave.setReal([UNKNOWN_VR], [1.0])
    assert info.value.status == fmi2Error
    errors = slave.errors_since(n)
    assert any(str(UNKNOWN_VR) in m[2] for m in errors), slave.messages[n:]
    assert_steps_normally(slave, vrs)


def test_nan_input_is_rejected_and_not_applied(slave, vrs):
    """setReal(x = NaN): fmi2Error, a message naming NaN, and the input
    keeps its previous value (the step after it gives finite results)."""
    slave.initialize()
    slave.slave.setReal([vrs["x"]], [0.001])
    n = len(slave.messages)
    with pytest.raises(FMICallException) as info:
        slave.slave.setReal([vrs["x"]], [math.nan])
    assert info.value.status == fmi2Error
    errors = slave.errors_since(n)
    assert any("nan" in m[2].lower() for m in errors), slave.messages[n:]
    assert slave.slave.getReal([vrs["x"]]) == [0.001]
    assert_steps_normally(slave, vrs)


def test_setting_an_output_is_rejected(slave, vrs):
    """phi is an output: setReal on it is an error (FMI 2.0, table of
    allowed calls), logged with the variable's name."""
    slave.initialize()
    n = len(slave.messages)
    with pytest.raises(FMICallException):
        slave.slave.setReal([vrs["phi"]], [0.5])
    assert any("phi" in m[2] for m in slave.errors_since(n)), slave.messages[n:]
    assert slave.slave.getReal([vrs["phi"]]) == [0.0]
    assert_steps_normally(slave, vrs)


def test_do_step_before_initialization_is_rejected(slave, vrs):
    """fmi2DoStep right after fmi2Instantiate (no initialization) is not
    allowed: fmi2Error and a message naming fmi2DoStep; the instance then
    initializes and steps normally."""
    n = len(slave.messages)
    with pytest.raises(FMICallException) as info:
        slave.slave.doStep(0.0, 1e-3)
    assert info.value.status == fmi2Error
    errors = slave.errors_since(n)
    assert any("dostep" in m[2].lower() for m in errors), slave.messages[n:]
    slave.initialize()
    assert_steps_normally(slave, vrs)


def test_rejected_calls_do_not_disturb_a_running_simulation(fmu_dir, model_description, vrs):
    """Two instances step the default case side by side; one of them gets
    rejected calls (unknown value reference, NaN input, output set) between
    its steps.  Both end with bit-identical outputs (same deterministic
    computation: a rejected call must not change the state), x_B shows the
    time reached, and fmi2Terminate succeeds."""
    a = LoggedSlave(fmu_dir, model_description, name="undisturbed")
    b = LoggedSlave(fmu_dir, model_description, name="disturbed")
    try:
        for s in (a, b):
            s.instantiate()
            s.initialize()
        t, h = 0.0, 1e-3
        for k in range(20):
            a.slave.doStep(t, h)
            b.slave.doStep(t, h)
            t = (k + 1) * h
            for bad in (lambda: b.slave.getReal([UNKNOWN_VR]),
                        lambda: b.slave.setReal([vrs["x"]], [math.nan]),
                        lambda: b.slave.setReal([vrs["phi"]], [1.0])):
                with pytest.raises(FMICallException):
                    bad()
        names = ["phi", "omega", "F_v1", "F_v2", "x_B"]
        ya = a.slave.getReal([vrs[n] for n in names])
        yb = b.slave.getReal([vrs[n] for n in names])
        assert ya == yb
        x0, f = 0.02, 5.0
        assert ya[-1] == pytest.approx(x0 * math.sin(2 * math.pi * f * t), abs=1e-12)
        assert ya[0] != 0.0  # it moved
        for s in (a, b):
            s.slave.terminate()
    finally:
        a.close()
        b.close()
