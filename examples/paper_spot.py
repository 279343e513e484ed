"""Spot re-run of the verification data with the current FMU.

When the current FMU's results fingerprint (``fingerprint.results_fingerprint``)
differs from that of the FMU that made ``docs/verification/data``
(``fmu_identity.json``) and from that of the stored spot re-run,
``verification_report.py --check`` re-runs a few of the committed sweep
points with the current FMU instead of trusting them:

* every *marginal* point of the sensitivity windows (a frequency where the
  solvers and tolerances disagree on the flip or differ by more than 10 %,
  ``verification_report.marginal_points``), at the window's own setting;
* for each claim that rests on sweep points, the non-flipped point of
  largest |φ| it reads and the first flipped one (if any), at tolerance 1e-4
  (``verification_report.claim_points``).

A point reproduces when its flip status is the committed one and, if it did
not flip, its max |φ| lies within the numerics' own sensitivity of the
committed value (``bound_deg``).
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import paper_cases as pc  # noqa: E402
import paper_data as pd  # noqa: E402
import sweep  # noqa: E402

#: Tolerance of the second run that measures a point's sensitivity (100x
#: tighter than the committed 1e-4).
TIGHTER = 100.0
#: Budget of the global error of φ per unit tolerance (conftest.accuracy_bound:
#: 50 tol rad over ~10 periods of the lightly damped oscillation); the floor of
#: a bound when the two tolerances happen to take the same steps.
ERROR_PER_TOL_RAD = 50.0


@dataclasses.dataclass(frozen=True)
class Spot:
    """A committed sweep point to re-run and why."""

    reason: str  # "claim 8", "marginal x0_055"
    case: pc.Case
    point: pd.Point
    tolerance: float
    spread_deg: float | None = None  # committed spread over the sensitivity settings (marginal points)


@dataclasses.dataclass(frozen=True)
class Outcome:
    spot: Spot
    amplitude: float  # current FMU, max |φ| [deg]
    flipped: bool
    bound_deg: float
    ok: bool

    def line(self) -> str:
        p, s = self.spot.point, self.spot
        solver = s.case.values["solver"]
        now = "flipped" if self.flipped else f"{self.amplitude:.4f}°"
        was = "flipped" if p.flipped else f"{p.amplitude:.4f}°"
        bound = "" if p.flipped or self.flipped else f", |Δ| {abs(self.amplitude - p.amplitude):.2e}° ≤ {self.bound_deg:.2e}°?"
        return (
            f"{'ok  ' if self.ok else 'FAIL'} {s.reason}: {s.case.label}, solver {solver}, tol {s.tolerance:g}, "
            f"{p.f:g} Hz: committed {was}, now {now}{bound}"
        )


def bound_deg(committed: float, now: float, now_tight: float | None, spread: float | None, tol: float) -> float:
    """How far the current max |φ| may lie from the committed one.

    Both FMUs' values carry a numerical error of the size of their tolerance
    sensitivity s = |A(tol) - A(tol / 100)| (the tighter run is closer to the
    converged value), so two correct FMUs differ by up to 2 s; a marginal
    point's sensitivity is its committed spread over the solvers and
    tolerances.  Never below the error budget ERROR_PER_TOL_RAD * tol."""
    floor = math.degrees(ERROR_PER_TOL_RAD * tol)
    s = 0.0
    if now_tight is not None:
        s = 2.0 * abs(now - now_tight)
    if spread is not None:
        s = max(s, spread)
    return max(s, floor)


def unique(spots: Iterable[Spot]) -> list[Spot]:
    """One spot per (case values, f, tolerance), with the reasons of all
    (the first spot's spread kept)."""
    merged: dict[tuple, Spot] = {}
    for s in spots:
        key = (tuple(sorted(s.case.values.items())), s.point.f, s.tolerance)
        if key in merged:
            first = merged[key]
            merged[key] = dataclasses.replace(first, reason=f"{first.reason}, {s.reason}")
        else:
            merged[key] = s
    return list(merged.values())


def rerun(spots: Sequence[Spot], fmu: Path, stop_time: float) -> list[Outcome]:
    """Run every spot with the FMU at ``fmu`` (one instance, in this process)."""
    fmu_bytes, md = sweep.load_fmu(fmu)
    runner = sweep.FmuRunner(fmu_bytes, instance_name="paper-spot")
    out = []
    try:
        for s in spots:
            params = pd.parameters(s.case.values, md)
            now = _amplitude(runner.run(s.point.f, params, sweep.Settings(stop_time, pc.STEP, s.tolerance)))
            tight = None
            if s.spread_deg is None and not now[1]:
                settings = sweep.Settings(stop_time, pc.STEP, s.tolerance / TIGHTER)
                tight = _amplitude(runner.run(s.point.f, params, settings))[0]
            b = bound_deg(s.point.amplitude, now[0], tight, s.spread_deg, s.tolerance)
            same_flip = now[1] == s.point.flipped
            ok = same_flip and (s.point.flipped or abs(now[0] - s.point.amplitude) <= b)
            out.append(Outcome(s, now[0], now[1], b, bool(ok)))
    finally:
        runner.close()
    return out


def _amplitude(row: dict) -> tuple[float, bool]:
    return max(abs(row["phi_min_deg"]), abs(row["phi_max_deg"])), bool(row["flipped"])


#: The measurements a claim rests on that are re-run (the cross-check's
#: reference runs do not depend on the FMU and are covered by tests/python).
MEASUREMENTS = ("calculated", "preload_1099", "free_vibration", "static_angle")


@dataclasses.dataclass(frozen=True)
class MeasurementOutcome:
    name: str  # "free_vibration/massless (n_masses = 0), phi_start = 0.01 rad"
    committed: object
    now: object
    bound: float
    ok: bool

    def line(self) -> str:
        return f"{'ok  ' if self.ok else 'FAIL'} measurement {self.name}: committed {self.committed!r}, now {self.now!r} (bound {self.bound:.2e})"


def leaves(value, prefix: str = "") -> dict[str, object]:
    """Flatten nested dicts/lists to {'a/b/0': leaf}."""
    if isinstance(value, dict):
        return {k: v for key, x in value.items() for k, v in leaves(x, f"{prefix}{key}/").items()}
    if isinstance(value, list):
        return {k: v for i, x in enumerate(value) for k, v in leaves(x, f"{prefix}{i}/").items()}
    return {prefix.rstrip("/"): value}


def rerun_measurements(committed: dict, fmu: Path, pm) -> list[MeasurementOutcome]:
    """Re-run MEASUREMENTS (``paper_measurements`` as ``pm``) with the FMU at
    ``fmu`` at the paper's tolerance and 100x tighter; a number reproduces
    within twice its own tolerance sensitivity (floor: 1e-9 relative, the
    closed-form calculated parameters), a message (or its absence) exactly
    in whether there is one."""
    runs = {}
    for tol in (pc.TOLERANCE, pc.TOLERANCE / TIGHTER):
        f = pm.Fmu(fmu, tolerance=tol)
        try:
            runs[tol] = {name: leaves(pm.MEASUREMENTS[name](f)) for name in MEASUREMENTS}
        finally:
            f.close()
    out = []
    for name in MEASUREMENTS:
        was = leaves(committed.get(name, {}))
        now, tight = runs[pc.TOLERANCE][name], runs[pc.TOLERANCE / TIGHTER][name]
        for key in sorted(set(was) | set(now)):
            a, b = was.get(key), now.get(key)
            label = f"{name}/{key}"
            if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
                bound = max(2.0 * abs(b - tight[key]), 1e-9 * (1.0 + abs(a)))
                out.append(MeasurementOutcome(label, a, b, bound, bool(abs(a - b) <= bound)))
            else:  # strings (the FMU's message), None: present or not
                out.append(MeasurementOutcome(label, a, b, 0.0, (a is None) == (b is None)))
    return out


RESULT_JSON = "spot_check.json"


def load_result(where: Path, name: str = RESULT_JSON) -> dict | None:
    """A stored spot re-run (``verification_report.py --spot``), or None."""
    path = where / name
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else None


def store_result(result: dict, where: Path, name: str = RESULT_JSON) -> None:
    where.mkdir(parents=True, exist_ok=True)
    (where / name).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n", encoding="utf-8")
