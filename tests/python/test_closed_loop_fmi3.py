"""The closed loop with both FMUs as FMI 3.0 (examples/closed_loop_fmi3.py).

FibrePendulum-fmi3.fmu and PdController-fmi3.fmu run the same model code as
their FMI 2.0 FMUs behind the other front end, so a master with the same
coupling must give the same trajectory to the last bit (tolerance 0):

* the FMI 3.0 loop over fmpy's FMU3Slave (libcosim's coupling, n_masses set in
  Configuration Mode) against libcosim running the FMI 2.0 FMUs (libcosim runs
  no FMI 3.0), on the paper's point-mass model and the massless one;
* Ecos, which runs both versions, on the SSP of examples/closed_loop_ssp.py
  with the FMI 3.0 FMUs against the same SSP with the FMI 2.0 FMUs;
* PdController-fmi3.fmu answers every input as PdController.fmu does.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import REPO_ROOT
from test_closed_loop import CONTROLLER_FMU, PHI_5, SETTLE_AFTER, plant_of

sys.path.insert(0, str(REPO_ROOT / "examples"))
import closed_loop as cl  # noqa: E402
import closed_loop_cosim as cosim  # noqa: E402
import closed_loop_fmi3 as cl3  # noqa: E402
import closed_loop_ssp as cs  # noqa: E402


def built(path):
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo run --release -p fmu-build` and `... -- --controller` "
                    "(tests/run does both)", pytrace=False)
    return path


@pytest.fixture(scope="module")
def fmus3():
    return built(cl3.PENDULUM_FMU3), built(cl3.CONTROLLER_FMU3)


@pytest.mark.parametrize("n_masses", [10, 0])
def test_the_fmi3_loop_is_libcosims_fmi2_loop_bit_for_bit(fmu_path, fmus3, report, n_masses):
    case = cl.closed_loop_case(n_masses, PHI_5)
    gains = cl.design(plant_of(fmu_path, case))
    fmi2 = cosim.simulate(fmu_path, CONTROLLER_FMU, gains, case)
    fmi3 = cl3.simulate(*fmus3, gains, case)
    for name in ("t", "phi", "omega", "x"):
        np.testing.assert_array_equal(getattr(fmi3, name), getattr(fmi2, name), err_msg=name)
    report[f"closed loop FMI 3.0, n_masses {n_masses}: phi(2 s) [rad]"] = float(fmi3.phi[-1])
    assert np.max(np.abs(fmi3.phi[fmi3.t >= SETTLE_AFTER])) < cl.SETTLED_FRACTION * PHI_5


def test_the_fmi3_gains_are_designed_from_the_fmi3_description(fmu_path, fmus3):
    """closed_loop_fmi3 designs on the FMI 3.0 FMU's own parameters (Float64): the same numbers."""
    case = cl.closed_loop_case(10, PHI_5)
    assert cl.fmu_parameters(fmus3[0], case) == cl.fmu_parameters(fmu_path, case)


def test_ecos_runs_the_fmi3_loop_as_the_fmi2_one(fmu_path, fmus3, tmp_path, report):
    """n_masses stays at its start value (10) in the FMI 3.0 SSP: Ecos sets parameters in
    Instantiated, where a structural parameter is refused (it has no Configuration Mode)."""
    case = cl.closed_loop_case(10, PHI_5)
    fmi2 = cs.run_ecos(cs.write_ssp(tmp_path / "fmi2.ssp", fmu_path, CONTROLLER_FMU, case))
    del case["n_masses"]
    fmi3 = cs.run_ecos(cs.write_ssp(tmp_path / "fmi3.ssp", *fmus3, case))
    for name in ("t", "phi", "omega", "x"):
        np.testing.assert_array_equal(getattr(fmi3, name), getattr(fmi2, name), err_msg=name)
    report["closed loop FMI 3.0 in Ecos: phi(2 s) [rad]"] = float(fmi3.phi[-1])


def test_the_fmi3_controller_answers_as_the_fmi2_one(fmus3, tmp_path):
    """Every input on a grid through both controllers, including the saturation and x_max."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    grid = [(phi, omega) for phi in (-1.0, -0.02, 0.0, 1e-3, 0.3) for omega in (-5.0, 0.0, 0.7, 40.0)]

    def answers(fmu, cls, get, set_):
        md = read_model_description(str(fmu))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        unzipdir = extract(str(fmu), unzipdir=str(tmp_path / md.fmiVersion))
        slave = cls(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier)
        slave.instantiate()
        getattr(slave, set_)([vr["x_max"]], [0.03])
        if cls is FMU2Slave:
            slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        out = []
        for phi, omega in grid:
            getattr(slave, set_)([vr["phi"], vr["omega"]], [phi, omega])
            out.append(getattr(slave, get)([vr["x"]])[0])
        slave.terminate()
        slave.freeInstance()
        return out

    fmi2 = answers(CONTROLLER_FMU, FMU2Slave, "getReal", "setReal")
    fmi3 = answers(fmus3[1], FMU3Slave, "getFloat64", "setFloat64")
    assert fmi3 == fmi2
    start = {v.name: float(v.start) for v in read_model_description(str(fmus3[1])).modelVariables if v.start}
    law = cl.Gains(kp=start["Kp"], kd=start["Kd"], x_max=0.03)
    assert fmi3 == [law.command(phi, omega) for phi, omega in grid]
    assert max(fmi3) == 0.03 and min(fmi3) == -0.03  # the grid reaches the saturation both ways


def test_the_fmi3_controller_validates(fmus3):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus3[1])) == []
