"""The verification report's verdict rules on crafted data: for every claim,
data built to give each of its possible verdicts (yes, partly, no, not
representable) must give that verdict, so no rule is stuck at one outcome.

The crafted world (``World``) reproduces the paper exactly by default: every
claim is "yes" (claim 10: "not representable").  Each ``Break`` changes one
feature of it (a peak frequency, a flipping range, a measurement) the way
the claim's criterion (its docstring in examples/verification_report.py)
says gives another verdict.  The world's |phi| is a sum of Lorentz peaks;
what matters is only where its maxima and flips lie on the report's grids.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from test_paper_report import load

vr = load("verification_report")
pc = load("paper_cases")
pd = load("paper_data")
sweep = load("sweep")

FLIP = 200.0  # [deg] |phi| of a flipped run


def lorentz(f: float, f0: float, height: float, width: float = 0.3) -> float:
    return height / (1.0 + ((f - f0) / width) ** 2)


def within(f: float, span: tuple[float, float]) -> bool:
    return span[0] - 1e-9 <= f <= span[1] + 1e-9


def member(f: float, freqs) -> bool:
    return any(math.isclose(f, g, abs_tol=1e-9) for g in freqs)


class World:
    """max |phi| [deg] and the flip of every case at every frequency."""

    DEFAULTS = {
        "base_peak": 5.0,  # steel wire x0 = 0.02: peak (broad); claim 5
        "base_spike": None,  # a narrow extra peak (f, height)
        "peak165": 7.0,
        "peak661": 4.0,
        "peak1033": 3.0,
        "flips661": (3.83,),  # window points that flip
        "flips1033": (0.1, 2.6),
        "flips006": (3.7, 3.8),  # x0 = 0.06 m, a range
        "peak006": 3.9,
        "flips0055": (3.76, 3.77, 3.78),
        "flips02": (2.4, 5.0),
        "flips115": (112.0, 113.0),  # x0 = 0.2 m, 105-125 Hz window
        "bump40": ((40.0, 3.0),),  # x0 = 0.02 m: (f, height) of the local extremes near 40 Hz
        "carbon_factor": 0.995,
        "carbon_dip": None,  # (f, factor)
        "heights": {0.0: 21.0, 0.003846: 21.0, 0.017783: 20.5, 0.17783: 18.0, 1.269: 12.0},  # at 5 Hz, by m_v
        "heavier_peak": None,  # (f, spike height) of the heavier fibres' global peak
        "heavier_top": 15.0,  # heavier fibres above 170 Hz (100-170 Hz: 5)
        "heavier_dip": None,  # a frequency above 170 Hz where it is 0.1
        "heaviest_40": 40.0,
        "heaviest_plateau": 15.0,  # 10-130 Hz (above 130: 0.1)
        "phase_peak": 10.0,
        "phase_heights": (2.0, 4.0, 6.0, 8.0, 10.0),
        "phase_flip": None,  # a frequency where psi = pi/2 flips
    }

    def __init__(self, **breaks):
        unknown = set(breaks) - set(self.DEFAULTS)
        assert not unknown, unknown
        self.b = {**self.DEFAULTS, **breaks}

    def point(self, v: dict, f: float) -> tuple[float, bool]:
        b = self.b
        fp, x0, n, m_v, psi = v["F_pre_paper"], v["x0"], v["n_masses"], v["m_v"], v["psi"]
        if fp == 165.0:
            return lorentz(f, b["peak165"], 30.0), False
        if fp == 661.0:
            flip = member(f, b["flips661"])
            return (FLIP if flip else lorentz(f, b["peak661"], 80.0)), flip
        if fp == 1033.0:
            flip = within(f, b["flips1033"])
            return (FLIP if flip else lorentz(f, b["peak1033"], 85.0)), flip
        if x0 == 0.04:
            return lorentz(f, 4.5, 50.0), False
        if x0 == 0.055:
            flip = member(f, b["flips0055"])
            return (FLIP if flip else lorentz(f, 3.9, 70.0)), flip
        if x0 == 0.06:
            flip = b["flips006"] is not None and within(f, b["flips006"])
            return (FLIP if flip else lorentz(f, b["peak006"], 75.0)), flip
        if x0 == 0.1:
            return lorentz(f, 3.3, 80.0), False
        if x0 == 0.15:
            return lorentz(f, 2.8, 85.0), False
        if x0 == 0.2:
            flip = within(f, b["flips02"]) or (f > 100.0 and member(f, b["flips115"]))
            return (FLIP if flip else lorentz(f, 5.5, 60.0) + lorentz(f, 115.0, 30.0, 3.0)), flip
        # x0 = 0.02: the mass and phase families
        massless = n == 0
        key = 0.0 if massless else m_v
        amp = b["heights"][key] * (lorentz(f, b["base_peak"], 1.0, 0.5) if key in (0.017783, 0.0) else lorentz(f, 5.0, 1.0, 0.5))
        if b["base_spike"] and key in (0.017783, 0.0) and psi == 0.0:
            amp += lorentz(f, b["base_spike"][0], b["base_spike"][1], 0.05)
        if key == 0.003846:
            amp *= b["carbon_factor"]
            if b["carbon_dip"] and math.isclose(f, b["carbon_dip"][0]):
                amp *= b["carbon_dip"][1]
        if key == 0.017783 and psi == 0.0:
            amp += sum(lorentz(f, f0, h, 1.0) for f0, h in b["bump40"])
        if key == 0.17783:
            if b["heavier_peak"]:
                amp += lorentz(f, b["heavier_peak"][0], b["heavier_peak"][1], 0.05)
            if 100.0 <= f <= 170.0:
                amp += 5.0
            elif f > 170.0:
                amp += 0.1 if b["heavier_dip"] and math.isclose(f, b["heavier_dip"]) else b["heavier_top"]
        if key == 1.269:
            amp += lorentz(f, b["heaviest_40"], 20.0, 2.0)
            amp += b["heaviest_plateau"] if 10.0 <= f <= 130.0 else 0.1
        if key == 0.017783 and not massless:
            k = min(range(len(pc.PHASES)), key=lambda i: abs(pc.PHASES[i] - psi))
            amp += lorentz(f, b["phase_peak"], b["phase_heights"][k], 0.3)
            if b["phase_flip"] and k == 2 and math.isclose(f, b["phase_flip"]):
                return FLIP, True
        return amp, False


def measurements(**changes) -> dict:
    m = {
        "calculated": {
            c.label: {"f_natural": changes.get("f_natural", 5.04), "F_static": 11 * c.values["F_pre_paper"], "l_eq": 1.415, "l_v0": 1.4}
            for c in (pc.MASS_CASES[0], *pc.PRELOAD_CASES)
        },
        "free_vibration": {
            f"{pc.MASS_CASES[0].label}, phi_start = 0.01 rad": changes.get("free_massless", 5.04),
            f"{pc.MASS_CASES[2].label}, phi_start = 0.01 rad": 5.2,
            f"{pc.MASS_CASES[2].label}, phi_start = 0.1 rad": 5.0,
        },
        "static_angle": {
            "fmu_deg": changes.get("static_fmu", 1.52),
            "reference_deg": changes.get("static_reference", 1.52),
            "fmu_change_last_second_deg": 0.0,
            "rigid_deg": [1.5155, 1.5410],
            "small_angle_deg": 1.5279,
        },
        "preload_1099": {
            "message": changes.get("message", "refused: the preload would shorten the fibres to zero"),
            "static_tension": 12089.0,
            "k_v_l_eq": 11694.0,
            "segment_rest_length": 0.1286,
            "segment_shortening": 0.1330,
        },
        "independent_models": [
            {
                "case": "massless",
                "f": 5.0,
                "stop_time": 10.0,
                "reference": "massless",
                "max_abs_phi_deg": 21.0,
                "max_dphi_deg_tol0.0001": 1e-6,
                "max_dphi_deg_tol1e-08": 1e-9,
            }
        ],
    }
    return m


def write(world: World, data_dir: Path, m: dict) -> None:
    """sweeps.csv (every run of the full profile), the histories and
    measurements.json of ``world``."""
    profile = pc.PROFILES["full"]
    names = list(pc.CASE_NAMES)
    cols = ["f", "phi_min_deg", "phi_max_deg", "F_v1_max", "F_v2_max", "flipped", *names, "stop_time", "step", "tolerance", "t_end"]
    data_dir.mkdir(parents=True, exist_ok=True)
    with open(data_dir / pd.SWEEPS_CSV, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, cols)
        w.writeheader()
        for job in pd.jobs(profile):
            v = job.case.values
            for f in job.freqs:
                amp, flip = world.point(v, f)
                w.writerow(
                    {
                        "f": repr(float(f)),
                        "phi_min_deg": repr(-amp),
                        "phi_max_deg": repr(amp),
                        "F_v1_max": "100.0",
                        "F_v2_max": "100.0",
                        "flipped": "true" if flip else "false",
                        **{k: repr(float(v[k])) for k in names},
                        "stop_time": repr(profile.stop_time),
                        "step": repr(pc.STEP),
                        "tolerance": repr(job.tolerance),
                        "t_end": repr(profile.stop_time),
                    }
                )
    for h in pc.HISTORIES:
        with open(pd.history_path(data_dir, h), "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["t", *(label.split(")")[0] for label, _, _ in h.panels)])
            for t in (0.0, 0.5, 1.0):
                w.writerow([t, *(10.0 * math.sin(t) for _ in h.panels)])
    (data_dir / "measurements.json").write_text(json.dumps(m), encoding="utf-8")


def verdict(tmp_path: Path, number: str, world: World, m: dict) -> str:
    write(world, tmp_path, m)
    d = vr.Data(tmp_path)
    claims = {c.number: c for c in (fn(d) for fn in vr.CLAIMS)}
    vr.render(d)  # every sentence renders from these data too
    return claims[number].verdict


YES, PARTLY, NO, NR = vr.YES, vr.PARTLY, vr.NO, vr.NOT_REPRESENTABLE

#: (claim, world breaks, measurement changes, expected verdict)
CASES = [
    ("3", {}, {}, YES),
    ("3", {}, {"f_natural": 5.2}, NO),
    ("4", {}, {}, YES),
    ("4", {}, {"static_fmu": 1.5645, "static_reference": 1.5645}, PARTLY),
    ("4", {}, {"static_fmu": 1.60, "static_reference": 1.5645}, NO),
    ("5", {}, {}, YES),
    ("5", {"base_spike": (4.4, 40.0)}, {}, PARTLY),
    ("5", {"base_peak": 3.0}, {}, NO),
    ("6", {}, {}, YES),
    ("6", {"peak165": 6.1}, {}, PARTLY),
    ("6", {"peak165": 4.0}, {}, NO),
    ("7", {}, {}, YES),
    ("7", {"peak1033": 3.5}, {}, PARTLY),
    ("7", {"peak661": 7.5}, {}, NO),
    ("8", {}, {}, YES),
    ("8", {"flips661": (3.92, 3.93)}, {}, PARTLY),
    ("8", {"flips661": ()}, {}, NO),
    ("9", {}, {}, YES),
    ("9", {"flips1033": (0.1, 2.3)}, {}, PARTLY),
    ("9", {"flips1033": (0.1, 1.0)}, {}, NO),
    ("10", {}, {}, NR),
    ("10", {}, {"message": None}, NO),
    ("11", {}, {}, YES),
    ("11", {"flips006": (4.0, 4.1)}, {}, PARTLY),
    ("11", {"flips006": None, "peak006": 5.0}, {}, NO),
    ("12", {}, {}, YES),
    ("12", {"flips0055": (3.76, 3.81)}, {}, PARTLY),
    ("12", {"flips0055": ()}, {}, NO),
    ("13", {}, {}, YES),
    ("13", {"flips02": (2.6, 5.0)}, {}, PARTLY),
    ("13", {"flips02": (4.0, 5.0)}, {}, NO),
    ("14", {}, {}, YES),
    ("14", {"bump40": ((33.0, 6.0), (40.0, 1.0))}, {}, PARTLY),
    ("14", {"bump40": ((33.0, 6.0),)}, {}, NO),
    ("15", {}, {}, YES),
    ("15", {"flips115": (105.5,)}, {}, PARTLY),
    ("15", {"flips115": ()}, {}, NO),
    ("16", {}, {}, YES),
    ("16", {"carbon_dip": (4.3, 0.5)}, {}, PARTLY),
    ("16", {"carbon_factor": 0.93}, {}, NO),
    ("17", {}, {}, YES),
    ("17", {"heavier_peak": (4.4, 40.0)}, {}, PARTLY),
    ("17", {"heavier_peak": (3.0, 60.0)}, {}, NO),
    ("18", {}, {}, YES),
    ("18", {"heights": {0.0: 21.0, 0.003846: 20.8, 0.017783: 18.0, 0.17783: 19.0, 1.269: 12.0}}, {}, NO),
    ("19", {}, {}, YES),
    ("19", {"heavier_dip": 195.0}, {}, PARTLY),
    ("19", {"heavier_top": 6.0}, {}, NO),
    ("20", {}, {}, YES),
    ("20", {"heaviest_40": 33.0}, {}, PARTLY),
    ("20", {"heaviest_40": 33.0, "heaviest_plateau": 0.0}, {}, NO),
    ("21", {}, {}, YES),
    ("21", {"phase_peak": 9.5}, {}, PARTLY),
    ("21", {"phase_heights": (2.0, 6.0, 4.0, 8.0, 10.0)}, {}, NO),
    ("22", {}, {}, YES),
    ("22", {"phase_flip": 150.0}, {}, NO),
]


@pytest.mark.parametrize("number, breaks, changes, expected", CASES, ids=[f"{c[0]}-{c[3]}-{i}" for i, c in enumerate(CASES)])
def test_crafted_data_give_the_verdict(tmp_path, number, breaks, changes, expected):
    assert verdict(tmp_path, number, World(**breaks), measurements(**changes)) == expected


def test_every_claim_can_give_more_than_one_verdict():
    """The table above reaches at least two verdicts for every claim, and
    every verdict some claim can give."""
    seen: dict[str, set] = {}
    for number, _, _, expected in CASES:
        seen.setdefault(number, set()).add(expected)
    assert all(len(v) >= 2 for v in seen.values()), seen
    assert len(seen) == len(vr.CLAIMS)
    assert set().union(*seen.values()) == {YES, PARTLY, NO, NR}


def grid(amplitudes: dict[float, float]) -> list:
    """Sweep points of the given max |phi| [deg] by frequency, none flipped."""
    return [pd.Point(f, -a, a, 0.0, 0.0, False, 10.0) for f, a in sorted(amplitudes.items())]


@pytest.mark.parametrize(
    "amplitudes, expected",
    [
        ({36: 1.0, 37: 2.0, 38: 1.0, 39: 2.0, 40: 1.0}, YES),  # equal largest values: one within 2 Hz
        ({33: 3.0, 34: 1.0, 40: 2.0, 41: 1.0}, PARTLY),  # the largest far off, a local maximum at 40 Hz
        ({33: 3.0, 34: 1.0, 40: 0.5, 41: 0.4}, NO),
    ],
)
def test_claim_14_rule_on_a_grid(amplitudes, expected):
    assert vr.extreme_40_verdict(grid(amplitudes)) == expected
