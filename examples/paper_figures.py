#!/usr/bin/env python3
"""The figures of the paper's section 4, regenerated with the FMU.

    python examples/paper_figures.py            # full grids: docs/verification/{data,figures}
    python examples/paper_figures.py --quick    # coarse grids, a few minutes: target/paper-figures/quick

The cases and grids are ``examples/paper_cases.py``.  Missing sweep runs are
computed on a dask LocalCluster through ``examples/sweep.py``'s machinery
(``paper_data.py``) and appended to ``DATA/sweeps.csv``, so a rerun (or an
interrupted one) computes only what is missing; the time histories of
Figs. 5, 8 and 11 are stored as CSVs next to it.  Then every figure is drawn
from those CSVs: extremes of φ (max solid, min dashed) against the
excitation frequency for each family, φ(t) for the time histories, and the
narrow windows at several tolerances and both solvers.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fmu_identity  # noqa: E402
import paper_cases as pc  # noqa: E402
import paper_data as pd  # noqa: E402
import sweep  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parents[1]
FULL_DIR = REPO_ROOT / "docs" / "verification"
PROG = "paper_figures.py"
CLIP_DEG = 180.0  # a flipped pendulum winds round (thousands of degrees): the axes stop here
SOLVER_NAMES = {0: "automatic", 1: "DOPRI5", 2: "Rodas4"}


def default_dirs(profile: str) -> tuple[Path, Path]:
    """(data, figures) directories of a profile."""
    if profile == "full":
        return FULL_DIR / "data", FULL_DIR / "figures"
    base = REPO_ROOT / "target" / "paper-figures" / profile
    return base / "data", base / "figures"


def rejection(fmu: Path, case: pc.Case, profile: pc.Profile) -> str | None:
    """The FMU's message if it refuses the case's values, else None."""
    fmu_bytes, md = sweep.load_fmu(fmu)
    runner = sweep.FmuRunner(fmu_bytes, instance_name="paper-check")
    try:
        runner.start(5.0, pd.parameters(case.values, md), pd.settings(profile))
        return None
    except sweep.SweepError as exc:
        return str(exc)
    finally:
        runner.close()


def preload_not_representable() -> pc.Case:
    """The paper's 1099 N case."""
    return pc.case(f"F_pre_paper = {pc.PRELOAD_NOT_REPRESENTABLE:g} N", F_pre_paper=pc.PRELOAD_NOT_REPRESENTABLE)


# ---------------------------------------------------------------------------
# drawing


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _clipped(values: Sequence[float]) -> list[float]:
    return [max(-CLIP_DEG, min(CLIP_DEG, v)) for v in values]


def plot_extremes(ax, points: Sequence[pd.Point], label: str, color) -> bool:
    """max (solid) and min (dashed) of φ against f; flipped runs marked.
    Returns whether a value was clipped."""
    f = [p.f for p in points]
    hi, lo = [p.phi_max for p in points], [p.phi_min for p in points]
    ax.plot(f, _clipped(hi), color=color, lw=1.3, label=label)
    ax.plot(f, _clipped(lo), color=color, lw=1.3, ls="--")
    flips = [p for p in points if p.flipped]
    if flips:
        ax.plot([p.f for p in flips], _clipped([p.phi_max for p in flips]), "x", color=color, ms=5)
        ax.plot([p.f for p in flips], _clipped([p.phi_min for p in flips]), "x", color=color, ms=5)
    return any(abs(v) > CLIP_DEG for v in (*hi, *lo))


def finish(ax, title: str, log_x: bool, clipped: bool, note: str = "") -> None:
    """Axes, grid, legend and title of an extremes figure."""
    if log_x:
        ax.set_xscale("log")
    ax.axhline(0.0, color="k", lw=0.6)
    for y in (-90.0, 90.0):
        ax.axhline(y, color="0.5", ls=":", lw=0.8)
    ax.set_ylabel("extremes of the pendulum angle φ [deg]")
    notes = ["max solid, min dashed; ×: |φ| > 90° (flipped)"]
    if clipped:
        notes.append(f"values beyond ±{CLIP_DEG:g}° drawn at the edge")
    if note:
        notes.append(note)
    ax.set_title(title, fontsize=11)
    ax.set_xlabel("excitation frequency f [Hz]\n" + "; ".join(notes), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def family_figure(fam: pc.Family, sweeps: pd.Sweeps, profile: pc.Profile, out: Path, note: str = "") -> Path:
    """Extremes vs frequency of one family."""
    plt = _pyplot()
    freqs = sweep.parse_freqs(profile.grid(fam))
    fig, ax = plt.subplots(figsize=(9, 5.5), dpi=90, layout="constrained")
    clipped = False
    for i, c in enumerate(fam.cases):
        pts = sweeps.points(c, profile.stop_time, freqs=freqs)
        clipped |= plot_extremes(ax, pts, c.label, f"C{i}")
    finish(ax, f"FibrePendulum FMU, {fam.title}", fam.span == "full", clipped, note)
    return _save(fig, out / f"{fam.key}.png")


def panel_title(label: str, case: pc.Case) -> str:
    """'a) f = 3.82 Hz (F_pre_paper = 661 N)'; the case only where the label lacks it."""
    return label if case.label in label else f"{label} ({case.label})"


def history_figure(h: pc.History, data_dir: Path, out: Path) -> Path:
    """φ(t), one panel per (case, f)."""
    plt = _pyplot()
    t, phis = pd.read_history(data_dir, h)
    fig, axes = plt.subplots(
        len(h.panels), 1, figsize=(9, 2.2 * len(h.panels)), dpi=90, sharex=True, layout="constrained"
    )
    for ax, (label, c, _), phi in zip(axes, h.panels, phis, strict=True):
        ax.plot(t, _clipped(phi), lw=0.8)
        ax.set_ylabel("φ [deg]")
        ax.set_title(panel_title(label, c), fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    fig.suptitle(f"FibrePendulum FMU, {h.title}", fontsize=11)
    return _save(fig, out / f"{h.key}.png")


def window_figure(w: pc.Window, sweeps: pd.Sweeps, profile: pc.Profile, out: Path) -> Path:
    """max |φ| in a narrow window: the fine grid at the defaults and, where
    computed, the sensitivity grid at each (solver, tolerance)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9, 5), dpi=90, layout="constrained")
    for i, c in enumerate(w.cases):
        pts = sweeps.points(c, profile.stop_time, freqs=sweep.parse_freqs(profile.windows[w.key]))
        ax.plot(
            [p.f for p in pts],
            _clipped([p.amplitude for p in pts]),
            "o-",
            ms=3,
            color=f"C{i}",
            label=f"{c.label}: automatic solver, tol {pc.TOLERANCE:g}",
        )
    if w.key in profile.sensitivity:
        freqs = sweep.parse_freqs(profile.sensitivity[w.key])
        for j, (solver, tol) in enumerate(pc.SENSITIVITY_SETTINGS):
            pts = sweeps.points(w.cases[0].with_(solver=solver), profile.stop_time, tol, freqs)
            style = "-" if solver == 1 else "--"
            ax.plot(
                [p.f for p in pts],
                _clipped([p.amplitude for p in pts]),
                style,
                marker="s^v"[j % 3],
                ms=4,
                color=f"C{j + len(w.cases)}",
                label=f"{SOLVER_NAMES[solver]}, tol {tol:g}",
            )
    ax.axhline(90.0, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("excitation frequency f [Hz]")
    ax.set_ylabel("max |φ| over the run [deg]")
    ax.set_title(
        f"FibrePendulum FMU, window of the claim '{w.claim}'\n(|φ| > 90°: flipped; beyond ±{CLIP_DEG:g}° drawn at the edge)",
        fontsize=10,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7)
    return _save(fig, out / f"window_{w.key}.png")


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, metadata={"Software": None})  # no matplotlib version in the file
    _pyplot().close(fig)
    return path


def draw_all(profile: pc.Profile, data_dir: Path, out: Path, preload_note: str) -> list[Path]:
    """Every figure of a profile from the CSVs in ``data_dir``."""
    sweeps = pd.Sweeps(data_dir / pd.SWEEPS_CSV)
    paths = []
    for fam in pc.FAMILIES:
        note = preload_note if fam.cases == pc.PRELOAD_CASES else ""
        paths.append(family_figure(fam, sweeps, profile, out, note))
    paths += [history_figure(h, data_dir, out) for h in pc.HISTORIES]
    paths += [window_figure(w, sweeps, profile, out) for w in pc.WINDOWS if w.key in profile.windows]
    return paths


# ---------------------------------------------------------------------------
# main


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--profile", choices=sorted(pc.PROFILES), default="full", help="grids and simulated time (default: full)"
    )
    p.add_argument(
        "--quick", action="store_const", const="quick", dest="profile", help="= --profile quick (coarse grids)"
    )
    p.add_argument("--fmu", type=Path, default=sweep.DEFAULT_FMU, help="the packaged FMU (default: %(default)s)")
    p.add_argument(
        "--data",
        type=Path,
        help="CSV directory (default: docs/verification/data for full, else target/paper-figures/PROFILE/data)",
    )
    p.add_argument(
        "--out",
        type=Path,
        help="PNG directory (default: docs/verification/figures for full, else target/paper-figures/PROFILE/figures)",
    )
    p.add_argument(
        "--workers", type=int, default=None, help="LocalCluster worker processes (default: the usable cores)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    profile = pc.PROFILES[args.profile]
    data_default, out_default = default_dirs(args.profile)
    data_dir, out = args.data or data_default, args.out or out_default
    started = time.perf_counter()
    try:
        runs = pd.ensure_sweeps(profile, data_dir, args.fmu, args.workers, not args.no_progress)
        histories = pd.ensure_histories(profile, data_dir, args.fmu)
        refused = rejection(args.fmu, preload_not_representable(), profile)
    except (sweep.SweepError, fmu_identity.IdentityError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    note = f"F_pre_paper = {pc.PRELOAD_NOT_REPRESENTABLE:g} N: " + (
        "refused by the FMU (segment rest length < 0)" if refused else "accepted by the FMU but not in the case list"
    )
    paths = draw_all(profile, data_dir, out, note)
    print(
        f"{PROG}: profile {profile.name}: {runs} sweep runs and {histories} time-history sets computed, "
        f"{len(paths)} figures in {out}, {time.perf_counter() - started:.1f} s wall",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
