"""The FMI cross-check tree and results of examples/cross_check.py.

Runs the two documented commands (``tree DIR``, ``results DIR``) and fmpy's
own checker ``python -m fmpy.cross_check.validate_vendor_repo DIR`` as
subprocesses, then checks what they wrote:

* the tree has one entry per FMU of the build and FMI type, with the FMU as
  built, and _ref.opt / _in.csv as the experiments say;
* each _ref.csv (the FMU in Co-Simulation at tolerance 1e-9) against an
  independent model: reference_model.py (massless fibres, the held x),
  reference_point_mass.py (the paper's point-mass case, 0-0.5 s) and the
  controller's law written in Python (examples/closed_loop.py);
* every importer (fmpy CS and ME, libcosim, Ecos) passed by fmpy's rule, and
  the rule fails a result of another excitation frequency, with the reason.

~20 s (plus the point-mass reference, shared with test_fmu_point_mass).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT, accuracy_bound

sys.path.insert(0, str(REPO_ROOT / "examples"))
import closed_loop as cl  # noqa: E402
import cross_check as xc  # noqa: E402
import reference_model as rm  # noqa: E402

SCRIPT = REPO_ROOT / "examples" / "cross_check.py"
PYTHON = sys.executable
MASSLESS_CS = ("cs", "FibrePendulum_massless")


def command(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([PYTHON, *args], cwd=REPO_ROOT, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    """The vendor repository written by the two documented commands."""
    root = tmp_path_factory.mktemp("cross-check")
    for what in ("tree", "results"):
        done = command(str(SCRIPT), what, str(root))
        assert done.returncode == 0, f"cross_check.py {what}: rc {done.returncode}\n{done.stdout}\n{done.stderr[-3000:]}"
    return root


@pytest.fixture(scope="module")
def entries(repo):
    """(fmi type, model) -> (fmu, Experiment, directory), as the script enumerates them."""
    return {(fmi_type, model): (fmu, experiment, path)
            for fmu, model, fmi_type, experiment, path in xc.model_dirs(repo)}


def read(path):
    from fmpy.cross_check.validate_vendor_repo import read_csv

    return read_csv(str(path))


def applied(values: np.ndarray) -> np.ndarray:
    """The held input in force during the step that ends at t_k (at t_0: its t_0 value),
    which the outputs read after that step see."""
    return values[np.concatenate([[0], np.arange(values.size - 1)])]


def ref_of(entries, key):
    _, _, path = entries[key]
    return read(path / f"{key[1]}_ref.csv")


#: Importer results that fail fmpy's rule, and why (measured): fmi-sim's Model Exchange is
#: forward Euler at the output interval (2 or 4 ms), which diverges on the fibres' stiffness.
KNOWN_FAILURES = {("me", "fmi-sim"): 'More than 10% of the samples outside epsilon band for variable "phi"'}


def expected_results(entries) -> set:
    """(fmi type, importer, model) of every result the importers installed here produce."""
    return {(fmi_type, importer.name, model) for (fmi_type, model) in entries
            for importer in xc.IMPORTERS if fmi_type in importer.types}


def test_fmpys_validator_finds_no_problem(repo, entries):
    done = command("-m", "fmpy.cross_check.validate_vendor_repo", str(repo))
    assert done.returncode == 0, done.stdout
    assert "0 problems found" in done.stdout
    assert f"Validated 5 FMUs and {len(expected_results(entries))} results" in done.stdout


def test_the_tree_holds_every_fmu_of_the_build_per_type(entries):
    assert sorted(entries) == [("cs", "FibrePendulum"), ("cs", "FibrePendulum_massless"), ("cs", "PdController"),
                               ("me", "FibrePendulum"), ("me", "FibrePendulum_massless")]
    from fmpy.util import read_ref_opt_file

    for (fmi_type, model), (fmu, experiment, path) in entries.items():
        assert path.parts[-6:] == ("2.0", fmi_type, "linux64", xc.TOOL, xc.TOOL_VERSION, model)
        assert (path / f"{model}.fmu").read_bytes() == fmu.read_bytes()
        opt = read_ref_opt_file(str(path / f"{model}_ref.opt"))
        assert opt == {"StartTime": 0.0, "StopTime": experiment.stop, "StepSize": experiment.step,
                       "RelTol": experiment.rel_tol}
        t, values = experiment.held_inputs()
        signal = read(path / f"{model}_in.csv")
        for name, held in xc.input_functions(signal).items():
            assert [held(tk) for tk in t[:-1]] == list(values[name][:-1]), name  # t_N: not applied
        ref = read(path / f"{model}_ref.csv")
        assert ref.dtype.names == ("time", *experiment.outputs)
        np.testing.assert_allclose(ref["time"], t, rtol=0, atol=1e-12)
        assert "RelTol" in (path / "ReadMe.txt").read_text()


def test_massless_reference_is_the_independent_model_with_the_held_x(entries, report):
    """reference_model.simulate(x_hold=...) (scipy DOP853 at 1e-10, the switches
    located) against the _ref.csv at tolerance 1e-9: phi within conftest's
    accuracy_bound(1e-9) = 5e-8 rad, omega within that times the pendulum's
    2 pi f_natural ~ 32 rad/s."""
    _, experiment, _ = entries[MASSLESS_CS]
    ref = ref_of(entries, MASSLESS_CS)
    t, values = experiment.held_inputs()
    assert np.ptp(values["x"]) == pytest.approx(0.02, rel=1e-3)  # the drive is there
    want = rm.simulate(t, rm.Params(), x_hold=(t, values["x"]))
    d_phi = float(np.max(np.abs(ref["phi"] - want["phi"])))
    d_omega = float(np.max(np.abs(ref["omega"] - want["omega"])))
    report["cross-check massless _ref.csv vs reference_model: max |dphi| [rad], |domega| [rad/s]"] = [d_phi, d_omega]
    assert d_phi < accuracy_bound(xc.REFERENCE_TOLERANCE)
    assert d_omega < 32 * accuracy_bound(xc.REFERENCE_TOLERANCE)
    # the input reached the FMU: x_B = x + x0 sin(2 pi f t), with x held
    np.testing.assert_allclose(ref["x_B"], applied(values["x"]) + 0.02 * np.sin(2 * np.pi * 5 * t), rtol=0, atol=1e-15)


@pytest.mark.parametrize("fmi_type", ["cs", "me"])
def test_point_mass_reference_is_the_independent_model(entries, point_mass_reference, report, fmi_type):
    """The paper's point-mass case against reference_point_mass.py (DOP853 at
    1e-10) over 0-0.5 s, where both converge: the bounds of
    test_fmu_point_mass at tolerance 1e-8 (5e-7 rad, 0.01 N) hold at 1e-9."""
    ref = ref_of(entries, (fmi_type, "FibrePendulum"))
    want = point_mass_reference
    k = np.round(ref["time"] / (want.t[1] - want.t[0])).astype(int)
    common = k < want.t.size
    assert np.count_nonzero(common) == 251 and np.max(np.abs(want.t[k[common]] - ref["time"][common])) < 1e-12
    d_phi = float(np.max(np.abs(ref["phi"][common] - want.phi[k[common]])))
    d_f = float(max(np.max(np.abs(ref[n][common] - getattr(want, n)[k[common]])) for n in ("F_v1", "F_v2")))
    report[f"cross-check point-mass {fmi_type} _ref.csv vs reference_point_mass (0-0.5 s): |dphi|, |dF|"] = [d_phi, d_f]
    assert d_phi < 5e-7
    assert d_f < 0.01


def test_controller_reference_is_its_law(entries):
    """PdController in Co-Simulation: the output after the step to t_k is the law
    of the inputs set at t_k-1 (at t_0: of the inputs at t_0), with the FMU's
    start values of the gains; the same IEEE expression in Python, bit for bit."""
    from fmpy import read_model_description

    fmu, experiment, _ = entries[("cs", "PdController")]
    start = {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables if v.start}
    law = cl.Gains(kp=start["Kp"], kd=start["Kd"], x_max=start["x_max"])
    _, u = experiment.held_inputs()
    want = [law.command(phi, omega) for phi, omega in zip(applied(u["phi"]), applied(u["omega"]))]
    x = ref_of(entries, ("cs", "PdController"))["x"]
    np.testing.assert_array_equal(x, want)
    assert np.mean(np.abs(x) == law.x_max) > 0.1  # the saturation is exercised


def test_every_importer_passed(repo, entries, report):
    """11 results (fmpy cs and me, libcosim, Ecos; 16 where fmi-sim is installed)
    passed fmpy's rule, except the KNOWN_FAILURES, whose `failed` file gives the
    rule's reason.  Beyond the rule, each Co-Simulation importer (the FMU's own
    solver at 1e-4) is within accuracy_bound(1e-4) = 5e-3 rad of the reference
    in phi.  The ME results (the importer's solver) are reported."""
    results = {(r.parts[-7], r.parts[-5], r.parts[-1]): r for r in (repo / "results").glob("2.0/*/*/*/*/*/*/*")}
    assert set(results) == expected_results(entries)
    assert {("cs", "FMPy"), ("me", "FMPy"), ("cs", "libcosim"), ("cs", "Ecos")} <= {k[:2] for k in results}
    for (fmi_type, importer, model), result in results.items():
        files = sorted(p.name for p in result.iterdir())
        failure = KNOWN_FAILURES.get((fmi_type, importer))
        verdict = "failed" if failure else "passed"
        assert files == sorted([verdict, "ReadMe.txt", f"{model}_out.csv"]), (importer, model, files)
        if failure:
            assert failure in (result / "failed").read_text()
            continue
        out, ref = read(result / f"{model}_out.csv"), ref_of(entries, (fmi_type, model))
        name = ref.dtype.names[1]  # phi (x for the controller)
        np.testing.assert_allclose(out["time"], ref["time"], rtol=0, atol=1e-12)  # the masters' clocks
        d = float(np.max(np.abs(out[name] - ref[name])))
        report[f"cross-check {fmi_type} {importer} {model}: max |d{name}| from _ref.csv"] = d
        if fmi_type == "cs":  # fmi-sim: 1.2e-3 rad, its input one step late (docs/cross-check.md)
            assert d < accuracy_bound(1e-4), (importer, model, d)


def test_the_rule_fails_another_excitation_frequency(entries, tmp_path):
    """A result of the massless FMU at f = 4.5 Hz instead of 5 Hz is judged
    failed by fmpy's rule, with its reason in the `failed` file: the band is
    not so wide that anything passes."""
    fmu, experiment, path = entries[MASSLESS_CS]
    other = xc.masters.run_fmpy(fmu, {"f": 4.5}, experiment.step, experiment.stop, signal=xc.staircase(experiment),
                                outputs=experiment.outputs, with_start=True)
    out = tmp_path / "FibrePendulum_massless_out.csv"
    xc.write_csv(out, xc.as_table(other, experiment.outputs))
    problem = xc.judge(out, path / "FibrePendulum_massless_ref.csv",
                       {"StartTime": 0.0, "StopTime": experiment.stop})
    xc.write_verdict(tmp_path, problem)
    assert not (tmp_path / "passed").exists()
    assert "outside epsilon band" in (tmp_path / "failed").read_text()
