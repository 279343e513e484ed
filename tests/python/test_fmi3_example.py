"""examples/fmi3_n_masses.py: the recipe for another n_masses of the FMI 3.0 FMU in
fmpy (configure an instance in Configuration Mode, pass it as fmu_instance).

The recipe is needed (fmpy's start_values for a structural parameter fail), it
takes effect (the result is the FMI 2.0 FMU's with the same n_masses, bit for
bit, and not the default's), and the documented command runs. ~3 s."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT

sys.path.insert(0, str(REPO_ROOT / "examples"))
import fmi3_n_masses as example  # noqa: E402

FMU3 = REPO_ROOT / "target" / "fmu" / "FibrePendulum-fmi3.fmu"
FMU2 = REPO_ROOT / "target" / "fmu" / "FibrePendulum.fmu"
OUT = ("phi", "F_v1", "F_v2")


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for path in (FMU3, FMU2):
        if not path.is_file():
            pytest.fail(f"{path} is missing: run `cargo run --release -p fmu-build` first", pytrace=False)


def test_start_values_cannot_set_the_structural_parameter():
    from fmpy import simulate_fmu

    with pytest.raises(Exception):
        simulate_fmu(str(FMU3), stop_time=0.01, start_values={"n_masses": 2})


def test_the_recipe_runs_the_other_n_masses():
    from fmpy import simulate_fmu

    res3 = example.simulate(FMU3, 2, stop_time=0.5)
    res2 = simulate_fmu(str(FMU2), stop_time=0.5, output_interval=1e-3, start_values={"n_masses": 2}, output=list(OUT))
    default = example.simulate(FMU3, 10, stop_time=0.5)
    for name in OUT:
        np.testing.assert_array_equal(res3[name], res2[name], err_msg=name)
    assert np.max(np.abs(res3["phi"] - default["phi"])) > 1e-3  # 2 masses are not 10


def test_the_documented_command():
    done = subprocess.run([sys.executable, str(REPO_ROOT / "examples" / "fmi3_n_masses.py"), "--n-masses", "2", "--stop", "0.5"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("n_masses = 2: max |phi| = 11.5927 deg")
