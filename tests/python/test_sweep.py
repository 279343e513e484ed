"""Tests of examples/sweep.py, the extremes-vs-frequency sweep on dask.

* Small sweeps (4 frequencies, 1 s) of the massless (``n_masses=0``) and a
  point-mass (``n_masses=2``) model through the command line and a real
  LocalCluster of 2 workers, checked against direct ``fmpy.simulate_fmu``
  runs with the same step, tolerance and parameters: same FMU, same
  communication points, so the extremes agree to rounding (1e-12).
* The resume path: a CSV cut after one row (and in the middle of the next)
  gets only the missing frequencies, and ends up equal to the full run.
* The error paths: a bad parameter name, a value the FMU rejects, an
  unreachable scheduler: exit status 1 and one line, no traceback.
* Unit level (the module imported): frequency and ``--set`` parsing, the
  plot, and one FMU instance per worker, reset between runs, freed at the end.

The FMU is target/fmu/FibrePendulum.fmu (conftest's ``fmu_path``) unless the
environment variable FIBRE_PENDULUM_FMU names another build.
"""

from __future__ import annotations

import csv
import importlib.util
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
SWEEP_PY = REPO_ROOT / "examples" / "sweep.py"
FREQS = [1.0, 3.0, 5.0, 7.0]
FREQ_SPEC = "1:7:2"
STOP_TIME = 1.0
STEP = 1e-3  # the DefaultExperiment's stepSize and tolerance, the sweep's defaults
TOL = 1e-4
CLI_COMMON = ("--freqs", FREQ_SPEC, "--stop-time", str(STOP_TIME), "--workers", "2", "--no-progress")
RESULT_COLUMNS = ["f", "phi_min_deg", "phi_max_deg", "F_v1_max", "F_v2_max", "flipped"]


# ---------------------------------------------------------------------------
# fixtures and helpers


@pytest.fixture(scope="module")
def fmu(request) -> Path:
    """The FMU under test."""
    override = os.environ.get("FIBRE_PENDULUM_FMU")
    return Path(override) if override else request.getfixturevalue("fmu_path")


@pytest.fixture(scope="module")
def sweep():
    """examples/sweep.py imported as the module ``sweep``."""
    spec = importlib.util.spec_from_file_location("sweep", SWEEP_PY)
    module = importlib.util.module_from_spec(spec)
    sys.modules["sweep"] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def md(fmu):
    from fmpy import read_model_description

    return read_model_description(str(fmu))


def run_cli(fmu: Path, *args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """``python examples/sweep.py --fmu FMU ARGS`` with this interpreter (the venv's)."""
    return subprocess.run(
        [sys.executable, str(SWEEP_PY), "--fmu", str(fmu), *args],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def read_csv(path: Path) -> tuple[list[str], list[dict]]:
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        return list(reader.fieldnames), list(reader)


def by_f(rows: list[dict]) -> list[dict]:
    return sorted(rows, key=lambda r: float(r["f"]))


def assert_one_line_error(proc: subprocess.CompletedProcess, *needles: str) -> str:
    """Exit status 1, a single 'sweep.py: error: ...' line, no traceback."""
    err = proc.stderr.strip()
    assert proc.returncode == 1, (proc.returncode, proc.stderr)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert len(err.splitlines()) == 1, proc.stderr
    assert err.startswith("sweep.py: error: "), err
    for needle in needles:
        assert needle in err, err
    return err


@pytest.fixture(scope="module")
def swept(fmu, tmp_path_factory) -> dict:
    """n_masses -> (csv path, completed process) of the CLI sweeps; the
    massless one also draws the plot."""
    out = tmp_path_factory.mktemp("sweep")
    runs = {}
    for n in (0, 2):
        csv_path = out / f"n{n}.csv"
        extra = ("--plot", str(out / f"n{n}.png")) if n == 0 else ()
        proc = run_cli(fmu, *CLI_COMMON, "--set", f"n_masses={n}", "--out", str(csv_path), *extra)
        assert proc.returncode == 0, proc.stderr
        runs[n] = (csv_path, proc)
    return runs


# ---------------------------------------------------------------------------
# command line: results against direct fmpy runs


@pytest.mark.parametrize("n_masses", [0, 2], ids=["massless", "point-mass-2"])
def test_sweep_matches_direct_fmpy_runs(swept, fmu, n_masses, report):
    from fmpy import simulate_fmu

    csv_path, proc = swept[n_masses]
    columns, rows = read_csv(csv_path)
    assert columns == [*RESULT_COLUMNS, "n_masses", "stop_time", "step", "tolerance", "t_end"]
    assert sorted(float(r["f"]) for r in rows) == FREQS
    assert "4 computed, 0 already in" in proc.stderr
    worst = 0.0
    for row in rows:
        assert row["n_masses"] == str(n_masses)
        assert (float(row["stop_time"]), float(row["step"]), float(row["tolerance"])) == (STOP_TIME, STEP, TOL)
        assert float(row["t_end"]) == pytest.approx(STOP_TIME, abs=1e-12)
        res = simulate_fmu(
            str(fmu),
            stop_time=STOP_TIME,
            output_interval=STEP,
            relative_tolerance=TOL,
            start_values={"n_masses": n_masses, "f": float(row["f"])},
            output=["phi", "F_v1", "F_v2"],
        )
        phi_deg = res["phi"] * (180.0 / math.pi)
        direct = {
            "phi_min_deg": phi_deg.min(),
            "phi_max_deg": phi_deg.max(),
            "F_v1_max": res["F_v1"].max(),
            "F_v2_max": res["F_v2"].max(),
        }
        for col, want in direct.items():
            got = float(row[col])
            worst = max(worst, abs(got - want) / max(1.0, abs(want)))
            assert got == pytest.approx(want, rel=1e-12, abs=1e-12), (row["f"], col)
        assert row["flipped"] == ("true" if max(abs(phi_deg.min()), abs(phi_deg.max())) > 90 else "false")
    report[f"sweep n_masses={n_masses}: max rel. deviation from simulate_fmu"] = worst


def free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture()
def external_scheduler():
    """A ``dask scheduler`` and one ``dask worker`` started as separate
    processes, as a user starts them on a cluster (docs/examples.md); their address."""
    dask = Path(sys.executable).with_name("dask")
    address = f"tcp://127.0.0.1:{free_port()}"
    common = ("--no-dashboard",)
    procs = [subprocess.Popen([dask, "scheduler", "--port", address.rsplit(":", 1)[1], *common],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    procs.append(subprocess.Popen([dask, "worker", address, "--nworkers", "1", "--nthreads", "1", *common],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    try:
        yield address
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in procs:
            proc.wait(timeout=30)


def test_sweep_on_an_existing_scheduler_equals_the_local_cluster(swept, fmu, tmp_path, external_scheduler):
    """``--scheduler ADDRESS`` runs on separately started processes and gives
    the LocalCluster's rows exactly (same FMU, same communication points)."""
    out = tmp_path / "ext.csv"
    proc = run_cli(fmu, *CLI_COMMON, "--set", "n_masses=0", "--scheduler", external_scheduler, "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert f"of the scheduler at {external_scheduler}" in proc.stderr, proc.stderr
    assert by_f(read_csv(out)[1]) == by_f(read_csv(swept[0][0])[1])


def test_plot_is_written(swept):
    png = swept[0][0].with_suffix(".png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000  # axes, two curves, labels, legend, title


# ---------------------------------------------------------------------------
# command line: resume


def test_resume_computes_only_missing_frequencies(swept, fmu, tmp_path):
    full_path, _ = swept[0]
    lines = full_path.read_text().splitlines(keepends=True)
    part = tmp_path / "part.csv"
    # header, one complete row and half of the next, as an interrupted write leaves it
    part.write_text(lines[0] + lines[1] + lines[2][: len(lines[2]) // 2])

    proc = run_cli(fmu, *CLI_COMMON, "--set", "n_masses=0", "--out", str(part))
    assert proc.returncode == 0, proc.stderr
    assert "4 frequencies: 3 computed, 1 already in" in proc.stderr, proc.stderr
    cols_full, rows_full = read_csv(full_path)
    cols_part, rows_part = read_csv(part)
    assert cols_part == cols_full
    assert by_f(rows_part) == by_f(rows_full)

    again = run_cli(fmu, *CLI_COMMON, "--set", "n_masses=0", "--out", str(part))
    assert again.returncode == 0, again.stderr
    assert "4 frequencies: 0 computed, 4 already in" in again.stderr, again.stderr
    assert read_csv(part)[1] == rows_part


def test_interrupt_keeps_the_rows_written(fmu, tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) in the
    middle of a sweep: exit status 130, no traceback from the client or the
    LocalCluster's workers, and every row written so far is complete."""
    out = tmp_path / "int.csv"
    # SIGINT handled as in an interactive shell, even where this test runs with it ignored (a background job)
    interactive = (
        "import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
        "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], run_name='__main__')"
    )
    cmd = [sys.executable, "-c", interactive, str(SWEEP_PY), "--fmu", str(fmu), "--freqs", "1:30:0.5"]
    cmd += ["--stop-time", "3", "--workers", "2", "--no-progress", "--out", str(out)]
    proc = subprocess.Popen(cmd, cwd=REPO_ROOT, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists() and out.read_text().count("\n") >= 2:  # header and a first row
                break
            time.sleep(0.05)
        assert proc.poll() is None, "the sweep ended before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("sweep.py: interrupted"), err
    columns, rows = read_csv(out)
    assert 1 <= len(rows) < 59
    assert all(len(r) == len(columns) and None not in r.values() for r in rows)
    assert all(math.isfinite(float(r["phi_max_deg"])) for r in rows)


# ---------------------------------------------------------------------------
# command line: errors


def test_bad_parameter_name_lists_close_matches(fmu, tmp_path):
    proc = run_cli(fmu, *CLI_COMMON, "--set", "F_prel=661", "--out", str(tmp_path / "x.csv"))
    assert_one_line_error(proc, "F_prel", "close matches: F_pre, F_pre_paper")
    assert not (tmp_path / "x.csv").exists()


def test_rejected_value_passes_the_fmu_message(fmu, tmp_path):
    proc = run_cli(fmu, *CLI_COMMON, "--set", "k_v=-1", "--out", str(tmp_path / "x.csv"))
    err = assert_one_line_error(proc, "--set k_v=-1", "fmi2SetReal")
    assert "outside its range" in err  # the FMU's own log message
    assert not (tmp_path / "x.csv").exists()


def test_unreachable_scheduler_fails_within_seconds(fmu, tmp_path):
    started = time.monotonic()
    proc = run_cli(fmu, *CLI_COMMON, "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path / "x.csv"))
    elapsed = time.monotonic() - started
    assert_one_line_error(proc, "tcp://127.0.0.1:1")
    assert elapsed < 20.0
    assert not (tmp_path / "x.csv").exists()


# ---------------------------------------------------------------------------
# unit level


def test_parse_freqs(sweep):
    assert sweep.parse_freqs(["1:2:0.5"]) == [1.0, 1.5, 2.0]
    grid = sweep.parse_freqs(["0.1:10:0.1"])
    assert len(grid) == 100 and grid[0] == 0.1 and grid[2] == 0.3 and grid[-1] == 10.0
    log = sweep.parse_freqs(["log:0.1:200:50"])
    assert len(log) == 50 and log[0] == 0.1 and log[-1] == 200.0
    ratios = [b / a for a, b in zip(log, log[1:], strict=False)]
    assert max(ratios) == pytest.approx(min(ratios), rel=1e-9)
    assert sweep.parse_freqs(["3:5:1", "4", "5:6:1"]) == [3.0, 4.0, 5.0, 6.0]  # union, sorted
    for bad in ("1:2", "a:b:c", "1:2:0", "2:1:0.5", "log:0:10:5", "log:1:10"):
        with pytest.raises(sweep.SweepError):
            sweep.parse_freqs([bad])


def test_parse_sets_uses_the_model_description_types(sweep, md):
    params = sweep.parse_sets(["clamp_force=true", "F_pre=661", "n_masses=10"], md)
    assert [(p.name, p.kind, p.value) for p in params] == [
        ("F_pre", "Real", 661.0),
        ("n_masses", "Integer", 10),
        ("clamp_force", "Boolean", True),
    ]
    assert [type(p.value) for p in params] == [float, int, bool]
    for bad, needle in [
        ("n_masses=1.5", "Integer"),
        ("clamp_force=maybe", "true or false"),
        ("phi=1", "output, not a parameter"),
        ("f=3", "--freqs"),
        ("l_eq=1", "calculatedParameter"),
        ("F_pre", "NAME=VALUE"),
    ]:
        with pytest.raises(sweep.SweepError, match=needle):
            sweep.parse_sets([bad], md)


def test_plot_axes(sweep, tmp_path):
    assert sweep.use_log_x([1.0, 5.0, 10.0]) is False  # one decade: linear
    assert sweep.use_log_x([0.1, 10.0]) is True  # two decades
    assert sweep.use_log_x([0.0, 200.0]) is False  # 0 Hz cannot go on a log axis
    settings = sweep.Settings(10.0, 1e-3, 1e-4)
    rows = [
        {"f": "1.0", "phi_min_deg": "-2.0", "phi_max_deg": "2.0", "flipped": "false"},
        {"f": "30.0", "phi_min_deg": "-120.0", "phi_max_deg": "95.0", "flipped": "true"},
    ]
    params = [sweep.Parameter("F_pre", 108, "Real", 661.0, "N")]
    png = sweep.plot_sweep(rows, params, settings, tmp_path / "p.png")
    assert png.stat().st_size > 10_000
    assert sweep.describe(params, settings).startswith("F_pre = 661 N;")


def test_one_instance_per_worker_reset_between_runs(sweep, fmu):
    """6 runs on 2 workers: each worker extracts and instantiates the FMU
    once, its instance does consecutive runs (reset in between) with the
    same results as a fresh instance, and the sweep's end frees it."""
    fmu_bytes = fmu.read_bytes()
    settings = sweep.Settings(0.3, STEP, TOL)
    params = [sweep.Parameter("n_masses", 120, "Integer", 0)]
    freqs = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    results = []
    client, cluster = sweep.open_client(None, 2)
    try:
        sweep.run_sweep(client, fmu_bytes, freqs, params, settings, results.append, progress=False)
        plugins_left = client.run(lambda dask_worker: sorted(dask_worker.plugins))
    finally:
        client.close()
        cluster.close()
    assert sorted(r["f"] for r in results) == freqs
    instances: dict[int, set] = {}
    for r in results:
        instances.setdefault(r["_worker"], set()).add(r["_instance"])
    assert 1 <= len(instances) <= 2 and all(len(ids) == 1 for ids in instances.values())
    for ident in {r["_instance"] for r in results}:
        runs = sorted(r["_runs"] for r in results if r["_instance"] == ident)
        assert runs == list(range(1, len(runs) + 1))
    assert not any(os.path.exists(r["_unzipdir"]) for r in results)  # freed and removed
    assert not any(name.startswith("fibre-pendulum-") for names in plugins_left.values() for name in names)

    fresh = sweep.FmuRunner(fmu_bytes)
    try:
        for r in results:  # a new instance, other order: same numbers
            again = fresh.run(r["f"], params, settings)
            for col in ("phi_min_deg", "phi_max_deg", "F_v1_max", "F_v2_max"):
                assert again[col] == r[col], (r["f"], col)
    finally:
        fresh.close()
    assert not os.path.exists(fresh.tmpdir)


def test_extraction_removed_when_instantiation_fails(sweep, tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises(Exception):  # noqa: B017 - whatever fmpy raises for a non-FMU
        sweep.FmuRunner(b"not a zip file")
    assert list(tmp_path.iterdir()) == []
