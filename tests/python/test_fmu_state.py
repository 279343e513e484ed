"""FMU state through fmpy's FMU2Slave: rollback, and serialization into a
fresh instance (canGetAndSetFMUstate, canSerializeFMUstate)."""

from __future__ import annotations

import pytest
from fmpy.fmi1 import FMICallException
from test_fmu_api import LoggedSlave


def slave(fmu_dir, model_description, name):
    """An initialized slave with its own logger (fmpy's native logger proxy
    is global: a slave without a live logger of its own would log through
    the last one installed, possibly freed)."""
    s = LoggedSlave(fmu_dir, model_description, name=name)
    s.instantiate()
    s.initialize()
    return s


def steps(s, vrs, t, n):
    out = []
    for i in range(n):
        s.doStep(currentCommunicationPoint=t + i * 1e-3, communicationStepSize=1e-3)
        out.append(tuple(s.getReal([vrs["phi"], vrs["F_v1"]])))
    return out


def test_capabilities_are_declared(model_description):
    cs = model_description.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def test_rollback_repeats_bit_identically(fmu_dir, model_description, vrs):
    """Get the state at t1, simulate to t2, restore, simulate again: the
    same numbers to the last bit (the state holds the solver's memory)."""
    logged = slave(fmu_dir, model_description, "rollback")
    s = logged.slave
    try:
        steps(s, vrs, 0.0, 100)
        state = s.getFMUstate()
        first = steps(s, vrs, 0.1, 100)
        s.setFMUstate(state)
        assert steps(s, vrs, 0.1, 100) == first
        s.freeFMUstate(state)
    finally:
        logged.close()


def test_serialized_state_loads_in_a_fresh_instance(fmu_dir, model_description, vrs):
    la, lb = slave(fmu_dir, model_description, "a"), slave(fmu_dir, model_description, "b")
    a, b = la.slave, lb.slave
    try:
        steps(a, vrs, 0.0, 50)
        blob = a.serializeFMUstate(a.getFMUstate())
        expected = steps(a, vrs, 0.05, 50)
        state = b.deSerializeFMUstate(blob)
        b.setFMUstate(state)
        assert steps(b, vrs, 0.05, 50) == expected
        corrupted = bytearray(blob)
        corrupted[len(blob) // 2] ^= 0xFF
        with pytest.raises(FMICallException):
            b.deSerializeFMUstate(bytes(corrupted))
        assert "checksum mismatch" in lb.messages[-1][2]
    finally:
        la.close()
        lb.close()
