"""Shared fixtures of the FMU test suite.

* ``fmu_path``: target/fmu/FibrePendulum.fmu (built by ``cargo run --release
  -p fmu-build``); tests that need it fail with that hint when it is missing.
* ``fmu_dir``: the FMU extracted once per session.
* ``run``: simulate the extracted FMU with fmpy (results cached per session,
  several tests look at the same runs).
* ``report``: numbers measured by the tests; printed in the terminal summary
  and written to target/python-test-report.json.

tests/run runs the suite on two processes (pytest-xdist, ``-n 2 --dist
loadfile``: a file's tests on one worker, so module fixtures are computed
once): each worker has its own session fixtures, the expensive ones are
computed by one of them (``once_per_run``) and the workers' ``report``
numbers are gathered by the controller (``pytest_testnodedown``).
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import pathlib
import pickle
import shutil
import types

import numpy as np
import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_PATH = REPO_ROOT / "target" / "fmu" / "FibrePendulum.fmu"
REPORT_PATH = REPO_ROOT / "target" / "python-test-report.json"

OUTPUTS = ("phi", "omega", "F_v1", "F_v2", "l_v1", "l_v2", "x_B", "x_C")

_REPORT: dict = {}


# ---------------------------------------------------------------------------
# accuracy budget shared by the comparisons with the reference model


def accuracy_bound(tol: float) -> float:
    """Largest |phi_FMU - phi_ref| [rad] accepted over the first 2 s of the
    paper's default case for an FMU run at rtol = atol = tol.

    An adaptive solver controls the local error per step; the global error
    over the ~10 periods of a lightly damped (zeta ~ 0.008), near-resonant
    oscillation is larger by an amplification factor C.  For scipy's
    DOP853, RK45 (Dormand-Prince 5(4)) and LSODA on this problem, with the
    slack/taut switches located as events, C = |error| / tol was measured
    between 2 and 17 for tol = 1e-4 ... 1e-8 (see tests/python/
    test_reference_model.py::test_reference_solver_error_scales_with_tolerance).
    C = 50 leaves a margin of 3 over the worst of them.
    """
    return 50.0 * tol


# ---------------------------------------------------------------------------
# fixtures


@pytest.fixture(scope="session")
def fmu_path() -> pathlib.Path:
    if not FMU_PATH.is_file():
        pytest.fail(
            f"{FMU_PATH} is missing: run `cargo run --release -p fmu-build` first "
            "(tests/run does this)",
            pytrace=False,
        )
    return FMU_PATH


@pytest.fixture(scope="session")
def fmu_dir(fmu_path, tmp_path_factory) -> str:
    from fmpy import extract

    target = tmp_path_factory.mktemp("fmu")
    extract(str(fmu_path), unzipdir=str(target))
    yield str(target)
    shutil.rmtree(target, ignore_errors=True)


@pytest.fixture(scope="session")
def model_description(fmu_dir):
    from fmpy import read_model_description

    return read_model_description(fmu_dir, validate=True)


@pytest.fixture(scope="session")
def vrs(model_description) -> dict:
    """Variable name -> value reference."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


@pytest.fixture(scope="session")
def massless(model_description) -> dict:
    """Start values that select the massless-fibre model (eqs. 1-4), the one
    these tests and reference_model.py are about: an FMU that also offers a
    point-mass fibre model has the parameter n_masses (0 = massless)."""
    names = {v.name for v in model_description.modelVariables}
    return {"n_masses": 0} if "n_masses" in names else {}


@pytest.fixture(scope="session")
def run(fmu_dir, model_description, massless):
    """run(stop_time, step, tol, start_values=None, input=None, output=OUTPUTS)
    -> structured numpy array (time + outputs), cached by arguments.

    ``step`` is the communication step (fmpy's output_interval: one doStep
    per interval), ``tol`` goes to fmi2SetupExperiment.  The massless-fibre
    model is selected (fixture ``massless``) unless start_values say
    otherwise."""
    from fmpy import simulate_fmu

    cache: dict = {}

    def _run(stop_time=10.0, step=1e-3, tol=1e-4, start_values=None, input=None, output=OUTPUTS, start_time=0.0):
        sv = dict(massless)
        sv.update(start_values or {})
        key = None
        if input is None:
            key = (start_time, stop_time, step, tol, tuple(sorted(sv.items())), tuple(output))
            if key in cache:
                return cache[key]
        res = simulate_fmu(
            fmu_dir,
            model_description=model_description,
            start_time=start_time,
            stop_time=stop_time,
            output_interval=step,
            relative_tolerance=tol,
            start_values=sv,
            input=input,
            output=list(output),
        )
        if key is not None:
            cache[key] = res
        return res

    return _run


def once_per_run(tmp_path_factory, name: str, compute):
    """compute() once per pytest run, also when xdist runs the session fixture on
    every worker: the first worker computes it under a file lock in the run's
    temporary directory (the parent of every worker's basetemp), the others load
    its pickle. Without xdist (no ``PYTEST_XDIST_WORKER``) it just computes."""
    if "PYTEST_XDIST_WORKER" not in os.environ:
        return compute()
    shared = tmp_path_factory.getbasetemp().parent
    path = shared / f"{name}.pickle"
    with open(shared / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not path.is_file():
            value = compute()
            path.with_suffix(".tmp").write_bytes(pickle.dumps(value))
            path.with_suffix(".tmp").replace(path)
            return value
    return pickle.loads(path.read_bytes())


@pytest.fixture(scope="session")
def point_mass_reference(tmp_path_factory):
    """The paper's point-mass case (reference_point_mass.Params()) over 0-0.5 s on
    the 1 ms grid, DOP853 at rtol 1e-10 (dense output): stored with its provenance
    (reference_data.py), computed (1-2 min, once per run) only when that is stale; its
    samples as attributes (t, phi, F_v1, F_v2, nfev)."""
    import reference_data

    samples = once_per_run(tmp_path_factory, "point_mass_reference", reference_data.PAPER_POINT_MASS.load)
    return types.SimpleNamespace(**samples)


@pytest.fixture(scope="session")
def report():
    return _REPORT


# ---------------------------------------------------------------------------
# helpers for tests


def zero_crossing_times(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Times of the sign changes of y, linearly interpolated between samples."""
    s = np.signbit(y)
    i = np.nonzero(s[:-1] != s[1:])[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def frequency_from_crossings(t: np.ndarray, y: np.ndarray) -> float:
    """Mean oscillation frequency from the first to the last zero crossing
    (two crossings per period)."""
    tc = zero_crossing_times(t, y)
    if tc.size < 3:
        raise AssertionError("fewer than 3 zero crossings: no oscillation")
    return (tc.size - 1) / (2.0 * (tc[-1] - tc[0]))


# ---------------------------------------------------------------------------
# terminal summary with the measured numbers


def _jsonable(v):
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    return v


def pytest_sessionfinish(session):
    """On an xdist worker: hand this worker's numbers to the controller."""
    if hasattr(session.config, "workeroutput"):
        session.config.workeroutput["fibre_pendulum_report"] = _jsonable(_REPORT)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    """On the xdist controller: gather the numbers of a worker that finished."""
    _REPORT.update(getattr(node, "workeroutput", {}).get("fibre_pendulum_report", {}))


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if not _REPORT or hasattr(config, "workerinput"):
        return
    terminalreporter.section("FibrePendulum: measured numbers")
    for key in sorted(_REPORT):
        val = _REPORT[key]
        if isinstance(val, float):
            txt = f"{val:.6g}" if math.isfinite(val) else str(val)
        else:
            txt = str(_jsonable(val))
        terminalreporter.write_line(f"{key}: {txt}")
    try:
        REPORT_PATH.parent.mkdir(parents=True, exist_ok=True)
        REPORT_PATH.write_text(json.dumps(_jsonable(_REPORT), indent=2, sort_keys=True) + "\n")
        terminalreporter.write_line(f"(written to {REPORT_PATH})")
    except OSError as exc:  # read-only checkout: the printout above suffices
        terminalreporter.write_line(f"(could not write {REPORT_PATH}: {exc})")
