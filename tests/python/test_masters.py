"""The FMU in three independent FMI masters: fmpy, libcosim (Open Simulation
Platform, libcosimpy) and Ecos (ecospy), on the same cases (masters.py).

What the masters do differently (docs/masters.md, "libcosim and Ecos"):
libcosim and Ecos pass no tolerance (the FMU then uses its default 1e-4,
which fmpy is given here) and no stop time, and each master has its own
clock: fmpy t_k = k h, libcosim integer nanoseconds, Ecos t_{k+1} = t_k + h.
The clocks differ in the last bits (Ecos' accumulated sum by 1.1e-13 s after
2000 steps of 1 ms).  The tests show that this is the only difference, and
then how small its effect is:

1. each master's outputs are bit-identical to a replay of its calls (same
   start values, inputs, experiment arguments and clock) made directly
   through the C API;
2. the masters agree with each other far below what the tolerance
   explains: their differences come from ulp-level changes of the
   communication points, which move the solver's last step in each interval
   by as much; a change of the tolerance by a decade moves the results by
   E = max |y(1e-4) - y(1e-5)|, and the masters differ by less than E/100;
3. libcosim and Ecos set an input in initialization mode only when it is
   given as a start value, fmpy always (the adapters give it): without it,
   the point-mass fibres start elsewhere, as a replay without it shows.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np
import pytest

import masters as M
from test_independent_models import force_per_rad

STOP = 2.0  # [s]
COMPARED = ("phi", "F_v1", "F_v2")
# masters' difference / tolerance effect E; measured 1e-7 .. 1.5e-5.
AGREEMENT = 1e-2
# With clamp_force the kink of the force is the one non-smoothness the solver
# does not locate, so ulps of the communication points flip its step-size
# decisions there, and a flipped decision moves the solution by about what
# the tolerance lets a step err: Ecos measured 3e-3 .. 1.6e-2 E with earlier
# builds and 1.17 E (phi) with one whose results differ from theirs by
# rounding (deterministic sin/cos, fused stage sums). So this case cannot tell
# the clock's ulps from a decade of tolerance; it asserts that the masters
# agree within twice what a decade of tolerance moves (E estimates the error
# at 1e-4 to within about a factor of 2); for its forces E is at least the
# force per radian times phi's E (the kink's instant moves with phi).
AGREEMENT_CLAMPED = 2.0


def x_drive(t: float) -> float:
    """The prescribed input of the driven cases: the paper's excitation
    amplitude and frequency as a common anchor motion, starting displaced
    (x(0) = 0.02 m, so the start value of x matters for point masses)."""
    return 0.02 * math.cos(2 * math.pi * 5.0 * t)


@dataclasses.dataclass(frozen=True)
class Case:
    params: dict
    step: float
    x_input: Optional[M.XInput] = None
    agreement: float = AGREEMENT


CASES = {
    # the paper's default excitation (x0 = 0.02 m, f = 5 Hz); massless at
    # 10 ms: at 1 ms the communication points bound every solver step and the
    # result does not depend on the tolerance at all.
    "massless": Case({"n_masses": 0}, 1e-2),
    "point_mass": Case({}, 1e-3),  # n_masses = 10, the default
    "point_mass_clamped": Case({"clamp_force": True}, 1e-2, agreement=AGREEMENT_CLAMPED),
    "driven_massless": Case({"n_masses": 0, "x0": 0.0}, 1e-2, x_drive),
    "driven_point_mass": Case({"x0": 0.0}, 1e-2, x_drive),
}


@pytest.fixture(scope="module", autouse=True)
def quiet_libcosim():
    """libcosim logs at debug level by default (every FMI Library call);
    warnings and the FMU's errors are enough here."""
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)


@pytest.fixture(scope="module")
def runs(fmu_path):
    """runs(master, case) -> Samples, cached."""
    cache: dict = {}

    def get(master: str, case: str) -> M.Samples:
        if (master, case) not in cache:
            c = CASES[case]
            cache[(master, case)] = M.MASTERS[master](fmu_path, c.params, c.step, STOP, c.x_input)
        return cache[(master, case)]

    return get


@pytest.fixture(scope="module")
def replays(fmu_dir, model_description):
    """replays(master, params, case, x_start=True, tolerance=...) -> Samples
    of a replay of that master's calls (with x(t_0) as a start value unless
    x_start is False; with the tolerance given, if given) with these start
    values on the case's step and input."""

    def get(master: str, params: dict, case: str, x_start: bool = True, **calls) -> M.Samples:
        c = CASES[case]
        master_calls = dataclasses.replace(M.CALLS[master], **calls)
        return M.replay(fmu_dir, model_description, master_calls, params, c.step, STOP, c.x_input, x_start)

    return get


def max_diff(a: M.Samples, b: M.Samples, name: str) -> float:
    return float(np.max(np.abs(getattr(a, name) - getattr(b, name))))


@pytest.mark.parametrize("master", sorted(M.MASTERS))
@pytest.mark.parametrize("case", sorted(CASES))
def test_master_output_is_a_replay_of_its_calls(runs, replays, master, case):
    """Bit for bit: the master's communication points are its clock (as in
    masters.CALLS), and its outputs are those of the replay -- so it sets the
    parameters, the start value of x and the inputs at t_k before the step
    from t_k, with the observed tolerance and stop time arguments."""
    got = runs(master, case)
    want = replays(master, CASES[case].params, case)
    assert np.array_equal(got.t, want.t), f"{master} steps on another clock"
    for name in M.OUTPUTS:
        assert np.array_equal(getattr(got, name), getattr(want, name)), f"{name}: max diff {max_diff(got, want, name)}"


@pytest.mark.parametrize("case", sorted(CASES))
def test_every_case_parameter_changes_the_result(replays, case):
    """The replay test can only catch a master that drops a parameter if the
    parameter matters: without any one of them, the replay moves by more
    than the tolerance effect E of the case."""
    params = CASES[case].params
    full = replays("fmpy", params, case)
    tol_effect = replays("fmpy", params, case, tolerance=M.TOLERANCE / 10)
    for name in params:
        without = replays("fmpy", {k: v for k, v in params.items() if k != name}, case)
        assert max_diff(full, without, "phi") > max_diff(full, tol_effect, "phi"), name


@pytest.mark.parametrize("master", ["libcosim", "ecos"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_masters_agree_far_below_the_tolerance_effect(runs, replays, report, master, case):
    """|y_master - y_fmpy| <= AGREEMENT * E for phi, F_v1, F_v2, with
    E = max |y(tol 1e-4) - y(tol 1e-5)| of the case.  Test 1 shows that the
    masters differ only in the last bits of the communication points; such
    a perturbation moves the solution by far less than a decade of
    tolerance (see AGREEMENT), while a master that solved at
    another tolerance, or stepped or set the input elsewhere, would differ
    by about E or more."""
    ref, got = runs("fmpy", case), runs(master, case)
    params = CASES[case].params
    tighter = replays("fmpy", params, case, tolerance=M.TOLERANCE / 10)
    diffs, ratios = [], []
    e_phi = max_diff(ref, tighter, "phi")
    for name in COMPARED:
        e = max_diff(ref, tighter, name)
        if params.get("clamp_force") and name != "phi":
            # A clamped force has a kink where it reaches zero, and φ's difference moves
            # that instant: the force differs there by the force per radian of a first
            # segment times φ's difference (test_independent_models.force_per_rad).
            e = max(e, force_per_rad(int(params.get("n_masses", 10))) * e_phi)
        diffs.append(max_diff(ref, got, name))
        ratios.append(diffs[-1] / e)
        assert diffs[-1] <= CASES[case].agreement * e, f"{name}: {diffs[-1]:.3g} vs tolerance effect {e:.3g}"
    report[f"masters: {case}, {master} vs fmpy: max |d phi| [rad], |d F_v1|, |d F_v2| [N], max diff/E"] = [
        *diffs, max(ratios)
    ]


@pytest.mark.parametrize("master", ["libcosim", "ecos"])
def test_x_not_given_as_start_value_jumps_the_anchors_at_the_first_step(fmu_path, runs, replays, master):
    """libcosim and Ecos set an input in initialization mode only when it is
    an initial value (libcosim) or in the parameter set (Ecos); otherwise
    the point-mass fibres start straight to the undisplaced anchors and x
    jumps to x(t_0) = 0.02 m at the first step.  The outputs then are those
    of the replay without that start value, 1e-2 rad away in phi."""
    case = "driven_point_mass"
    c = CASES[case]
    got = M.MASTERS[master](fmu_path, c.params, c.step, STOP, c.x_input, x_start=False)
    want = replays(master, c.params, case, x_start=False)
    for name in M.OUTPUTS:
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
    assert max_diff(got, runs(master, case), "phi") > 1e-2
