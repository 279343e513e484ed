"""Smoke tests of benches/compare.py and the numba RHS (bench venv only:
`python -m pytest benches` with benches/requirements.txt installed)."""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "benches"))

pytest.importorskip("numba")
pytest.importorskip("sksundae")

import compare  # noqa: E402
import point_mass_numba as pmn  # noqa: E402
import reference_point_mass as ref  # noqa: E402


@pytest.mark.parametrize("n_masses", [0, 1, 2, 10, 40])
def test_numba_rhs_equals_numpy_reference(n_masses):
    params = ref.with_params(n_masses=n_masses, psi=0.3, x=0.01)
    assert pmn.check_against_reference(params) < 1e-13


def test_numba_rhs_counts_calls():
    params = ref.Params()
    values = pmn.pack_params(params)
    y = ref.PointMassModel(params).initial_state()
    for _ in range(3):
        pmn.rhs(0.0, y, np.empty_like(y), (values,))
    assert values[pmn.P_CALLS] == 3


def test_cvode_follows_the_reference_over_a_short_run():
    case = compare.Case(t_end=0.1, tol=1e-6)
    cvode = compare.run_cvode(case)
    lsoda = compare.run_lsoda(case)
    assert cvode.phi.shape == lsoda.phi.shape == case.t_eval.shape
    assert np.abs(cvode.phi - lsoda.phi).max() < 1e-4
    assert cvode.rhs_evals > 0 and lsoda.rhs_evals > 0


def test_quick_option_shortens_the_run():
    args = compare.parse_args(["--quick", "--n-masses", "3", "--freq", "2"])
    assert (args.t_end, args.repeats, args.lsoda_repeats) == (0.5, 1, 1)
    assert (args.n_masses, args.freq) == (3, 2.0)


def test_table_has_one_row_per_peer_and_ratios_to_the_fmu():
    phi = np.zeros(3)
    rows = [
        compare.Summary("fmu", 3, 1.0, 1.0, 0.9, 1.1, 1.2, 0.35, 100, phi),
        compare.Summary("cvode", 3, 4.0, 4.0, 3.9, 4.1, None, 0.34, 50, phi),
    ]
    text = compare.table(rows, compare.Case(), converged=np.array([0.0, 0.352, 0.0]))
    lines = text.splitlines()
    assert len(lines) == 4
    assert "| 4.0x |" in lines[3] and "-1.00e-02" in lines[3]
