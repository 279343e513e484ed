"""Static checks of the packaged FMU: fmpy's validation and the interface
the other tests rely on (names, causalities, the paper's defaults)."""

from __future__ import annotations

import pytest

import reference_model as rm


def test_validate_fmu_reports_no_problems(fmu_path):
    """fmpy's validate_fmu checks the archive's file paths and the
    modelDescription.xml (FMI 2.0 schema, names, ModelStructure, start
    values, causality/variability combinations, units): no problem allowed.
    (That the binary exports every function is checked by loading it: fmpy
    resolves all FMI 2.0 functions on load, see test_fmu_api.py.)"""
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(fmu_path))
    assert problems == []


def test_is_a_co_simulation_fmu_for_this_platform(fmu_path, model_description):
    from fmpy import platform, supported_platforms

    assert model_description.fmiVersion == "2.0"
    assert model_description.coSimulation is not None
    assert model_description.coSimulation.modelIdentifier == "FibrePendulum"
    assert platform in supported_platforms(str(fmu_path))


def test_start_values_are_the_paper_parameters(model_description):
    """The FMU's defaults must be the parameters the reference model uses
    (the paper's, section 3); exact, they are decimal literals."""
    start = {v.name: v.start for v in model_description.modelVariables}
    p = rm.Params()
    for name in ("l", "a", "d", "I_A", "m", "g", "k_v", "b_v", "F_pre", "x0", "f", "phi_start", "omega_start"):
        assert float(start[name]) == pytest.approx(getattr(p, name), rel=1e-12, abs=0.0), name
    assert float(start["x"]) == 0.0 and float(start["psi"]) == 0.0


def test_variables_have_the_expected_causality(model_description):
    """The variables the tests use exist with their causality (more may be
    added; the inputs are exactly x and psi)."""
    causality = {v.name: v.causality for v in model_description.modelVariables}
    assert {n for n, c in causality.items() if c == "input"} == {"x", "psi"}
    assert {"phi", "omega", "F_v1", "F_v2", "l_v1", "l_v2", "x_B", "x_C"} <= {
        n for n, c in causality.items() if c == "output"
    }
    assert {"l_eq", "l_v0", "f_natural"} <= {n for n, c in causality.items() if c == "calculatedParameter"}
    assert {"x0", "f"} <= {v.name for v in model_description.modelVariables if v.variability == "tunable"}


def test_default_experiment(model_description):
    """DefaultExperiment 0..10 s (the paper's simulation time), tolerance
    1e-4 (the paper's LSODE setting), step 1e-3."""
    de = model_description.defaultExperiment
    assert float(de.startTime) == 0.0
    assert float(de.stopTime) == 10.0
    assert float(de.tolerance) == 1e-4
    assert float(de.stepSize) == 1e-3
