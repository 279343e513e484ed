"""Smoke test of benches/work_precision.py (bench venv only: `python -m
pytest benches` with benches/requirements.txt installed, and the FMU built
by `cargo run --release -p fmu-build`)."""

from __future__ import annotations

import json
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benches"))

pytest.importorskip("numba")
pytest.importorskip("sksundae")

import work_precision as wp  # noqa: E402

if not wp.DEFAULT_FMU.is_file():
    pytest.skip(f"{wp.DEFAULT_FMU} not built", allow_module_level=True)


def test_short_study_writes_errors_against_an_agreeing_reference(tmp_path: pathlib.Path, capsys):
    out = tmp_path / "wp.json"
    argv = ["--cases", "2:0.017783", "--t-end", "0.05", "--tolerances", "1e-3", "1e-6"]
    argv += ["--methods", "dopri5", "rodas4", "cvode", "lsoda", "--json", str(out), "--figure", str(tmp_path / "wp.png")]
    assert wp.main(argv) == 0
    (case,) = json.loads(out.read_text())
    # DOPRI5 and Rodas4 at 1e-10 agree far below every run's error here.
    assert case["reference_agreement"]["error_1s"] < 1e-9
    runs = {(r["method"], r["tol"]): r for r in case["runs"]}
    assert set(runs) == {(m, t) for m in ("dopri5", "rodas4", "cvode", "lsoda") for t in (1e-3, 1e-6)}
    for (method, tol), r in runs.items():
        assert r["cpu"] >= 0.0
        # Over 50 ms every method is well within 1e4 tol of the reference
        # (phi itself is ~1e-3 rad by then), and tightening helps.
        assert r["error_1s"] < 1e4 * tol, (method, tol, r)
        assert r["peak_error_all"] <= r["error_1s"] + 1e-15
    for method in ("rodas4", "cvode", "lsoda"):
        assert runs[(method, 1e-6)]["error_1s"] < runs[(method, 1e-3)]["error_1s"], method
    assert (tmp_path / "wp.png").stat().st_size > 0
    assert "| dopri5 | 1e-03 |" in capsys.readouterr().out
