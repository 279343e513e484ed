"""Computing and reading the paper's cases (``paper_cases.py``).

Sweeps go through ``examples/sweep.py``'s machinery (its LocalCluster, worker
plugin, runner, CSV rows and resume), all into one CSV whose columns are
``paper_cases.CASE_NAMES``: a run shared by two figures (the steel-wire base
case is in four families) is computed once, and an interrupted computation
continues where it stopped.  Time histories are run in this process on
sweep.py's ``FmuRunner``.
"""

from __future__ import annotations

import csv
import dataclasses
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fmu_identity  # noqa: E402  (next to this file)
import paper_cases as pc  # noqa: E402
import sweep  # noqa: E402  (examples/sweep.py)

SWEEPS_CSV = "sweeps.csv"


@dataclasses.dataclass(frozen=True)
class Job:
    """Frequencies of one case at one tolerance (the solver is in the case)."""

    case: pc.Case
    freqs: tuple[float, ...]
    tolerance: float


def jobs(profile: pc.Profile) -> list[Job]:
    """Every sweep of a profile, the narrow windows first (the claims most
    sensitive to the grid), then the families, then the sensitivity runs."""
    out: list[Job] = []
    for w in pc.WINDOWS:
        for c in w.cases:
            if w.key in profile.windows:
                out.append(Job(c, tuple(sweep.parse_freqs(profile.windows[w.key])), pc.TOLERANCE))
    for fam in pc.FAMILIES:
        for c in fam.cases:
            out.append(Job(c, tuple(sweep.parse_freqs(profile.grid(fam))), pc.TOLERANCE))
    for w in pc.WINDOWS:
        if w.key in profile.sensitivity:
            freqs = tuple(sweep.parse_freqs(profile.sensitivity[w.key]))
            for solver, tol in pc.SENSITIVITY_SETTINGS:
                out.append(Job(w.cases[0].with_(solver=solver), freqs, tol))
    return out


def settings(profile: pc.Profile, tolerance: float = pc.TOLERANCE) -> sweep.Settings:
    """The sweep settings of a profile."""
    return sweep.Settings(profile.stop_time, pc.STEP, tolerance)


def parameters(values: dict, model_description) -> list[sweep.Parameter]:
    """sweep.Parameters of ``values`` (name -> value, in that order; a
    case's are in CASE_NAMES order).  Inputs (psi, x) are set before
    initialization like the parameters, then held."""
    variables = {v.name: v for v in model_description.modelVariables}
    out = []
    for name, value in values.items():
        var = variables[name]
        typed = {"Real": float, "Integer": int, "Boolean": bool}[var.type](value)
        out.append(sweep.Parameter(name, var.valueReference, var.type, typed, var.unit or ""))
    return out


def ensure_sweeps(profile: pc.Profile, data_dir: Path, fmu: Path, workers: int | None, progress: bool) -> int:
    """Compute the runs of ``jobs(profile)`` that ``data_dir/sweeps.csv``
    does not hold yet; returns how many were computed."""
    fmu_bytes, md = sweep.load_fmu(fmu)
    path = data_dir / SWEEPS_CSV
    template = parameters(pc.CASE_DEFAULTS, md)
    columns = sweep.csv_columns(template)
    rows, _ = sweep.read_rows(path, columns, template)
    todo, queued = [], set()  # a run asked for by two families is computed once
    for job in jobs(profile):
        params = parameters(job.case.values, md)
        plan = sweep.Plan(fmu_bytes, list(job.freqs), params, settings(profile, job.tolerance))
        texts = [p.text for p in params]
        missing = []
        for f in sweep.pending(plan, rows):
            key = sweep.row_key(f, texts, plan.settings)
            if key not in queued:
                queued.add(key)
                missing.append(f)
        if missing:
            todo.append((plan, missing))
    if not todo:
        return 0
    fmu_identity.record(data_dir, fmu)  # refuses to mix the runs of two FMUs
    client, cluster = sweep.open_client(None, workers)
    try:
        with open(path, "a", newline="", encoding="utf-8") as stream:
            for plan, missing in todo:
                sink = sweep.CsvSink(stream, columns, write_header=stream.tell() == 0)
                sweep.run_sweep(
                    client,
                    fmu_bytes,
                    missing,
                    plan.params,
                    plan.settings,
                    lambda result, plan=plan, sink=sink: sink(sweep.csv_row(result, plan.params, plan.settings)),
                    progress,
                )
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return sum(len(m) for _, m in todo)


# ---------------------------------------------------------------------------
# reading the sweeps


@dataclasses.dataclass(frozen=True)
class Point:
    """One sweep run as read back from the CSV."""

    f: float
    phi_min: float  # [deg]
    phi_max: float  # [deg]
    F_v1_max: float  # [N]
    F_v2_max: float  # [N]
    flipped: bool
    t_end: float

    @property
    def amplitude(self) -> float:
        """max |φ| [deg]."""
        return max(abs(self.phi_min), abs(self.phi_max))


class Sweeps:
    """The rows of sweeps.csv, looked up by case, tolerance and stop time."""

    def __init__(self, path: Path):
        with open(path, newline="", encoding="utf-8") as fh:
            self.rows = list(csv.DictReader(fh))
        # (tolerance, stop time, case values in CASE_NAMES order) -> {f: Point}; a later row wins
        self._index: dict[tuple, dict[float, Point]] = {}
        for r in self.rows:
            key = (float(r["tolerance"]), float(r["stop_time"]), *(float(r[n]) for n in pc.CASE_NAMES))
            f = float(r["f"])
            self._index.setdefault(key, {})[f] = Point(
                f,
                float(r["phi_min_deg"]),
                float(r["phi_max_deg"]),
                float(r["F_v1_max"]),
                float(r["F_v2_max"]),
                r["flipped"] == "true",
                float(r["t_end"]),
            )

    def points(
        self, case: pc.Case, stop_time: float, tolerance: float = pc.TOLERANCE, freqs: Iterable[float] | None = None
    ) -> list[Point]:
        """Points of a case sorted by f (only ``freqs`` if given)."""
        key = (float(tolerance), float(stop_time), *(float(case.values[n]) for n in pc.CASE_NAMES))
        found = self._index.get(key, {})
        keep = None if freqs is None else {float(f) for f in freqs}
        return [found[f] for f in sorted(found) if keep is None or f in keep]


# ---------------------------------------------------------------------------
# time histories


def history(
    runner: sweep.FmuRunner, params: Sequence[sweep.Parameter], f: float, s: sweep.Settings, every: float
) -> tuple[list[float], list[float]]:
    """(t, φ [deg]) of one run, sampled every ``every`` seconds (a multiple
    of the communication step), on sweep.py's communication points."""
    runner.start(f, params, s)
    vr = runner.vrs["phi"]
    stride = max(1, round(every / s.step))
    ts, phis = [0.0], [runner.slave.getReal([vr])[0] * sweep.DEG_PER_RAD]
    for k, (t, h) in enumerate(sweep.communication_points(s.stop_time, s.step), start=1):
        runner.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if k % stride == 0:
            ts.append(t + h)
            phis.append(runner.slave.getReal([vr])[0] * sweep.DEG_PER_RAD)
    runner.slave.terminate()
    return ts, phis


def history_path(data_dir: Path, h: pc.History) -> Path:
    return data_dir / f"{h.key}.csv"


def ensure_histories(profile: pc.Profile, data_dir: Path, fmu: Path) -> int:
    """Compute the time-history CSVs (t, then φ [deg] per panel) that are
    missing; returns how many were written."""
    todo = [h for h in pc.HISTORIES if not history_path(data_dir, h).exists()]
    if not todo:
        return 0
    fmu_identity.record(data_dir, fmu)
    fmu_bytes, md = sweep.load_fmu(fmu)
    runner = sweep.FmuRunner(fmu_bytes, instance_name="paper-history")
    try:
        for h in todo:
            columns = []
            for _, c, f in h.panels:
                columns.append(history(runner, parameters(c.values, md), f, settings(profile), profile.history_step))
            data_dir.mkdir(parents=True, exist_ok=True)
            with open(history_path(data_dir, h), "w", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh, lineterminator="\n")
                w.writerow(["t", *(label.split(")")[0] for label, _, _ in h.panels)])
                for i, t in enumerate(columns[0][0]):
                    w.writerow([f"{t:.6g}", *(f"{col[1][i]:.6g}" for col in columns)])
    finally:
        runner.close()
    return len(todo)


def read_history(data_dir: Path, h: pc.History) -> tuple[list[float], list[list[float]]]:
    """(t, [φ of each panel]) of a stored time history."""
    with open(history_path(data_dir, h), newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))[1:]
    t = [float(r[0]) for r in rows]
    return t, [[float(r[i + 1]) for r in rows] for i in range(len(h.panels))]
