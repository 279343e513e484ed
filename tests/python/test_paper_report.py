"""The paper's figures and the verification report (examples/paper_*.py,
examples/verification_report.py).

* The committed report is what its generator makes of the committed data
  (``--check``), so the report cannot drift from the data.
* paper_figures.py on the ``tiny`` profile (2 + 1 frequencies, 0.5 s): every
  figure is drawn, every run of the profile is in the CSV once, and a rerun
  computes nothing (resume).
* The cases name the FMU's variables with values inside their declared
  ranges, and start from the FMU's start values; the preload that the cases
  mark as not representable is the one the FMU's rule refuses.
"""

from __future__ import annotations

import csv
import importlib.util
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = REPO_ROOT / "examples"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def load(name: str):
    """examples/NAME.py imported as a module (its siblings found on its path)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def pc():
    return load("paper_cases")


@pytest.fixture(scope="module")
def variables() -> dict:
    """name -> (ScalarVariable element, its type element) from the interface source."""
    root = ET.parse(REPO_ROOT / "modelDescription" / "modelDescription.xml").getroot()
    return {v.get("name"): (v, v[0]) for v in root.find("ModelVariables").findall("ScalarVariable")}


def run(script: str, *args: str, timeout: float = 240.0) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args], cwd=REPO_ROOT, capture_output=True, text=True, timeout=timeout
    )


# ---------------------------------------------------------------------------
# the report


def test_committed_report_matches_its_data():
    proc = run("verification_report.py", "--check", "--no-spot")
    assert proc.returncode == 0, proc.stderr


def test_committed_data_are_the_current_fmus_or_reproduced_by_it():
    """--check with provenance: the data's results fingerprint (or that of
    the stored spot re-run) is the current FMU's, or the spot re-run with the
    current FMU reproduces them."""
    proc = run("verification_report.py", "--check")
    assert proc.returncode == 0, proc.stderr


def test_provenance_check_passes_for_data_of_the_current_fmu(tmp_path, fmu_path):
    """Data whose recorded identity is the current FMU's pass without any run."""
    vr, fi = load("verification_report"), load("fmu_identity")
    fi.record(tmp_path, fmu_path)
    assert vr.check_provenance(tmp_path, fmu_path, tmp_path / "cache.json") == 0
    assert not (tmp_path / "cache.json").exists(), "no spot re-run was needed"


def _committed_data_made_by(tmp_path, identity: dict) -> Path:
    """A copy of the committed data with ``identity`` as the FMU that made
    them and no stored spot re-run."""
    import json
    import shutil

    fi = load("fmu_identity")
    data = tmp_path / "data"
    shutil.copytree(REPO_ROOT / "docs" / "verification" / "data", data)
    (data / load("paper_spot").RESULT_JSON).unlink(missing_ok=True)  # the committed re-run would answer
    (data / fi.IDENTITY_JSON).write_text(json.dumps(identity), encoding="utf-8")
    return data


def test_a_changed_source_with_identical_results_is_not_stale(tmp_path, fmu_path):
    """Data made by an FMU of other sources (another library, another commit,
    a source hash of the old scheme) whose results fingerprint is the current
    FMU's: not stale, no spot re-run."""
    vr, fi = load("verification_report"), load("fmu_identity")
    other_build = {
        **fi.identity(fmu_path),
        "binary_sha256": "1" * 64,
        "git_commit": "2" * 40,
        "sources_sha256": "3" * 64,
    }
    data = _committed_data_made_by(tmp_path, other_build)
    cache = tmp_path / "spot_cache.json"
    assert vr.check_provenance(data, fmu_path, cache) == 0
    assert not cache.exists(), "identical results need no spot re-run"


def test_results_fingerprint_sees_a_changed_result(tmp_path, fmu_path, monkeypatch):
    """An FMU whose results differ (here: the default case with m_v changed
    by one part in 1e9, a stand-in for an FMU computing other numbers) has
    another fingerprint, in that case only; a record of the old scheme (a
    source hash, no results) counts as other results whatever its library."""
    import dataclasses

    fp, fi = load("fingerprint"), load("fmu_identity")
    base = fp.results_fingerprint(fmu_path)
    assert base["seconds"] < 30, base["seconds"]
    default = fp.RESULT_CASES[0]
    changed = (dataclasses.replace(default, values=(("m_v", 0.017783 * (1 + 1e-9)),)), *fp.RESULT_CASES[1:])
    other = fp.results_fingerprint(fmu_path, changed)
    assert other["sha256"] != base["sha256"]
    assert [n for n in base["cases"] if base["cases"][n] != other["cases"][n]] == [default.name]
    # fmu_identity.differences names the case that differs
    recorded = {**fi.identity(fmu_path), "results_sha256": other["sha256"], "results_cases": other["cases"]}
    assert fi.differences(recorded, fi.identity(fmu_path)) == [default.name]
    old_scheme = {"sources_sha256": "0" * 64, "binary_sha256": fi.binary_sha256(fmu_path)}
    assert fi.differences(old_scheme, fi.identity(fmu_path)) == ["results (not recorded)"], "the library is no criterion"


def test_data_of_other_results_pass_by_a_spot_rerun_that_is_then_cached(tmp_path, fmu_path):
    """Data made by an FMU with other results (its results fingerprint
    differs in one case): --check re-runs spot points (here the first three:
    the machinery; the whole re-run, ~1 min, is what
    test_committed_data_are_the_current_fmus_or_reproduced_by_it does when the
    FMU's results change), which reproduce the committed data, stores the
    outcome, and the next check reads it."""
    import json

    vr, fi = load("verification_report"), load("fmu_identity")
    current = fi.identity(fmu_path)
    first = next(iter(current["results_cases"]))
    other_results = {
        **current,
        "results_sha256": "0" * 64,
        "results_cases": {**current["results_cases"], first: "0" * 64},
    }
    data = _committed_data_made_by(tmp_path, other_results)
    cache = tmp_path / "spot_cache.json"
    assert vr.check_provenance(data, fmu_path, cache, points=3) == 0
    stored = json.loads(cache.read_text(encoding="utf-8"))
    assert stored["fmu"]["results_sha256"] == current["results_sha256"]
    assert len(stored["outcomes"]) == 3 and all(o["ok"] is True for o in stored["outcomes"])
    cache.write_text(cache.read_text(encoding="utf-8").replace('"ok": true', '"ok": false', 1), encoding="utf-8")
    assert vr.check_provenance(data, fmu_path, cache) == 1, "the stored outcome is read, not re-run"


def test_identity_refuses_to_mix_two_fmus(tmp_path, fmu_path):
    """Resuming data of an FMU with other results is refused; of another
    library with the same results it is allowed."""
    import json

    fi = load("fmu_identity")
    fi.record(tmp_path, fmu_path)
    recorded = fi.load(tmp_path)
    (tmp_path / fi.IDENTITY_JSON).write_text(json.dumps({**recorded, "binary_sha256": "0" * 64}), encoding="utf-8")
    assert fi.record(tmp_path, fmu_path)["binary_sha256"] == "0" * 64, "same results: the data stay the record"
    (tmp_path / fi.IDENTITY_JSON).write_text(json.dumps({**recorded, "results_sha256": "0" * 64}), encoding="utf-8")
    with pytest.raises(fi.IdentityError, match="another FMU"):
        fi.record(tmp_path, fmu_path)
    unknown = tmp_path / "unknown"
    unknown.mkdir()
    (unknown / "sweeps.csv").write_text("f\n", encoding="utf-8")
    with pytest.raises(fi.IdentityError, match="unknown"):
        fi.record(unknown, fmu_path)


def test_spot_bound_is_the_sensitivity_with_the_error_budget_as_floor():
    ps = load("paper_spot")
    floor = math.degrees(50 * 1e-4)
    assert ps.bound_deg(10.0, 10.0, 10.0, None, 1e-4) == pytest.approx(floor)
    assert ps.bound_deg(10.0, 10.0, 12.0, None, 1e-4) == pytest.approx(4.0)  # twice |A(tol) - A(tol/100)|
    assert ps.bound_deg(10.0, 10.0, None, 30.0, 1e-4) == pytest.approx(30.0)  # a marginal point's spread


def test_spot_points_cover_every_claim_and_every_marginal_point():
    """Every claim that reads sweep points has one of its own among the
    spots, and every marginal point of the sensitivity windows is a spot."""
    vr = load("verification_report")
    d = vr.RecordingData(vr.pf.default_dirs("full")[0])
    spots = vr.spots(d)
    reasons = " ".join(s.reason for s in spots)
    sweep_claims = [n for n, picks in vr.claim_points(vr.RecordingData(d.dir)).items() if picks]
    assert len(sweep_claims) >= len(vr.CLAIMS) - 3  # 3 and 10 rest on measurements only
    for n in sweep_claims:
        assert f"claim {n}" in reasons, n
    for key in vr.PROFILE.sensitivity:
        for f in vr.marginal_points(d, key):
            assert any(s.reason.startswith(f"marginal {key}") and s.point.f == f for s in spots), (key, f)


def test_report_check_detects_a_changed_report(tmp_path, monkeypatch):
    """--check fails (status 1) when the Markdown differs from what the data give."""
    vr = load("verification_report")
    changed = tmp_path / "README.md"
    changed.write_text(vr.REPORT.read_text(encoding="utf-8").replace("reproduce", "reproduces", 1), encoding="utf-8")
    monkeypatch.setattr(vr, "REPORT", changed)
    assert vr.main(["--check"]) == 1


def test_ranges_groups_consecutive_grid_points():
    vr = load("verification_report")
    grid = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    assert vr.ranges([0.1, 0.3, 0.4, 0.5], grid) == "0.1, 0.3–0.5 Hz"
    assert vr.ranges([], grid) == "none"


# ---------------------------------------------------------------------------
# the figures on the tiny profile


@pytest.fixture(scope="module")
def tiny(fmu_path, tmp_path_factory):
    """(data dir, figure dir, first run, second run) of the tiny profile."""
    base = tmp_path_factory.mktemp("paper-figures")
    args = ("--profile", "tiny", "--fmu", str(fmu_path), "--data", str(base / "data"), "--out", str(base / "fig"))
    first = run("paper_figures.py", *args, "--workers", "2", "--no-progress")
    second = run("paper_figures.py", *args, "--workers", "2", "--no-progress")
    return base / "data", base / "fig", first, second


def test_tiny_profile_draws_every_figure(tiny, pc):
    _, fig, first, _ = tiny
    assert first.returncode == 0, first.stderr
    expected = [f.key for f in pc.FAMILIES] + [h.key for h in pc.HISTORIES]
    for key in expected:
        data = (fig / f"{key}.png").read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000, key


def test_tiny_profile_runs_each_point_once_and_resumes(tiny, pc):
    data, _, first, second = tiny
    pd = load("paper_data")
    profile = pc.PROFILES["tiny"]
    wanted = {(tuple(j.case.values.values()), f, j.tolerance) for j in pd.jobs(profile) for f in j.freqs}
    with open(data / pd.SWEEPS_CSV, newline="") as fh:
        rows = list(csv.DictReader(fh))
    got = [
        (tuple(type(v)(r[n]) for n, v in pc.CASE_DEFAULTS.items()), float(r["f"]), float(r["tolerance"])) for r in rows
    ]
    assert len(got) == len(set(got)) == len(wanted), "each run once"
    assert {(tuple(float(x) for x in k), f, t) for k, f, t in got} == {
        (tuple(float(x) for x in k), f, t) for k, f, t in wanted
    }
    assert all(float(r["t_end"]) == profile.stop_time for r in rows), "no discarded run"
    assert f"{len(wanted)} sweep runs" in first.stderr, first.stderr
    assert second.returncode == 0 and "0 sweep runs and 0 time-history sets computed" in second.stderr, second.stderr


# ---------------------------------------------------------------------------
# the case definitions against the model description


def _number(type_el, attr: str, default: float) -> float:
    return float(type_el.get(attr)) if type_el.get(attr) is not None else default


def test_case_variables_exist_with_their_types_and_defaults(pc, variables):
    for name, default in pc.CASE_DEFAULTS.items():
        assert name in variables, name
        var, typ = variables[name]
        assert var.get("causality") in ("parameter", "input"), name
        assert typ.tag == ("Integer" if isinstance(default, int) else "Real"), name
        assert float(typ.get("start")) == default, f"{name}: default {default} vs start {typ.get('start')}"


def test_case_values_are_inside_the_declared_ranges(pc, variables):
    cases = {c for fam in pc.FAMILIES for c in fam.cases} | {c for w in pc.WINDOWS for c in w.cases}
    cases |= {c.with_(solver=s) for w in pc.WINDOWS for c in w.cases for s, _ in pc.SENSITIVITY_SETTINGS}
    for c in cases:
        for name, value in c.values.items():
            typ = variables[name][1]
            assert _number(typ, "min", -float("inf")) <= value <= _number(typ, "max", float("inf")), (
                c.label,
                name,
                value,
            )


def test_fibre_masses_are_masses_of_one_fibre(pc, variables):
    """m_v is one fibre's mass (shared by its point masses): the paper's
    masses per fibre go in as they are, the steel wire being the start value."""
    var, typ = variables["m_v"]
    assert var.get("description").startswith("Mass of one fibre, shared equally by its n_masses point masses")
    assert pc.FIBRE_MASS["steel wire"] == float(typ.get("start"))


def test_only_the_1099_N_preload_exceeds_the_fibre_length(pc, variables):
    """The FMU refuses a static tension (n + 1) F_pre_paper >= k_v l_eq."""
    k_v, a, d = (float(variables[name][1].get("start")) for name in ("k_v", "a", "d"))
    limit = k_v * (a**2 + d**2) ** 0.5
    n = pc.CASE_DEFAULTS["n_masses"]
    assert all((n + 1) * p < limit for p in pc.PRELOADS)
    assert (n + 1) * pc.PRELOAD_NOT_REPRESENTABLE > limit
