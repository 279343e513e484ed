#!/usr/bin/env python3
"""The verification report: each claim of the paper's section 4 against the FMU.

    python examples/verification_report.py          # compute what is missing, draw, write the report
    python examples/verification_report.py --check  # regenerate the Markdown from the committed data,
                                                     # exit 1 if it differs from docs/verification/README.md

Data: ``docs/verification/data`` (sweeps.csv, the time histories and
measurements.json, computed by ``paper_data.py`` / ``paper_measurements.py``
with the ``full`` profile of ``paper_cases.py``); figures:
``docs/verification/figures`` (``paper_figures.py``).  Every number in the
report is read from those files; the verdicts follow from the criteria
written next to each claim below.
"""

from __future__ import annotations

import argparse
import difflib
import hashlib
import math
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fmu_identity  # noqa: E402
import paper_cases as pc  # noqa: E402
import paper_data as pd  # noqa: E402
import paper_figures as pf  # noqa: E402
import paper_measurements as pm  # noqa: E402
import paper_spot as ps  # noqa: E402
import sweep  # noqa: E402

PROG = "verification_report.py"
REPORT_DIR = pf.FULL_DIR
REPORT = REPORT_DIR / "README.md"
PROFILE = pc.PROFILES["full"]
#: Where --check keeps a spot re-run it had to compute (not committed).
SPOT_CACHE = pf.REPO_ROOT / "target" / "verification-spot.json"
YES, PARTLY, NO, NOT_REPRESENTABLE = "yes", "partly", "no", "not representable"


# ---------------------------------------------------------------------------
# reading the data


class Data:
    """The report's data: sweeps, time histories, measurements."""

    def __init__(self, data_dir: Path):
        self.dir = data_dir
        self.sweeps = pd.Sweeps(data_dir / pd.SWEEPS_CSV)
        self.m = pm.load(data_dir)

    def points(self, case: pc.Case, specs: Sequence[str], tolerance: float = pc.TOLERANCE) -> list[pd.Point]:
        """The points of ``case`` on the grid ``specs``; all must be there."""
        freqs = sweep.parse_freqs(specs)
        pts = self.sweeps.points(case, PROFILE.stop_time, tolerance, freqs)
        if len(pts) != len(freqs):
            raise SystemExit(
                f"{PROG}: {case.label} (tol {tolerance:g}): {len(freqs) - len(pts)} of {len(freqs)} runs missing in the data; run without --check"
            )
        self.read(case, pts, tolerance)
        return pts

    def read(self, case: pc.Case, pts: list[pd.Point], tolerance: float) -> None:
        """Hook: every list of points a claim reads (RecordingData)."""

    def low(self, case: pc.Case) -> list[pd.Point]:
        return self.points(case, PROFILE.low)

    def full(self, case: pc.Case) -> list[pd.Point]:
        """0.1-200 Hz: the low grid, the high grid and (mass family) its extra points."""
        high = PROFILE.mass_high if case in pc.MASS_CASES else PROFILE.high
        return self.points(case, (*PROFILE.low, *high))

    def window(self, key: str, case: pc.Case) -> list[pd.Point]:
        return self.points(case, PROFILE.windows[key])


# ---------------------------------------------------------------------------
# analysis helpers


def peak(points: Iterable[pd.Point]) -> pd.Point:
    """The point of largest |φ|."""
    return max(points, key=lambda p: p.amplitude)


def at(points: Sequence[pd.Point], f: float) -> pd.Point:
    """The point at frequency f."""
    return next(p for p in points if math.isclose(p.f, f, rel_tol=1e-9))


def on_grid(points: Sequence[pd.Point], step: float) -> list[pd.Point]:
    """The points whose frequency is a multiple of ``step`` (a coarser grid)."""
    return [p for p in points if abs(p.f / step - round(p.f / step)) < 1e-6]


def flipped(points: Iterable[pd.Point]) -> list[float]:
    return [p.f for p in points if p.flipped]


def ranges(freqs: Sequence[float], grid: Sequence[float]) -> str:
    """'0.1, 0.3–2.5 Hz': runs of consecutive grid points, or 'none'."""
    if not freqs:
        return "none"
    index = {round(f, 9): i for i, f in enumerate(grid)}
    runs: list[list[float]] = []
    for f in sorted(freqs):
        if runs and index[round(f, 9)] == index[round(runs[-1][-1], 9)] + 1:
            runs[-1].append(f)
        else:
            runs.append([f])
    return ", ".join(f"{r[0]:g}" if len(r) == 1 else f"{r[0]:g}–{r[-1]:g}" for r in runs) + " Hz"


def local_maxima(points: Sequence[pd.Point], fmin: float = 0.0) -> list[pd.Point]:
    """Points above fmin whose |φ| exceeds both neighbours'."""
    a = [p.amplitude for p in points]
    return [p for i, p in enumerate(points[1:-1], 1) if p.f >= fmin and a[i] > a[i - 1] and a[i] > a[i + 1]]


def deg(x: float, digits: int = 2) -> str:
    return f"{x:.{digits}f}°"


def hz(x: float) -> str:
    return f"{x:g} Hz"


def grid_text(specs: Sequence[str]) -> str:
    """'0.1–10 Hz step 0.1' for START:STOP:STEP specs."""
    parts = []
    for s in specs:
        bits = s.split(":")
        parts.append(f"{bits[0]}–{bits[1]} Hz step {bits[2]}" if len(bits) == 3 else f"{s} Hz")
    return " + ".join(parts)


def amp_at(points: Sequence[pd.Point], f: float) -> str:
    p = at(points, f)
    return f"{deg(p.amplitude)}{' (flipped)' if p.flipped else ''}"


# ---------------------------------------------------------------------------
# claims


@dataclass
class Claim:
    """One numbered statement of the paper with the FMU's answer."""

    number: str
    paper: str
    fmu: str
    verdict: str
    why: str = ""
    figure: str = ""


def c_natural_frequency(d: Data) -> Claim:
    """Criterion: f_natural within 0.005 Hz of 5.04 and the massless free
    vibration within 1 % of f_natural."""
    calc = d.m["calculated"][pc.PRELOAD_CASES[0].label]["f_natural"]
    fv = d.m["free_vibration"]
    massless = fv[f"{pc.MASS_CASES[0].label}, phi_start = 0.01 rad"]
    steel = {k.split("phi_start = ")[1]: v for k, v in fv.items() if k.startswith(pc.MASS_CASES[2].label)}
    ok = abs(calc - 5.04) < 0.005 and abs(massless / calc - 1) < 0.01
    return Claim(
        "3",
        "natural frequency of the linearized system 5.04 Hz",
        f"calculated parameter `f_natural` = {calc:.4f} Hz; free vibration (no excitation, from rest at φ = 0.01 rad, "
        f"{pm.FREE_VIBRATION_TIME:g} s, zero crossings): massless {massless:.4f} Hz; steel wire, 10 masses "
        + ", ".join(f"{v:.3f} Hz from {k}" for k, v in steel.items()),
        YES if ok else NO,
        "The free vibration with point-mass fibres depends on the amplitude ("
        + ", ".join(f"{v:.3f} Hz from {k}" for k, v in steel.items())
        + "), so the linearized value is checked on the massless model, whose restoring moment is linear on "
        f"either side of the upright position; it is {100 * (massless / calc - 1):+.2f} % off f_natural.",
    )


def c_quasi_static(d: Data) -> Claim:
    """Criterion: the FMU's static angle within 0.01° of 1.52° (yes); else
    the rigid-fibre angle x0/d within 0.01° of 1.52° and the FMU's static
    angle within 0.001° of the independent root (partly: the paper quotes
    the rigid-fibre value); else no."""
    s = d.m["static_angle"]
    low = d.low(pc.BASE)[0]
    ok = abs(s["fmu_deg"] - 1.52) < 0.01
    rigid_value = abs(s["small_angle_deg"] - 1.52) < 0.01
    agrees = abs(s["fmu_deg"] - s["reference_deg"]) < 1e-3
    verdict = YES if ok else PARTLY if rigid_value and agrees else NO
    rigid = ", ".join(deg(a, 4) for a in s["rigid_deg"])
    return Claim(
        "4",
        "quasi-static extremes ±1.52° at x0 = 0.02 m",
        f"static angle for anchors shifted by 0.02 m: FMU {deg(s['fmu_deg'], 4)} (massless, overdamped run, settled: "
        f"change over the last second {s['fmu_change_last_second_deg']:.1e}°), scipy root of the static moment "
        f"{deg(s['reference_deg'], 4)}; sweep at {hz(low.f)} (10 masses): {deg(low.phi_min)} / {deg(low.phi_max)}",
        verdict,
        (
            f"1.52° is the rigid-fibre value: x0/d = {deg(s['small_angle_deg'], 4)} (truncated to 1.52), and the angles "
            f"at which the two fibres reach their free length are {rigid}. The elastic fibre must stretch to hold back "
            "the pendulum's weight as well, so the exact static angle is "
            f"{100 * (s['fmu_deg'] / s['small_angle_deg'] - 1):.1f} % larger. "
            if rigid_value
            else f"x0/d = {deg(s['small_angle_deg'], 4)} is not 1.52° either. "
        )
        + (
            ""
            if agrees
            else f"The FMU's static angle differs from the independent root by {abs(s['fmu_deg'] - s['reference_deg']):.1e}°. "
        )
        + f"At {hz(low.f)} the sweep adds a small dynamic part.",
    )


def resonance_table(d: Data) -> tuple[list[str], dict]:
    """Peak of the base and massless cases on the 0.1 Hz grid and on its
    0.5 Hz and 1 Hz subgrids."""
    rows, peaks = [], {}
    for c in (pc.BASE, pc.MASS_CASES[0]):
        pts = d.low(c)
        for step in (0.1, 0.5, 1.0):
            p = peak(on_grid(pts, step))
            peaks[(c.label, step)] = p
            rows.append(f"| {c.label} | {step:g} Hz | {hz(p.f)} | {deg(p.amplitude)} |")
    return rows, peaks


def c_resonance(d: Data) -> Claim:
    """Criterion: the peak on the 0.1 Hz grid within 0.15 Hz of 5 Hz (yes);
    on the 1 Hz subgrid at 5 Hz only (partly)."""
    _, peaks = resonance_table(d)
    fine, coarse = peaks[(pc.BASE.label, 0.1)], peaks[(pc.BASE.label, 1.0)]
    five = at(d.low(pc.BASE), 5.0)
    verdict = YES if abs(fine.f - 5.0) <= 0.15 else PARTLY if abs(coarse.f - 5.0) < 1e-9 else NO
    m_fine = peaks[(pc.MASS_CASES[0].label, 0.1)]
    return Claim(
        "5",
        "the extreme values of φ (paper's parameters) appear at 5 Hz",
        f"steel wire: peak {deg(fine.amplitude)} at {hz(fine.f)} on the 0.1 Hz grid, {deg(five.amplitude)} at 5 Hz; "
        f"on the 1 Hz subgrid the peak is at {hz(coarse.f)}. Massless: {deg(m_fine.amplitude)} at {hz(m_fine.f)}",
        verdict,
        resonance_why(d, peaks) + branch_independent_model(d, m_fine.f),
        "fig09_mass.png",
    )


def resonance_why(d: Data, peaks: dict) -> str:
    """Where the coarser subgrids put the peak of the steel-wire case."""
    fine = peaks[(pc.BASE.label, 0.1)]
    fn = d.m["calculated"][pc.PRELOAD_CASES[0].label]["f_natural"]
    sub = {step: peaks[(pc.BASE.label, step)].f for step in (0.5, 1.0)}
    text = (
        f"On the 0.1 Hz grid the peak is at {hz(fine.f)}, "
        + ("below" if fine.f < fn else "not below")
        + f" f_natural = {fn:.2f} Hz"
        + (
            " (a softening resonance: the loaded fibre is one-sided and gravity and geometry soften the moment at "
            "large angles, so a run from rest jumps to the large-amplitude branch below f_natural)"
            if fine.f < fn
            else ""
        )
        + "; the 0.5 Hz subgrid puts it at "
        + hz(sub[0.5])
        + ", the 1 Hz subgrid at "
        + hz(sub[1.0])
        + "."
    )
    if abs(sub[1.0] - 5.0) < 1e-9 and abs(fine.f - 5.0) > 0.15:
        text += " A 1 Hz grid shows the peak at 5 Hz, which is what the paper reports."
    return text


def branch_independent_model(d: Data, f: float) -> str:
    """' The independent ... ' for a run against the independent model at the massless peak frequency f."""
    rows = [r for r in d.m["independent_models"] if r["reference"] == "massless" and math.isclose(r["f"], f)]
    if not rows:
        return ""
    r = rows[0]
    dphi = r["max_dphi_deg_tol0.0001"]
    if dphi <= 0.01 * r["max_abs_phi_deg"]:
        return (
            f" The independent scipy model has the same branch: {r['max_abs_phi_deg']:.2f}° at {hz(f)} "
            f"(massless), within {dphi:.1e}° of the FMU (table of the independent models)."
        )
    return (
        f" The independent scipy model differs from the FMU at {hz(f)} (massless) by {dphi:.2f}° (its max abs(φ) "
        f"{r['max_abs_phi_deg']:.2f}°, table of the independent models)."
    )


def preload_table(d: Data) -> tuple[list[str], dict]:
    rows, info = [], {}
    grid = sweep.parse_freqs(PROFILE.low)
    for c in pc.PRELOAD_CASES:
        pts = d.low(c)
        calc = d.m["calculated"][c.label]
        stable = [p for p in pts if not p.flipped]
        p, ps = peak(pts), peak(stable)
        info[c.label] = (p, ps, flipped(pts))
        rows.append(
            f"| {c.values['F_pre_paper']:g} N | {calc['F_static']:.0f} N | {calc['f_natural']:.2f} Hz | "
            f"{hz(ps.f)} ({deg(ps.amplitude)}) | {ranges(flipped(pts), grid)} |"
        )
    return rows, info


def c_preload_165(d: Data) -> Claim:
    """Criterion: peak within 0.3 Hz of 7 Hz (yes), above the base case's
    peak (partly)."""
    _, info = preload_table(d)
    p165 = info[pc.PRELOAD_CASES[1].label][1]
    p0 = info[pc.PRELOAD_CASES[0].label][1]
    fn = d.m["calculated"][pc.PRELOAD_CASES[1].label]["f_natural"]
    verdict = YES if abs(p165.f - 7.0) <= 0.3 else PARTLY if p165.f > p0.f else NO
    return Claim(
        "6",
        "preload 165 N: the frequency of the extreme rises up to 7 Hz",
        f"peak {deg(p165.amplitude)} at {hz(p165.f)} (no preload: {hz(p0.f)}); f_natural = {fn:.2f} Hz",
        verdict,
        f"The preload stiffens the fibres' restoring moment (both fibres taut): f_natural is {fn:.2f} Hz"
        + (" and the softening resonance peaks below it." if p165.f < fn else f"; the peak ({hz(p165.f)}) is not below it."),
        "fig04_preload.png",
    )


def c_preload_trend(d: Data) -> Claim:
    """Criterion: from 165 N on, the peak frequency of the non-flipped runs
    falls and the largest |φ| grows with the preload."""
    _, info = preload_table(d)
    labels = [c.label for c in pc.PRELOAD_CASES[1:]]
    freqs = [info[k][1].f for k in labels]
    amps = [info[k][0].amplitude for k in labels]  # a flipped run's |φ| exceeds every non-flipped one
    falls = all(a > b for a, b in zip(freqs, freqs[1:]))
    grows = all(a < b for a, b in zip(amps, amps[1:]))
    lowest = info[pc.PRELOAD_CASES[-1].label][1]
    return Claim(
        "7",
        "with growing preload the frequency of the extreme then falls (down to 3 Hz) while the extremes grow",
        "peak of the non-flipped runs (165, 661, 1033 N): "
        + ", ".join(f"{hz(f)}" for f in freqs)
        + "; largest |φ| of each: "
        + ", ".join("> 90° (flipped)" if info[k][0].flipped else deg(info[k][0].amplitude, 1) for k in labels),
        YES if falls and grows and lowest.f <= 3.3 else PARTLY if falls and grows else NO,
        f"At 1033 N the largest non-flipped extreme is {deg(lowest.amplitude)} at {hz(lowest.f)}"
        + (
            "; below it the pendulum flips."
            if info[pc.PRELOAD_CASES[-1].label][2] and max(info[pc.PRELOAD_CASES[-1].label][2]) < lowest.f
            else "."
        ),
        "fig04_preload.png",
    )


def c_preload_661(d: Data) -> Claim:
    """Criterion: on the 0.01 Hz grid 3.83 Hz flips and 3.82, 3.84 Hz do
    not (yes); some frequency of the window flips (partly)."""
    c = pc.PRELOAD_CASES[2]
    pts = d.window("preload661", c)
    grid = [p.f for p in pts]
    flips = flipped(pts)
    exact = 3.83 in flips and 3.82 not in flips and 3.84 not in flips
    verdict = YES if exact else PARTLY if flips else NO
    return Claim(
        "8",
        "preload 661 N: first |φ| > 90° at 3.83 Hz (not at 3.82 or 3.84 Hz)",
        f"{grid_text(PROFILE.windows['preload661'])}: |φ| > 90° at {ranges(flips, grid)}; 3.82 / 3.83 / 3.84 Hz: "
        + " / ".join(amp_at(pts, f) for f in (3.82, 3.83, 3.84)),
        verdict,
        (f"The FMU's first flip is {flips[0] - 3.83:+.2f} Hz from the paper's 3.83 Hz. " if flips else "")
        + sensitivity_verdict(d, "preload661"),
        "window_preload661.png",
    )


def c_preload_1033(d: Data) -> Claim:
    """Criterion: the flipped runs are exactly the grid points of
    0.1-2.6 Hz (yes); mostly inside it (partly)."""
    pts = d.low(pc.PRELOAD_CASES[3])
    grid = [p.f for p in pts]
    flips = set(flipped(pts))
    want = {f for f in grid if 0.1 - 1e-9 <= f <= 2.6 + 1e-9}
    inside = len(flips & want)
    verdict = YES if flips == want else PARTLY if inside >= 0.8 * len(want) else NO
    at3 = at(pts, 3.0)
    return Claim(
        "9",
        "preload 1033 N: |φ| > 90° for 0.1–2.6 Hz",
        f"|φ| > 90° at {ranges(sorted(flips), grid)} ({inside} of the {len(want)} grid points in 0.1–2.6 Hz, "
        f"{len(flips - want)} outside); {deg(at3.amplitude)} at 3 Hz",
        verdict,
        (
            ""
            if verdict == YES
            else "The flipping range of a nearly unstable system (f_natural "
            f"{d.m['calculated'][pc.PRELOAD_CASES[3].label]['f_natural']:.2f} Hz) has ragged edges: a run flips or not "
            "depending on the transient."
        ),
        "fig04_preload.png",
    )


def c_preload_1099(d: Data) -> Claim:
    m = d.m["preload_1099"]
    return Claim(
        "10",
        "preload 1099 N: |φ| > 90° at every frequency 0.1–200 Hz",
        (
            f"refused: a static tension of {m['static_tension']:.0f} N exceeds k_v·l_eq = {m['k_v_l_eq']:.0f} N (each of the "
            f"{round(m['static_tension'] / pc.PRELOAD_NOT_REPRESENTABLE)} segments would be shortened by "
            f"{m['segment_shortening'] * 1e3:.1f} mm, more than its "
            f"{m['segment_rest_length'] * 1e3:.1f} mm)"
            if m["message"]
            else "accepted by the FMU"
        ),
        NOT_REPRESENTABLE if m["message"] else NO,
        "Under the segment convention that reproduces the paper's other preload results the rest length of a "
        "segment would be negative; the FMU's message: “" + (m["message"] or "") + "”",
        "fig04_preload.png",
    )


def amplitude_table(d: Data) -> list[str]:
    rows = []
    grid = sweep.parse_freqs(PROFILE.low)
    for c in pc.AMPLITUDE_CASES:
        pts = d.low(c)
        ps = peak([p for p in pts if not p.flipped] or pts)
        rows.append(f"| {c.values['x0']:g} m | {hz(ps.f)} ({deg(ps.amplitude)}) | {ranges(flipped(pts), grid)} |")
    return rows


def extreme_frequency(points: Sequence[pd.Point]) -> float:
    """Where the extreme of a case starts: its lowest flipped frequency, or
    the peak of its (non-flipped) runs."""
    flips = flipped(points)
    return min(flips) if flips else peak(points).f


def amplitude_trend_text(d: Data) -> str:
    """Whether the frequency of the extreme falls as x0 grows (table below)."""
    freqs = [extreme_frequency(d.low(c)) for c in pc.AMPLITUDE_CASES]
    falls = all(a >= b for a, b in zip(freqs, freqs[1:]))
    listed = ", ".join(f"{c.values['x0']:g} m: {hz(f)}" for c, f in zip(pc.AMPLITUDE_CASES, freqs, strict=True))
    if falls:
        return f"Softening: the larger the swing, the lower the frequency where the extreme starts ({listed})."
    return f"The frequency where the extreme starts does not fall steadily with x0 ({listed})."


def c_amplitude_006(d: Data) -> Claim:
    """Criterion: the extreme of x0 = 0.06 m (its flipped runs, else its
    peak) starts within 0.15 Hz of 3.7 Hz."""
    pts = d.low(pc.AMPLITUDE_CASES[3])
    flips = flipped(pts)
    ps = peak([q for q in pts if not q.flipped])
    lowest = min(flips) if flips else ps.f
    where = f"|φ| > 90° at {ranges(flips, [p.f for p in pts])}" if flips else f"peak {deg(ps.amplitude)} at {hz(ps.f)}"
    return Claim(
        "11",
        "growing amplitude: the frequency of the extreme falls (x0 = 0.06 m: down to 3.7 Hz) and the extreme grows",
        f"x0 = 0.06 m: {where}; largest non-flipped {deg(ps.amplitude)} at {hz(ps.f)}",
        YES if abs(lowest - 3.7) <= 0.15 else PARTLY if lowest < 4.5 else NO,
        amplitude_trend_text(d),
        "fig06_amplitude.png",
    )


def c_amplitude_0055(d: Data) -> Claim:
    """Criterion: x0 = 0.04 m never flips, and x0 = 0.055 m flips on the
    0.01 Hz grid exactly within 3.76-3.78 Hz (yes), or somewhere (partly)."""
    c = pc.AMPLITUDE_CASES[2]
    pts = d.window("x0_055", c)
    grid = [p.f for p in pts]
    flips = flipped(pts)
    below = flipped(d.full(pc.AMPLITUDE_CASES[1]))
    inside = flips and all(3.76 - 1e-9 <= f <= 3.78 + 1e-9 for f in flips)
    verdict = YES if inside and not below else PARTLY if flips else NO
    return Claim(
        "12",
        "x0 = 0.055 m: first amplitude with |φ| > 90°, at 3.76–3.78 Hz",
        f"{grid_text(PROFILE.windows['x0_055'])}: |φ| > 90° at {ranges(flips, grid)}; x0 = 0.04 m flips at "
        f"{ranges(below, sweep.parse_freqs((*PROFILE.low, *PROFILE.high)))}",
        verdict,
        sensitivity_verdict(d, "x0_055"),
        "window_x0_055.png",
    )


def c_amplitude_02_low(d: Data) -> Claim:
    """Criterion: the flipped runs of x0 = 0.2 m are the grid points of
    2.4-5 Hz (yes), or cover 80 % of them (partly)."""
    pts = d.low(pc.AMPLITUDE_CASES[-1])
    grid = [p.f for p in pts]
    flips = set(flipped(pts))
    want = {f for f in grid if 2.4 - 1e-9 <= f <= 5.0 + 1e-9}
    inside = len(flips & want)
    verdict = YES if flips == want else PARTLY if inside >= 0.8 * len(want) else NO
    return Claim(
        "13",
        "x0 = 0.2 m: |φ| > 90° at 2.4–5 Hz; the flipping range widens with the amplitude",
        f"|φ| > 90° at {ranges(sorted(flips), grid)} ({inside} of {len(want)} grid points of 2.4–5 Hz, {len(flips - want)} outside)",
        verdict,
        "",
        "fig06_amplitude.png",
    )


def extreme_40_verdict(pts: Sequence[pd.Point]) -> str:
    """Claim 14's rule on a grid: yes when its largest |φ| (any of them, if equal) lies within
    2 Hz of 40 Hz, partly when a local maximum does."""
    top = peak(pts).amplitude
    largest = [p for p in pts if p.amplitude == top]
    near = [p for p in local_maxima(pts) if abs(p.f - 40.0) <= 2.0]
    return YES if any(abs(p.f - 40.0) <= 2.0 for p in largest) else PARTLY if near else NO


def c_amplitude_40(d: Data) -> Claim:
    """Criterion: the largest |φ| of 30-50 Hz (1 Hz grid) within 2 Hz of
    40 Hz (yes); a local maximum there (partly)."""
    pts = d.window("x0_02_40Hz", pc.AMPLITUDE_CASES[0])
    maxima = local_maxima(pts)
    top = peak(pts)
    high = local_maxima(d.full(pc.AMPLITUDE_CASES[0]), 10.0)
    return Claim(
        "14",
        "x0 = 0.02 m: a local extreme at 40 Hz",
        f"{grid_text(PROFILE.windows['x0_02_40Hz'])}: largest |φ| {deg(top.amplitude)} at {hz(top.f)}, local maxima at "
        + (", ".join(f"{hz(p.f)} ({deg(p.amplitude)})" for p in maxima) or "none")
        + f"; local maxima above 10 Hz on the {grid_text(PROFILE.high)} grid: "
        + (", ".join(f"{hz(p.f)} ({deg(p.amplitude)})" for p in high) or "none"),
        extreme_40_verdict(pts),
        (
            (
                "On the coarse grid there is a local maximum at 40 Hz, as in the paper; on "
                if any(p.f == 40.0 for p in high)
                else "On "
            )
            + f"the 1 Hz grid the largest value of 30–50 Hz is at {hz(top.f)}. "
            if extreme_40_verdict(pts) != YES
            else ""
        )
        + extreme_40_sensitivity_text(d, extreme_40_verdict(pts)),
        "window_x0_02_40Hz.png",
    )


def c_amplitude_115(d: Data) -> Claim:
    """Criterion: x0 = 0.2 m flips on the 0.5 Hz grid exactly within
    111-118 Hz (yes), somewhere in the window (partly)."""
    pts = d.window("x0_2_115Hz", pc.AMPLITUDE_CASES[-1])
    grid = [p.f for p in pts]
    flips = flipped(pts)
    p = peak(pts)
    inside = flips and all(111 - 1e-9 <= f <= 118 + 1e-9 for f in flips)
    return Claim(
        "15",
        "x0 = 0.2 m: |φ| > 90° at 111–118 Hz",
        f"{grid_text(PROFILE.windows['x0_2_115Hz'])}: |φ| > 90° at {ranges(flips, grid)}; largest |φ| {deg(p.amplitude)} at {hz(p.f)}",
        YES if inside else PARTLY if flips else NO,
        sensitivity_verdict(d, "x0_2_115Hz"),
        "window_x0_2_115Hz.png",
    )


def mass_points(d: Data) -> dict[str, list[pd.Point]]:
    return {c.label: d.full(c) for c in pc.MASS_CASES}


def c_mass_carbon(d: Data) -> Claim:
    """Criterion: carbon and massless within 5 % of each other at every
    point of 0.1-10 Hz (yes), at 5 Hz within 1 % (partly)."""
    carbon, massless = d.low(pc.MASS_CASES[1]), d.low(pc.MASS_CASES[0])
    rel = [(abs(a.amplitude - b.amplitude) / b.amplitude, a.f) for a, b in zip(carbon, massless, strict=True)]
    worst = max(rel)
    median = sorted(r for r, _ in rel)[len(rel) // 2]
    five = abs(at(carbon, 5.0).amplitude / at(massless, 5.0).amplitude - 1)
    verdict = YES if worst[0] < 0.05 else PARTLY if five < 0.01 else NO
    return Claim(
        "16",
        "carbon fibres give (almost) the massless results",
        f"|φ|max differs by {100 * five:.2f} % at 5 Hz, median {100 * median:.2f} % over 0.1–10 Hz, "
        f"at most {100 * worst[0]:.0f} % (at {hz(worst[1])})",
        verdict,
        (
            f"The largest difference is at {hz(worst[1])} (massless peak: {hz(peak(massless).f)}), at the edge of "
            "the softening jump, where a small change of the system moves "
            "the frequency at which a run from rest lands on the large-amplitude branch."
            if verdict != YES and abs(worst[1] - peak(massless).f) <= 0.3
            else ""
        ),
        "fig09_mass.png",
    )


def c_mass_global(d: Data) -> Claim:
    """Criterion: the global peak of each case but the heaviest within
    0.15 Hz of 5 Hz (yes); at 5 Hz on a 1 Hz subgrid (partly)."""
    pts = mass_points(d)
    texts, fine_ok, coarse_ok, off = [], True, True, []
    for c in pc.MASS_CASES[:-1]:
        p, q = peak(pts[c.label]), peak(on_grid(pts[c.label], 1.0))
        fine_ok &= abs(p.f - 5.0) <= 0.15
        coarse_ok &= abs(q.f - 5.0) < 1e-9
        if abs(p.f - 5.0) > 0.15:
            off.append((c.label, p.f, q.f))
        texts.append(f"{c.label}: {hz(p.f)} ({hz(q.f)} on the 1 Hz subgrid)")
    h = pts[pc.MASS_CASES[-1].label]
    texts.append(f"{pc.MASS_CASES[-1].label}: {hz(peak(h).f)}")
    return Claim(
        "17",
        "the global extreme is at 5 Hz for every fibre mass (for the heaviest only a local one)",
        "global peak of |φ| over 0.1–200 Hz: " + "; ".join(texts),
        YES if fine_ok else PARTLY if coarse_ok else NO,
        (
            "Not within 0.15 Hz of 5 Hz on the 0.1 Hz grid: "
            + "; ".join(
                f"{k} ({hz(f)}; on the 1 Hz subgrid {hz(g)}{'' if abs(g - 5.0) < 1e-9 else ', not 5 Hz either'})"
                for k, f, g in off
            )
            + "."
            if off
            else ""
        ),
        "fig10_mass_full.png",
    )


def c_mass_order(d: Data) -> Claim:
    """Criterion: |φ|max at 5 Hz strictly falls with the fibre mass."""
    vals = [(c.label, at(d.low(c), 5.0).amplitude) for c in pc.MASS_CASES]
    falls = all(a[1] > b[1] for a, b in zip(vals, vals[1:]))
    return Claim(
        "18",
        "the lighter the fibres, the higher the extremes at 5 Hz",
        (
            "|φ|max at 5 Hz (10 s): " + " > ".join(f"{v:.3f}° ({k.split(',')[0].split(' (')[0]})" for k, v in vals)
            if falls
            else "|φ|max at 5 Hz: " + ", ".join(f"{k}: {v:.3f}°" for k, v in vals)
        ),
        YES if falls else NO,
        "",
        "fig11_mass_time.png",
    )


def median(xs: Iterable[float]) -> float:
    xs = sorted(xs)
    return xs[len(xs) // 2]


def c_mass_heavier(d: Data) -> Claim:
    """Criterion: for the 177.83 g fibres the median |φ| above 170 Hz is
    more than twice the median over 100-170 Hz, and every point above 170 Hz
    exceeds that median (yes); the medians alone (partly); else no."""
    pts = mass_points(d)[pc.MASS_CASES[3].label]
    mid = median(p.amplitude for p in pts if 100.0 <= p.f <= 170.0)
    top = median(p.amplitude for p in pts if p.f > 170.0)
    shown = [p for p in pts if p.f >= 150.0]
    low_top = [p for p in pts if p.f > 170.0 and p.amplitude <= mid]
    grows = top > 2 * mid
    return Claim(
        "19",
        "heavier fibres (177.83 g): φ grows above 170 Hz",
        f"median |φ|max {deg(mid)} over 100–170 Hz, {deg(top)} above 170 Hz; at "
        + ", ".join(f"{hz(p.f)}: {deg(p.amplitude, 1)}" for p in shown),
        YES if grows and not low_top else PARTLY if grows else NO,
        (
            "Above 170 Hz "
            + ", ".join(f"{hz(p.f)} ({deg(p.amplitude, 1)})" for p in low_top)
            + f" lie at or below the median over 100–170 Hz ({deg(mid)}): φ does not grow at every frequency there."
            if low_top
            else ""
        ),
        "fig10_mass_full.png",
    )


def c_mass_heaviest(d: Data) -> Claim:
    """Criterion: the largest |φ| of 30-50 Hz (1 Hz grid) within 2 Hz of
    40 Hz, and the median |φ| over 10-130 Hz more than twice that over
    135-200 Hz."""
    c = pc.MASS_CASES[4]
    pts = [p for p in mass_points(d)[c.label] if p.f >= 10.0]
    win = d.window("heaviest_40Hz", c)
    top = peak(win)
    below = median(p.amplitude for p in pts if p.f <= 130.0)
    above = median(p.amplitude for p in pts if p.f > 130.0)
    ok = [abs(top.f - 40.0) <= 2.0, below > 2 * above]
    return Claim(
        "20",
        "heaviest fibres (1269 g): a considerable local extreme at 40 Hz and high values up to 130 Hz",
        f"{grid_text(PROFILE.windows['heaviest_40Hz'])}: largest |φ| {deg(top.amplitude)} at {hz(top.f)}; local maxima "
        "above 10 Hz on the 5 Hz grid: "
        + ", ".join(f"{hz(p.f)} ({deg(p.amplitude)})" for p in local_maxima(pts))
        + f"; median |φ|max {deg(below)} over 10–130 Hz, {deg(above)} over 135–200 Hz",
        YES if all(ok) else PARTLY if any(ok) else NO,
        " ".join(
            ([] if ok[0] else [f"The local extreme is at {hz(top.f)}, {top.f - 40.0:+g} Hz from the paper's 40 Hz."])
            + ([] if ok[1] else ["The values up to 130 Hz are not higher than above it."])
        ),
        "window_heaviest_40Hz.png",
    )


def phase_rows(d: Data) -> tuple[list[str], list[pd.Point]]:
    rows, peaks = [], []
    for c in pc.PHASE_CASES:
        pts = [p for p in d.window("phase_10Hz", c) if 9.0 <= p.f <= 11.0]
        p = peak(pts)
        peaks.append(p)
        rows.append(f"| {c.label} | {hz(p.f)} | {deg(p.amplitude)} | {deg(at(d.low(c), 5.0).amplitude)} |")
    return rows, peaks


#: The phase window's grid step: "at 10 Hz" is a peak within one step of 10 Hz.
PHASE_AT_10HZ = 0.25


def c_phase(d: Data) -> Claim:
    """Criterion: the largest |φ| in 9-11 Hz grows strictly with ψ and lies
    within PHASE_AT_10HZ of 10 Hz for every ψ (yes); grows but elsewhere in
    9-11 Hz (partly); else no."""
    _, peaks = phase_rows(d)
    grows = all(a.amplitude < b.amplitude for a, b in zip(peaks, peaks[1:]))
    away = [(label, p.f) for label, p in zip(pc.PHASE_LABELS, peaks, strict=True) if abs(p.f - 10.0) > PHASE_AT_10HZ + 1e-9]
    return Claim(
        "21",
        "phase shift: the local extreme at 10 Hz grows with ψ",
        "largest |φ| in 9–11 Hz for ψ = 0, π/4, π/2, 3π/4, π: "
        + ", ".join(f"{deg(p.amplitude)} ({hz(p.f)})" for p in peaks),
        YES if grows and not away else PARTLY if grows else NO,
        (
            ("The largest value grows with ψ, but " if grows else "")
            + "for ψ = "
            + ", ".join(f"{label} at {hz(f)}" for label, f in away)
            + f" it is more than {PHASE_AT_10HZ:g} Hz (one grid step) from 10 Hz."
            if away
            else ""
        )
        + ("" if grows else " The largest value does not grow strictly with ψ."),
        "fig12_phase.png",
    )


def c_no_instability(d: Data) -> Claim:
    """Criterion: no run of the mass and phase families flips."""
    flips = [(c.label, f) for c in (*pc.MASS_CASES, *pc.PHASE_CASES) for f in flipped(d.full(c))]
    return Claim(
        "22",
        "fibre mass and phase shift do not make the system unstable",
        f"{sum(len(d.full(c)) for c in (*pc.MASS_CASES, *pc.PHASE_CASES))} runs of the mass and phase families over "
        f"0.1–200 Hz: {len(flips)} with |φ| > 90°"
        + (": " + ", ".join(f"{k} at {hz(f)}" for k, f in flips) if flips else ""),
        YES if not flips else NO,
        "",
        "fig12_phase_full.png",
    )


CLAIMS: tuple[Callable[[Data], Claim], ...] = (
    c_natural_frequency,
    c_quasi_static,
    c_resonance,
    c_preload_165,
    c_preload_trend,
    c_preload_661,
    c_preload_1033,
    c_preload_1099,
    c_amplitude_006,
    c_amplitude_0055,
    c_amplitude_02_low,
    c_amplitude_40,
    c_amplitude_115,
    c_mass_carbon,
    c_mass_global,
    c_mass_order,
    c_mass_heavier,
    c_mass_heaviest,
    c_phase,
    c_no_instability,
)


# ---------------------------------------------------------------------------
# sensitivity of the narrow windows and the independent models


def sensitivity_table(d: Data, key: str) -> list[str]:
    """max |φ| per frequency (rows) and (solver, tolerance) (columns);
    bold where |φ| > 90°."""
    w = pc.WINDOW[key]
    freqs = sweep.parse_freqs(PROFILE.sensitivity[key])
    cols = [
        (s, t, d.points(w.cases[0].with_(solver=s), PROFILE.sensitivity[key], t)) for s, t in pc.SENSITIVITY_SETTINGS
    ]
    head = "| f [Hz] | " + " | ".join(f"{pf.SOLVER_NAMES[s]} {t:g}" for s, t, _ in cols) + " |"
    lines = [head, "|---" * (len(cols) + 1) + "|"]
    for i, f in enumerate(freqs):
        cells = []
        for _, _, pts in cols:
            p = pts[i]
            cells.append(f"**{p.amplitude:.1f}**" if p.flipped else f"{p.amplitude:.1f}")
        lines.append(f"| {f:g} | " + " | ".join(cells) + " |")
    summary = []
    for s, t, pts in cols:
        summary.append(f"{pf.SOLVER_NAMES[s]} at {t:g}: {ranges(flipped(pts), freqs)}")
    lines.append("")
    lines.append("Flipped (|φ| > 90°): " + "; ".join(summary) + ".")
    return lines


def sensitivity_verdict(d: Data, key: str) -> str:
    """Which frequencies of a window flip with every (solver, tolerance) (a
    property of the model) and which only with some (decided by the
    numerics)."""
    w = pc.WINDOW[key]
    spec = PROFILE.sensitivity[key]
    grid = sweep.parse_freqs(spec)
    sets = {st: set(flipped(d.points(w.cases[0].with_(solver=st[0]), spec, st[1]))) for st in pc.SENSITIVITY_SETTINGS}
    robust = set.intersection(*sets.values())
    marginal = set.union(*sets.values()) - robust
    if not robust and not marginal:
        return (
            f"No run of the sensitivity grid ({grid_text(spec)}) flips with either solver at any tolerance. "
            + spread_text(d, key)
        )
    parts = [spread_text(d, key)]
    if robust:
        parts.append(
            f"{ranges(sorted(robust), grid)} flips with both solvers at every tolerance: a property of the model."
        )
    for f in sorted(marginal):
        which = ", ".join(f"{pf.SOLVER_NAMES[s]} {t:g}" for (s, t), fl in sets.items() if f in fl)
        parts.append(f"{hz(f)} flips only with {which}: a marginal case that the numerics decide.")
    return " ".join(parts)


def tolerance_text(t: float) -> str:
    """A tolerance as the report writes it: 1e-8, not 1e-08."""
    return f"{t:.0e}".replace("e-0", "e-")


def extreme_40_sensitivity_text(d: Data, verdict: str) -> str:
    """Claim 14 on its sensitivity grid (the claim's window): where each (solver, tolerance) puts
    the largest |φ|, and the claim's criterion on the runs at the tightest tolerance, beside the
    claim's ``verdict`` at the paper's settings."""
    w = pc.WINDOW["x0_02_40Hz"]
    spec = PROFILE.sensitivity["x0_02_40Hz"]
    runs = {st: d.points(w.cases[0].with_(solver=st[0]), spec, st[1]) for st in pc.SENSITIVITY_SETTINGS}
    tightest = min(t for _, t in pc.SENSITIVITY_SETTINGS)
    tight = {s: pts for (s, t), pts in runs.items() if t == tightest}
    verdicts = {s: extreme_40_verdict(pts) for s, pts in tight.items()}
    peaks = {peak(pts).f for pts in tight.values()}
    where = (
        f"the {tolerance_text(tightest)} runs agree on {hz(next(iter(peaks)))}"
        if len(peaks) == 1
        else f"the {tolerance_text(tightest)} runs disagree on where it lies"
    )
    criterion = (
        next(iter(verdicts.values()))
        if len(set(verdicts.values())) == 1
        else ", ".join(f"{v} ({pf.SOLVER_NAMES[s]})" for s, v in verdicts.items())
    )
    return (
        f"On the sensitivity grid ({grid_text(spec)}) the largest |φ| is at "
        + ", ".join(
            f"{hz(peak(pts).f)} ({deg(peak(pts).amplitude)}, {pf.SOLVER_NAMES[s]} {tolerance_text(t)})"
            for (s, t), pts in runs.items()
        )
        + f": {where}, and on them this claim's criterion gives {criterion} (at the paper's settings: "
        f"{verdict})."
    )


def spread_text(d: Data, key: str) -> str:
    """Where the max abs(φ) of the settings (none flipped) differ by more
    than 10 %, and whether the two 1e-8 runs agree there."""
    w = pc.WINDOW[key]
    spec = PROFILE.sensitivity[key]
    tight = [i for i, (_, t) in enumerate(pc.SENSITIVITY_SETTINGS) if t == min(t for _, t in pc.SENSITIVITY_SETTINGS)]
    cols = [d.points(w.cases[0].with_(solver=s), spec, t) for s, t in pc.SENSITIVITY_SETTINGS]
    wide = []
    for pts in zip(*cols, strict=True):
        if any(p.flipped for p in pts):
            continue
        amps = [p.amplitude for p in pts]
        if max(amps) > 1.1 * min(amps):
            a, b = (amps[i] for i in tight)
            agree = "agree" if max(a, b) <= 1.1 * min(a, b) else "differ"
            wide.append(f"{hz(pts[0].f)} ({min(amps):.1f}–{max(amps):.1f}°, the two 1e-8 runs {agree})")
    if not wide:
        return "Where no run flips, the settings agree within 10 %."
    differ = any(w.endswith("differ)") for w in wide)
    return (
        "The settings differ by more than 10 % at "
        + ", ".join(wide)
        + ": there the extreme is decided by the numerics (not converged at the looser tolerances"
        + (", nor at 1e-8 where the two 1e-8 runs differ)." if differ else ").")
    )


def automatic_solver_text(d: Data) -> str:
    """Which method the automatic solver (0) was in the windows: the one
    whose 1e-4 runs equal its own bit for bit, if any."""
    same = {1: True, 2: True}
    for key in PROFILE.sensitivity:
        c = pc.WINDOW[key].cases[0]
        auto = {p.f: p for p in d.window(key, c)}
        for solver in same:
            for p in d.points(c.with_(solver=solver), PROFILE.sensitivity[key]):
                if p.f in auto and (auto[p.f].phi_min, auto[p.f].phi_max) != (p.phi_min, p.phi_max):
                    same[solver] = False
    chosen = [pf.SOLVER_NAMES[k] for k, v in same.items() if v]
    if not chosen:
        return ""
    return (
        f"The automatic solver's runs of the fine grids (tolerance 1e-4) equal the {chosen[0]} column at "
        "1e-4 bit for bit wherever both were run: in these windows it chose that method."
    )


def history_table(d: Data) -> list[str]:
    """Extremes of each stored time history (sampled every PROFILE.history_step)."""
    lines = ["| figure | panel | min φ | max φ | flipped |", "|---|---|---|---|---|"]
    for h in pc.HISTORIES:
        _, phis = pd.read_history(d.dir, h)
        for (label, c, _), phi in zip(h.panels, phis, strict=True):
            lo, hi = min(phi), max(phi)
            flip = "yes" if max(-lo, hi) > sweep.FLIP_DEG else "no"
            lines.append(f"| {h.title.split(':')[0]} | {pf.panel_title(label, c)} | {deg(lo)} | {deg(hi)} | {flip} |")
    return lines


def independent_models_table(d: Data) -> list[str]:
    lines = [
        "| case | f | run | reference | max abs(φ) | max abs(Δφ), FMU at 1e-4 | at 1e-8 |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in d.m["independent_models"]:
        lines.append(
            f"| {r['case']} | {hz(r['f'])} | {r['stop_time']:g} s | {r['reference']} | {r['max_abs_phi_deg']:.3f}° | "
            f"{r['max_dphi_deg_tol0.0001']:.2e}° | {r['max_dphi_deg_tol1e-08']:.2e}° |"
        )
    return lines


# ---------------------------------------------------------------------------
# the document


def cell(text: str) -> str:
    """Text for a Markdown table cell (a '|' would end the cell)."""
    return text.replace("|", "\\|")


def figure_link(name: str) -> str:
    return f"[{name}](figures/{name})" if name else ""


def render(d: Data) -> str:
    claims = [fn(d) for fn in CLAIMS]
    counts = {v: sum(c.verdict == v for c in claims) for v in (YES, PARTLY, NO, NOT_REPRESENTABLE)}
    out: list[str] = []
    w = out.append
    w("# Verification: the paper's section 4 against the FibrePendulum FMU")
    w("")
    w(
        "Generated by `examples/verification_report.py` from the data in [`data/`](data/) (do not edit by hand: "
        "`python examples/verification_report.py --check` fails when this file and the data disagree). "
        "Figures: `examples/paper_figures.py`, in [`figures/`](figures/)."
    )
    w("")
    w(
        "**Runs.** The packaged FMU through fmpy on a dask LocalCluster (`examples/sweep.py`'s machinery), "
        f"0–{PROFILE.stop_time:g} s from rest, communication step {pc.STEP:g} s, tolerance {pc.TOLERANCE:g} (the "
        "paper's), automatic solver, 10 point masses per fibre of steel wire unless said otherwise; the extremes of "
        "φ are taken over every communication point; |φ| > 90° counts as flipped. Preloads are `F_pre_paper` (the "
        f"segment convention: static tension {int(pc.CASE_DEFAULTS['n_masses']) + 1} × the quoted value, "
        "[model.md](../model.md#preload-two-conventions)). Grids: "
        f"0.1–10 Hz: {grid_text(PROFILE.low)}; above 10 Hz: {grid_text(PROFILE.high)} "
        f"(mass family: {grid_text(PROFILE.mass_high)}); windows: "
        + "; ".join(f"{k} {grid_text(v)}" for k, v in PROFILE.windows.items())
        + ". Sensitivity grids (DOPRI5 and Rodas4 at 1e-4, 1e-6 and 1e-8): "
        + "; ".join(f"{k} {grid_text(v)}" for k, v in PROFILE.sensitivity.items())
        + "."
    )
    w("")
    w(provenance_text(d))
    w("")
    w(
        f"**Result:** {len(claims)} statements: {counts[YES]} reproduce (yes), {counts[PARTLY]} partly, {counts[NO]} "
        f"not (no), {counts[NOT_REPRESENTABLE]} not representable in the FMU."
    )
    w("")
    w("## Claims")
    w("")
    w("Numbered in the order of the paper (3: section 3; 4–22: section 4).")
    w("")
    w("| # | paper | FMU | reproduces |")
    w("|---|---|---|---|")
    for c in claims:
        w(f"| {c.number} | {cell(c.paper)} | {cell(c.fmu)} | **{c.verdict}** |")
    w("")
    w("### Why not, where not")
    w("")
    for c in claims:
        if c.why or c.figure:
            fig = f" ({figure_link(c.figure)})" if c.figure else ""
            w(f"- **{c.number}** ({c.verdict}){fig}" + (f": {c.why}" if c.why else ""))
    w("")
    w("## Tables")
    w("")
    w("### Resonance: the grid decides where the peak appears")
    w("")
    w("| case | grid | peak at | max abs(φ) |")
    w("|---|---|---|---|")
    out.extend(resonance_table(d)[0])
    w("")
    w("### Preload family (0.1–10 Hz)")
    w("")
    w("| F_pre_paper | static tension | f_natural | peak of the non-flipped runs | abs(φ) > 90° at |")
    w("|---|---|---|---|---|")
    out.extend(preload_table(d)[0])
    w("")
    w("### Amplitude family (0.1–10 Hz)")
    w("")
    w("| x0 | peak of the non-flipped runs | abs(φ) > 90° at |")
    w("|---|---|---|")
    out.extend(amplitude_table(d))
    w("")
    w("### Phase family")
    w("")
    w("| ψ | largest abs(φ) in 9–11 Hz at | value | abs(φ) at 5 Hz |")
    w("|---|---|---|---|")
    out.extend(phase_rows(d)[0])
    w("")
    w(f"### Time histories ({', '.join(figure_link(h.key + '.png') for h in pc.HISTORIES)})")
    w("")
    w(f"The paper's Figs. 5, 8 and 11 at its frequencies; φ sampled every {PROFILE.history_step * 1e3:g} ms.")
    w("")
    out.extend(history_table(d))
    w("")
    w("## Narrow windows: model or numerics?")
    w("")
    w(
        "max abs(φ) [deg] over the run; **bold**: flipped. Columns: solver (`solver` = 1 DOPRI5, 2 Rodas4) and "
        "tolerance (relative = absolute). " + automatic_solver_text(d)
    )
    for key in PROFILE.sensitivity:
        w("")
        w(f"### {pc.WINDOW[key].claim} ({figure_link('window_' + key + '.png')})")
        w("")
        out.extend(sensitivity_table(d, key))
        w("")
        w(sensitivity_verdict(d, key))
    w("")
    w("## Against the independent scipy implementations")
    w("")
    w(
        "`tests/python/reference_model.py` (massless, DOP853 at 1e-10 with the slack/taut switches as events) and "
        "`tests/python/reference_point_mass.py` (point masses, DOP853 at 1e-10), written from the specification, "
        "sharing no code with the FMU; φ compared at every 1 ms point. The point-mass runs are short: the fibres' "
        "transverse modes are undamped and late times are not converged in any method ([solver.md](../solver.md#why-these-methods-the-prototype-study))."
    )
    w("")
    out.extend(independent_models_table(d))
    same = [r["case"] for r in d.m["independent_models"] if r["max_dphi_deg_tol0.0001"] == r["max_dphi_deg_tol1e-08"]]
    if same:
        w("")
        w(
            f"Identical at both tolerances ({'; '.join(same)}): the FMU takes the same steps, bounded by the 1 ms "
            "communication points rather than by the tolerance."
        )
    w("")
    w("## Figures")
    w("")
    for fam in pc.FAMILIES:
        w(f"- {fam.title}: {figure_link(fam.key + '.png')}")
    for h in pc.HISTORIES:
        w(f"- {h.title}: {figure_link(h.key + '.png')}")
    for win in pc.WINDOWS:
        w(f"- window of '{win.claim}': {figure_link('window_' + win.key + '.png')}")
    w("")
    return "\n".join(out)


# ---------------------------------------------------------------------------
# provenance: which FMU made the data, and the spot re-run with the current one


class RecordingData(Data):
    """Data that remembers the points each claim reads."""

    def __init__(self, data_dir: Path):
        super().__init__(data_dir)
        self.log: list[tuple[pc.Case, list[pd.Point], float]] = []

    def read(self, case: pc.Case, pts: list[pd.Point], tolerance: float) -> None:
        self.log.append((case, pts, tolerance))


def claim_points(d: RecordingData) -> dict[str, list[tuple[pc.Case, pd.Point]]]:
    """Per claim: of the points it reads at the paper's tolerance and no
    earlier claim picked, the non-flipped one of largest |φ| and the flipped
    one of lowest frequency (if any), so that every claim has points of its
    own.  Claims that read no sweep point (measurements only) map to []."""
    out, taken = {}, set()
    for fn in CLAIMS:
        d.log = []
        number = fn(d).number
        read = [(c, p) for c, pts, tol in d.log if tol == pc.TOLERANCE for p in pts]
        fresh = [cp for cp in read if _spot_key(*cp) not in taken]
        steady = [cp for cp in fresh if not cp[1].flipped]
        flips = [cp for cp in fresh if cp[1].flipped]
        picks = []
        if steady:
            picks.append(max(steady, key=lambda cp: cp[1].amplitude))
        if flips:
            picks.append(min(flips, key=lambda cp: cp[1].f))
        taken.update(_spot_key(*cp) for cp in picks)
        out[number] = picks
    return out


def _spot_key(case: pc.Case, p: pd.Point) -> tuple:
    return tuple(sorted(case.values.items())), p.f


def marginal_points(d: Data, key: str) -> dict[float, float]:
    """Frequencies of a sensitivity window where the settings disagree on
    the flip or their max |φ| differ by more than 10 %, with the spread
    [deg] of the non-flipped settings' max |φ| there (inf if fewer than two)."""
    w = pc.WINDOW[key]
    spec = PROFILE.sensitivity[key]
    cols = [d.points(w.cases[0].with_(solver=s), spec, t) for s, t in pc.SENSITIVITY_SETTINGS]
    out = {}
    for pts in zip(*cols, strict=True):
        flips = {p.flipped for p in pts}
        amps = [p.amplitude for p in pts if not p.flipped]
        if len(flips) > 1 or (amps and max(amps) > 1.1 * min(amps)):
            out[pts[0].f] = max(amps) - min(amps) if len(amps) > 1 else math.inf
    return out


def spots(d: RecordingData) -> list[ps.Spot]:
    """Every marginal-window point (at the window's fine-grid setting, the
    automatic solver at 1e-4, which the claims' flip ranges are read from)
    and the points of every claim (claim_points)."""
    out = []
    for key in PROFILE.sensitivity:
        c = pc.WINDOW[key].cases[0]
        fine = {p.f: p for p in d.window(key, c)}
        for f, spread in marginal_points(d, key).items():
            if f in fine:
                out.append(ps.Spot(f"marginal {key}", c, fine[f], pc.TOLERANCE, spread))
    for number, picks in claim_points(d).items():
        for c, p in picks:
            out.append(ps.Spot(f"claim {number}", c, p, pc.TOLERANCE))
    return ps.unique(out)


def _fmu_words(fmu: dict, where: str = "") -> str:
    """'the FMU with library SHA-256 `…` (built at commit …; results fingerprint `…`)'."""
    commit = fmu.get("git_commit")
    res = fmu.get("results_sha256")
    words = f"results fingerprint `{res[:16]}…`" if res else "no results fingerprint: the record predates them"
    built = f"recorded at commit {commit[:10]}; " if commit else ""
    return f"the FMU with library SHA-256 `{fmu['binary_sha256'][:16]}…` ({built}{words}{where})"


def provenance_text(d: Data) -> str:
    """Which FMU made the data and what the stored spot re-run (``--spot``)
    with the FMU it names found."""
    identity = fmu_identity.load(d.dir)
    if identity is None:
        made = (
            "**Made by:** an FMU that the data do not identify (they predate `data/"
            f"{fmu_identity.IDENTITY_JSON}`)."
        )
    else:
        made = f"**Made by:** {_fmu_words(identity, f'; `data/{fmu_identity.IDENTITY_JSON}`')}."
    made += (
        " The data are stale when the current FMU's results differ: `--check` compares its results fingerprint "
        "(outputs and calculated parameters of a few short runs, `examples/fingerprint.py --results`) with the "
        "data's and with that of the stored spot re-run; only where both differ it re-runs every marginal-window "
        "point and points of every claim with the current FMU (`examples/paper_spot.py`) and fails unless they "
        "reproduce the data within the numerics' sensitivity. A change of sources that keeps every result (a "
        "test, a message, a refactoring) needs no re-run."
    )
    spot = ps.load_result(d.dir)
    if spot is None:
        return made
    bad = [o for o in spot["outcomes"] if not o["ok"]]
    text = (
        f" Spot re-run (`--spot`) with {_fmu_words(spot['fmu'])}: "
        f"{len(spot['outcomes']) - len(bad)} of {len(spot['outcomes'])} points and measurements reproduce"
    )
    if not bad:
        return made + text + "."
    return made + text + "; these do not: " + "; ".join(o["line"].removeprefix("FAIL ") for o in bad) + "."


def data_sha256(data_dir: Path) -> str:
    """SHA-256 of the data files (the identity and the spot result left out)."""
    h = hashlib.sha256()
    for f in sorted(data_dir.glob("*")):
        if f.is_file() and f.name not in (fmu_identity.IDENTITY_JSON, ps.RESULT_JSON):
            h.update(f.name.encode() + b"\0" + f.read_bytes())
    return h.hexdigest()


def spot_rerun(data_dir: Path, fmu: Path, points: int | None = None) -> dict:
    """Run the spot re-run with ``fmu``; the result as stored by ``--spot``.
    ``points``: only the first ``points`` spot points and no measurements, a
    check of the re-run's machinery in seconds, not of the data."""
    outcomes: list = ps.rerun(spots(RecordingData(data_dir))[:points], fmu, PROFILE.stop_time)
    if points is None:
        outcomes += ps.rerun_measurements(pm.load(data_dir), fmu, pm)
    return {
        "fmu": fmu_identity.identity(fmu),
        "data_sha256": data_sha256(data_dir),
        "outcomes": [{"ok": o.ok, "line": o.line()} for o in outcomes],
    }


def check_provenance(data_dir: Path, fmu: Path, cache: Path, points: int | None = None) -> int:
    """0 if the data were made by an FMU with the results of ``fmu`` (equal
    results fingerprints), or if the spot re-run with ``fmu`` reproduces
    them; else 1.  The spot result is taken from ``data_dir`` (``--spot``)
    or ``cache`` when it was made on the same data by an FMU with the
    results of ``fmu``, else computed (and cached; ``points``: see
    ``spot_rerun``)."""
    if not fmu.is_file():
        print(
            f"{PROG}: {fmu} is missing: build it (cargo run --release -p fmu-build) so that --check can tell "
            "whether the data are the current FMU's",
            file=sys.stderr,
        )
        return 1
    recorded = fmu_identity.load(data_dir)
    current = fmu_identity.identity(fmu)
    diff = ["identity"] if recorded is None else fmu_identity.differences(recorded, current)
    if not diff:
        print(f"{PROG}: the data were made by an FMU with the results of {fmu} (results fingerprint "
              f"{current['results_sha256'][:16]}…, {fmu_identity.results(fmu)['seconds']} s)", file=sys.stderr)
        return 0
    print(f"{PROG}: the data were made by an FMU with other results (differ: {', '.join(diff)})", file=sys.stderr)
    data_hash = data_sha256(data_dir)
    result = None
    for where in (data_dir, cache.parent):
        stored = ps.load_result(where, cache.name if where == cache.parent else ps.RESULT_JSON)
        if stored and not fmu_identity.differences(stored["fmu"], current) and stored["data_sha256"] == data_hash:
            print(f"{PROG}: the spot re-run stored in {where} was made on these data by an FMU with the results of "
                  f"{fmu} (results fingerprint {current['results_sha256'][:16]}…)", file=sys.stderr)
            result = stored
            break
    if result is None:
        print(f"{PROG}: spot re-run with {fmu}", file=sys.stderr)
        result = spot_rerun(data_dir, fmu, points)
        ps.store_result(result, cache.parent, cache.name)
    for o in result["outcomes"]:
        print("  " + o["line"], file=sys.stderr)
    bad = [o for o in result["outcomes"] if not o["ok"]]
    if bad:
        print(
            f"{PROG}: {len(bad)} of {len(result['outcomes'])} spot points differ from the committed data beyond the "
            "numerics' sensitivity: regenerate the data (delete "
            f"{data_dir}/*, then python examples/verification_report.py)",
            file=sys.stderr,
        )
        return 1
    print(f"{PROG}: all {len(result['outcomes'])} spot points reproduce the committed data", file=sys.stderr)
    return 0


# ---------------------------------------------------------------------------
# main


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--check", action="store_true", help="regenerate from the committed data and compare, compute nothing"
    )
    p.add_argument("--fmu", type=Path, default=sweep.DEFAULT_FMU, help="the packaged FMU (default: %(default)s)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument(
        "--no-spot", action="store_true", help="with --check: compare the Markdown only, not the data's FMU"
    )
    p.add_argument(
        "--spot",
        action="store_true",
        help="re-run the spot points with --fmu, store the outcome in the data (shown in the report), compute nothing else",
    )
    args = p.parse_args(argv)
    data_dir, fig_dir = pf.default_dirs("full")
    if args.spot:
        result = spot_rerun(data_dir, args.fmu)
        ps.store_result(result, data_dir)
        REPORT.write_text(render(Data(data_dir)), encoding="utf-8")
        bad = sum(not o["ok"] for o in result["outcomes"])
        print(f"{PROG}: spot re-run: {bad} of {len(result['outcomes'])} differ; wrote {REPORT}", file=sys.stderr)
        return 0
    if args.check:
        text = render(Data(data_dir))
        old = REPORT.read_text(encoding="utf-8") if REPORT.exists() else ""
        if text != old:
            diff = difflib.unified_diff(old.splitlines(), text.splitlines(), str(REPORT), "regenerated", lineterm="")
            print("\n".join(list(diff)[:60]), file=sys.stderr)
            print(f"{PROG}: {REPORT} differs from the report generated from {data_dir}", file=sys.stderr)
            return 1
        print(f"{PROG}: {REPORT} is up to date", file=sys.stderr)
        return 0 if args.no_spot else check_provenance(data_dir, args.fmu, SPOT_CACHE)
    status = pf.main(
        [
            "--fmu",
            str(args.fmu),
            *(["--workers", str(args.workers)] if args.workers else []),
            *(["--no-progress"] if args.no_progress else []),
        ]
    )
    if status:
        return status
    try:
        pm.ensure(data_dir, args.fmu)
    except fmu_identity.IdentityError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    REPORT.write_text(render(Data(data_dir)), encoding="utf-8")
    print(f"{PROG}: wrote {REPORT}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
