"""The cases of the paper's section 4, in one place.

Used by ``paper_figures.py`` (which computes and plots them) and by
``verification_report.py`` (which judges the paper's claims on them), so the
two cannot disagree about what was run.

A *case* is a set of FMU values (``CASE_NAMES``: parameters, and the input
``psi`` set before initialization and held); a *family* is the paper's figure
of several cases over a frequency range; a *profile* (``full``, ``quick``,
``tiny``) chooses the frequency grids and the simulated time.  Every sweep run
is a point (case, f, tolerance, solver) and lands in one CSV through
``examples/sweep.py``'s machinery.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

# ---------------------------------------------------------------------------
# cases

#: The FMU variables a case sets (CSV columns, in this order), with the
#: default values of the paper's steel-wire case (the FMU's start values).
CASE_DEFAULTS: dict[str, float | int] = {
    "n_masses": 10,
    "m_v": 0.017783,
    "F_pre_paper": 0.0,
    "x0": 0.02,
    "psi": 0.0,
    "solver": 0,
}
CASE_NAMES = tuple(CASE_DEFAULTS)

#: Mass of one fibre [kg] (the FMU's m_v: one fibre's total mass, shared by
#: its n_masses point masses), section 4 of the paper.
FIBRE_MASS = {"carbon": 0.003846, "steel wire": 0.017783, "heavier": 0.17783, "heaviest": 1.269}


@dataclasses.dataclass(frozen=True)
class Case:
    """A label and the values that differ from ``CASE_DEFAULTS``."""

    label: str
    changes: tuple[tuple[str, float | int], ...] = ()

    @property
    def values(self) -> dict[str, float | int]:
        """All of ``CASE_NAMES`` with this case's values."""
        return {**CASE_DEFAULTS, **dict(self.changes)}

    def with_(self, **changes) -> Case:
        """The same case with more values changed (label unchanged)."""
        return Case(self.label, tuple({**dict(self.changes), **changes}.items()))


def case(label: str, **changes) -> Case:
    """``Case(label, changes)`` from keyword arguments."""
    unknown = set(changes) - set(CASE_NAMES)
    if unknown:
        raise ValueError(f"not a case variable: {', '.join(sorted(unknown))}")
    return Case(label, tuple(changes.items()))


BASE = case("steel wire, x0 = 0.02 m (paper's default)")

PRELOADS = (0.0, 165.0, 661.0, 1033.0)
#: The paper's largest preload: the FMU rejects it (segment rest length < 0).
PRELOAD_NOT_REPRESENTABLE = 1099.0
AMPLITUDES = (0.02, 0.04, 0.055, 0.06, 0.1, 0.15, 0.2)
PHASES = (0.0, math.pi / 4, math.pi / 2, 3 * math.pi / 4, math.pi)
PHASE_LABELS = ("0", "π/4", "π/2", "3π/4", "π")

PRELOAD_CASES = tuple(case(f"F_pre_paper = {p:g} N", F_pre_paper=p) for p in PRELOADS)
AMPLITUDE_CASES = tuple(case(f"x0 = {x:g} m", x0=x) for x in AMPLITUDES)
MASS_CASES = (
    case("massless (n_masses = 0)", n_masses=0),
    *(case(f"{name}, m_v = {m * 1e3:g} g", m_v=m) for name, m in FIBRE_MASS.items()),
)
PHASE_CASES = tuple(case(f"ψ = {t}", psi=p) for t, p in zip(PHASE_LABELS, PHASES, strict=True))


# ---------------------------------------------------------------------------
# families (the paper's extremes-vs-frequency figures)


@dataclasses.dataclass(frozen=True)
class Family:
    """One extremes-vs-frequency figure: cases over a frequency range."""

    key: str  # file name stem
    title: str
    cases: tuple[Case, ...]
    span: str  # "low" (0.1-10 Hz) or "full" (0.1-200 Hz)


FAMILIES = (
    Family("fig04_preload", "Fig. 4: influence of the fibre preload", PRELOAD_CASES, "low"),
    Family("fig06_amplitude", "Fig. 6: influence of the excitation amplitude", AMPLITUDE_CASES, "low"),
    Family(
        "fig07_amplitude_full", "Fig. 7: influence of the excitation amplitude (0.1-200 Hz)", AMPLITUDE_CASES, "full"
    ),
    Family("fig09_mass", "Fig. 9: influence of the mass of the fibres", MASS_CASES, "low"),
    Family("fig10_mass_full", "Fig. 10: influence of the mass of the fibres (0.1-200 Hz)", MASS_CASES, "full"),
    Family("fig12_phase", "Fig. 12: influence of the phase shift ψ", PHASE_CASES, "low"),
    Family("fig12_phase_full", "Fig. 12 (0.1-200 Hz): influence of the phase shift ψ", PHASE_CASES, "full"),
)


# ---------------------------------------------------------------------------
# narrow windows: fine grids and their numerical sensitivity


#: (solver, tolerance) of the sensitivity runs: solver 1 = DOPRI5, 2 = Rodas4.
SENSITIVITY_SETTINGS = ((1, 1e-4), (1, 1e-6), (1, 1e-8), (2, 1e-4), (2, 1e-6), (2, 1e-8))


@dataclasses.dataclass(frozen=True)
class Window:
    """A narrow frequency window of a claim: a fine grid at the default
    settings and (for one case) a smaller grid run at every
    SENSITIVITY_SETTINGS."""

    key: str
    claim: str
    cases: tuple[Case, ...]


WINDOWS = (
    Window("preload661", "661 N: first |φ| > 90° at 3.83 Hz", PRELOAD_CASES[2:3]),
    Window("x0_055", "x0 = 0.055 m: first |φ| > 90° at 3.76-3.78 Hz", AMPLITUDE_CASES[2:3]),
    Window("x0_02_40Hz", "x0 = 0.02 m: local extreme at 40 Hz", AMPLITUDE_CASES[:1]),
    Window("x0_2_115Hz", "x0 = 0.2 m: |φ| > 90° at 111-118 Hz", AMPLITUDE_CASES[-1:]),
    Window("heaviest_40Hz", "heaviest fibres: local extreme at 40 Hz", MASS_CASES[-1:]),
    Window("phase_10Hz", "phase shift: local extreme at 10 Hz", PHASE_CASES),
)
WINDOW = {w.key: w for w in WINDOWS}


# ---------------------------------------------------------------------------
# time histories (Figs. 5, 8, 11)


@dataclasses.dataclass(frozen=True)
class History:
    """A figure of time histories of φ: (panel label, case, f) each."""

    key: str
    title: str
    panels: tuple[tuple[str, Case, float], ...]


HISTORIES = (
    History(
        "fig05_preload661_time",
        "Fig. 5: φ(t) at F_pre_paper = 661 N",
        tuple((f"{k}) f = {f:g} Hz", PRELOAD_CASES[2], f) for k, f in zip("abc", (3.82, 3.84, 3.83), strict=True)),
    ),
    History(
        "fig08_amplitude055_time",
        "Fig. 8: φ(t) at x0 = 0.055 m",
        tuple(
            (f"{k}) f = {f:g} Hz", AMPLITUDE_CASES[2], f) for k, f in zip("abcd", (3.75, 3.76, 3.78, 3.79), strict=True)
        ),
    ),
    History(
        "fig11_mass_time",
        "Fig. 11: φ(t) at f = 5 Hz for the fibre masses",
        tuple((f"{k}) {c.label}", c, 5.0) for k, c in zip("abcd", MASS_CASES[1:], strict=True)),
    ),
)


# ---------------------------------------------------------------------------
# profiles: grids and simulated time


@dataclasses.dataclass(frozen=True)
class Profile:
    """Frequency grids (``examples/sweep.py --freqs`` specs) and settings."""

    name: str
    stop_time: float
    low: tuple[str, ...]  # 0.1-10 Hz
    high: tuple[str, ...]  # above 10 Hz (the "full" span is low + high)
    mass_high: tuple[str, ...]  # the mass family's high range (denser above 160 Hz)
    windows: Mapping[str, tuple[str, ...]]  # Window.key -> fine grid at the defaults
    sensitivity: Mapping[str, tuple[str, ...]]  # Window.key -> grid for SENSITIVITY_SETTINGS
    history_step: float  # sampling of the stored time histories [s]

    def grid(self, family: Family) -> tuple[str, ...]:
        """The --freqs specs of a family."""
        if family.span == "low":
            return self.low
        high = self.mass_high if family.cases == MASS_CASES else self.high
        return (*self.low, *high)


STEP = 1e-3  # communication step [s], the DefaultExperiment's
TOLERANCE = 1e-4  # the paper's (LSODE's relative and absolute error), the DefaultExperiment's

PROFILES = {
    "full": Profile(
        "full",
        stop_time=10.0,
        low=("0.1:10:0.1",),
        high=("20:200:10",),
        mass_high=("15:200:5", "162.5:197.5:5"),
        windows={
            "preload661": ("3.70:4.30:0.01",),
            "x0_055": ("3.70:3.85:0.01",),
            "x0_02_40Hz": ("30:50:1",),
            "x0_2_115Hz": ("105:125:0.5",),
            "heaviest_40Hz": ("30:50:1",),
            "phase_10Hz": ("8:12:0.25",),
        },
        sensitivity={
            "preload661": ("3.80:3.96:0.02", "3.83"),
            "x0_055": ("3.74:3.80:0.01",),
            "x0_02_40Hz": ("30:50:1",),
            "x0_2_115Hz": ("110:120:1", "110.5:112.5:1"),
        },
        history_step=2e-3,
    ),
    "quick": Profile(
        "quick",
        stop_time=10.0,
        low=("0.5:10:0.5",),
        high=("20:200:20",),
        mass_high=("20:200:20",),
        windows={"preload661": ("3.8:3.9:0.05",), "x0_055": ("3.75:3.8:0.05",)},
        sensitivity={},
        history_step=5e-3,
    ),
    "tiny": Profile(
        "tiny",
        stop_time=0.5,
        low=("2:5:3",),
        high=("50",),
        mass_high=("50",),
        windows={},
        sensitivity={},
        history_step=5e-2,
    ),
}
