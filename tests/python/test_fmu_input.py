"""Driving the FMU through its inputs from fmpy (structured input signals).

In co-simulation fmpy sets the input at t_k and calls fmi2DoStep(t_k, h): the
FMU holds x constant over the step and takes its time derivative as 0 (zero-
order hold).  Driving x(t) = x0 sin(2 pi f t) with the internal amplitude set
to 0 therefore differs from the internal excitation by
  (1) the hold: the excitation is delayed by h/2 on average (error ~ h), and
  (2) dx/dt = 0: the damping term b_v dl/dt loses its anchor-velocity part
      (relative size 2 pi f b_v / k_v = 1.6 %, independent of h).
reference_model.simulate(x_hold=...) models both exactly, which gives a
tight check; with b_v = 0 only (1) remains and halving h halves the error."""

from __future__ import annotations

import math

import numpy as np
import pytest

import reference_model as rm
from test_fmu_simulation import grid

P = rm.Params()
T_IN = 2.0  # [s]
TOL = 1e-8  # solver tolerance of these runs: solver error << the hold effects


def x_signal(step: float) -> np.ndarray:
    """x(t) = x0 sin(2 pi f t) sampled at the communication points (fmpy
    interpolates linearly between samples and sets the value at t_k)."""
    t = grid(T_IN, step)
    sig = np.zeros(t.size, dtype=[("time", np.float64), ("x", np.float64), ("psi", np.float64)])
    sig["time"] = t
    sig["x"] = P.x0 * np.sin(2 * math.pi * P.f * t)
    return sig


def run_with_input(run, step, b_v):
    return run(stop_time=T_IN, step=step, tol=TOL, start_values={"x0": 0.0, "b_v": b_v}, input=x_signal(step),
               output=("phi", "x_B", "x_C"))


def run_internal(run, step, b_v):
    return run(stop_time=T_IN, step=step, tol=TOL, start_values={"b_v": b_v}, output=("phi", "x_B"))


@pytest.fixture(scope="module")
def internal_reference():
    cache = {}

    def get(step, b_v):
        if (step, b_v) not in cache:
            cache[(step, b_v)] = rm.simulate(grid(T_IN, step), P.with_(b_v=b_v))
        return cache[(step, b_v)]

    return get


def test_input_is_held_over_the_communication_step(run):
    """x_B = x_C = x (x0 = 0): sampled after fmi2DoStep(t_k, h), the outputs
    show the value set at t_k, i.e. x(t_{k+1} - 0) = x(t_k) -- the input is
    held, not interpolated or extrapolated.  Exact (no arithmetic on x)."""
    res = run_with_input(run, 1e-3, P.b_v)
    sig = x_signal(1e-3)
    assert np.max(np.abs(res["time"] - sig["time"])) < 1e-9
    assert np.all(res["x_B"][1:] == sig["x"][:-1])
    assert np.all(res["x_C"][1:] == sig["x"][:-1])


@pytest.mark.parametrize("step", [1e-3, 5e-4])
def test_input_drive_matches_reference_with_the_same_hold(run, internal_reference, report, step):
    """The FMU driven through x against the reference driven by the same
    piecewise-constant x with dx/dt = 0.  Tolerance: 2 % of the hold effect
    D = max |phi_held - phi_internal| of the reference (D ~ 1e-2 rad).  That
    discriminates what this test is about: ignoring the hold (error D),
    interpolating the input (error ~D), or using the input's rate in the
    damping (changes D by ~ its 50 % damping part); the solver error at
    tol 1e-8 is tested elsewhere."""
    sig = x_signal(step)
    tk = sig["time"]
    held = rm.simulate(tk, P.with_(x0=0.0), x_hold=(tk, sig["x"]))
    D_ref = float(np.max(np.abs(held["phi"] - internal_reference(step, P.b_v)["phi"])))
    res = run_with_input(run, step, P.b_v)
    mismatch = float(np.max(np.abs(res["phi"] - held["phi"])))
    D_fmu = float(np.max(np.abs(res["phi"] - run_internal(run, step, P.b_v)["phi"])))
    report[f"input x, step {step:g}: hold effect D ref / FMU, |FMU - ref_held| [rad]"] = [D_ref, D_fmu, mismatch]
    assert D_ref > 1e-3  # the effect is there to be discriminated
    assert mismatch <= 0.02 * D_ref


def test_hold_error_halves_with_the_step(run, report):
    """b_v = 0 (no dx/dt effect): the FMU driven through x differs from its
    internal excitation by the hold delay only, proportional to the step:
    halving the step from 1e-3 to 5e-4 halves it (ratio 2 to within the
    next-order term ~ 2 pi f h ~ 3 %; accepted 2 +- 10 %)."""
    d = []
    for step in (1e-3, 5e-4):
        driven = run_with_input(run, step, 0.0)
        internal = run_internal(run, step, 0.0)
        d.append(float(np.max(np.abs(driven["phi"][:: int(round(2e-3 / step))] - internal["phi"][:: int(round(2e-3 / step))]))))
    report["input x, b_v=0: hold error at step 1e-3 / 5e-4 [rad]"] = d
    assert 1.8 < d[0] / d[1] < 2.2
