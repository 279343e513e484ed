#!/usr/bin/env python3
"""The FMUs of this build in the FMI cross-check layout (github.com/modelica/fmi-cross-check).

    python examples/cross_check.py tree DIR       # the exporter's tree DIR/fmus/...
    python examples/cross_check.py results DIR    # the importers' DIR/results/... (needs DIR/fmus)
    python -m fmpy.cross_check.validate_vendor_repo DIR   # fmpy's check of both: 0 problems

``tree`` writes, for every FMU in ``EXPORTS`` that the build made, every FMI
type it declares and every platform it has a binary for,

    DIR/fmus/<fmiVersion>/<cs|me>/<platform>/FibrePendulum/<version>/<model>/
        <model>.fmu  <model>_ref.opt  <model>_in.csv  <model>_ref.csv  ReadMe.txt

(the FMI version, types and platforms are read from the FMU, so an FMI 3.0 or a
win64 build is one more entry in ``EXPORTS``).  The reference ``_ref.csv`` is
the FMU itself in Co-Simulation at the tight tolerance ``REFERENCE_TOLERANCE``
through fmpy, checked against the independent scipy models
(tests/python/reference_model.py, reference_point_mass.py) and, for the
controller, against its law, in tests/python/test_cross_check.py.

``results`` runs every importer of ``IMPORTERS`` (fmpy, libcosim, Ecos: the
adapters of tests/python/masters.py) on every experiment of the tree it
supports and writes

    DIR/results/<fmiVersion>/<cs|me>/<platform>/<importer>/<version>/FibrePendulum/<version>/<model>/
        <model>_out.csv  ReadMe.txt  and  passed  or  failed (with the reason)

judged by fmpy's cross-check rule ``fmpy.cross_check.validate_result`` (every
signal of the reference within a band of 10 % of its range around it, widened
by 21 of 1000 samples in time, for 90 % of the samples), the rule that
validate_vendor_repo applies again to every ``passed``.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import math
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import zipfile
from pathlib import Path
from typing import Callable, Optional

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO_ROOT / "tests" / "python"))
import masters  # noqa: E402

FMU_DIR = REPO_ROOT / "target" / "fmu"
TOOL = "FibrePendulum"  # the exporting tool: this repository's fmu-build
TOOL_VERSION = tomllib.loads((REPO_ROOT / "Cargo.toml").read_text())["package"]["version"]
#: The reference: the FMU in Co-Simulation at this tolerance (its DOPRI5/Rodas4 converge
#: to ~1e-8 rad at 1e-8, README "Model Exchange"; test_cross_check checks the files).
REFERENCE_TOLERANCE = 1e-9
FMI_TYPES = {"cs": "CoSimulation", "me": "ModelExchange"}
PENDULUM_OUTPUTS = ("phi", "omega", "F_v1", "F_v2", "x_B")


def slow_drive(t: float) -> float:
    """The driven x [m]: a 1 Hz, 10 mm displacement of both anchors on top of the
    FMU's default harmonic excitation (x0 = 20 mm at f = 5 Hz)."""
    return 0.01 * math.sin(2 * math.pi * t)


def zero(t: float) -> float:
    return 0.0


@dataclasses.dataclass(frozen=True)
class Experiment:
    """One cross-check experiment: _ref.opt and the inputs of _in.csv, each held
    over a communication step (sampled at t_k = k step, as a Co-Simulation master
    sets them), with the FMU's default start values (the cross-check sets none)."""

    stop: float
    step: float
    rel_tol: float
    inputs: dict  # input name -> function of t, sampled at the communication points
    outputs: tuple
    why: str  # for the ReadMe

    @property
    def n(self) -> int:
        return masters.steps(self.step, self.stop)

    def held_inputs(self) -> tuple[np.ndarray, dict]:
        """t_k (k = 0..N) and the value of each input on [t_k, t_k+1)."""
        t = masters.grid_clock(self.step, self.n)[0]
        return t, {name: np.array([f(tk) for tk in t]) for name, f in self.inputs.items()}


@dataclasses.dataclass(frozen=True)
class Export:
    """An FMU of the build and its experiment per FMI type (cs, me)."""

    fmu: str  # file name in target/fmu
    experiments: dict  # "cs"/"me" -> Experiment


PAPER_CASE = dict(
    stop=1.0, step=2e-3, inputs={"x": zero, "psi": zero}, outputs=PENDULUM_OUTPUTS,
    why="the paper's case (x = 0, the default 5 Hz, 20 mm excitation) over 1 s, where the point-mass "
    "model converges (the reference is checked against reference_point_mass.py over 0-0.5 s); "
    "not driven: fmpy's CVODE needs 37 s for 1 s of it with a held x (an input event every step), "
    "5.5 s without",
)
DRIVEN = dict(
    stop=2.0, step=4e-3, inputs={"x": slow_drive, "psi": zero}, outputs=PENDULUM_OUTPUTS,
    why="x driven (1 Hz, 10 mm) over the default 5 Hz, 20 mm excitation",
)
CS_TOLERANCE = "RelTol 1e-4: the FMU's default, which libcosim and Ecos use (they pass no tolerance)"
ME_TOLERANCE = ("RelTol 1e-6 for the importer's own solver (fmpy's CVODE then stays within 1e-3 rad of the "
                "reference; measured in docs/cross-check.md)")


def experiment(case: dict, rel_tol: float, tolerance_note: str) -> Experiment:
    return Experiment(rel_tol=rel_tol, **{**case, "why": f"{case['why']}; {tolerance_note}"})


EXPORTS = [
    Export("FibrePendulum.fmu", {"cs": experiment(PAPER_CASE, 1e-4, CS_TOLERANCE),
                                 "me": experiment(PAPER_CASE, 1e-6, ME_TOLERANCE)}),
    Export("FibrePendulum_massless.fmu", {"cs": experiment(DRIVEN, 1e-4, CS_TOLERANCE),
                                          "me": experiment(DRIVEN, 1e-6, ME_TOLERANCE)}),
    Export("PdController.fmu", {"cs": Experiment(
        stop=2.0, step=4e-3, rel_tol=1e-4,
        inputs={"phi": lambda t: 0.1 * math.sin(2 * math.pi * t), "omega": lambda t: 2.0 * math.cos(3 * math.pi * t)},
        outputs=("x",),
        why="phi and omega driven so that the command x saturates at x_max = 50 mm part of the time "
        "(the law is algebraic: RelTol does not matter)",
    )}),
]


# ---------------------------------------------------------------------------
# the exporter's tree


def fmu_facts(fmu: Path) -> tuple[str, list[str], list[str]]:
    """(fmiVersion, the cross-check types it declares, its binary platforms)."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    types = [key for key, attr in (("cs", md.coSimulation), ("me", md.modelExchange)) if attr is not None]
    with zipfile.ZipFile(fmu) as z:
        platforms = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2})
    return md.fmiVersion, types, platforms


def model_dirs(root: Path, exports=EXPORTS, fmu_dir: Path = FMU_DIR):
    """(fmu path, model name, fmi type, Experiment, directory) of every entry of the tree."""
    for export in exports:
        fmu = fmu_dir / export.fmu
        if not fmu.is_file():
            raise FileNotFoundError(f"{fmu} is missing: build it first (tests/run shows the fmu-build calls)")
        version, types, platforms = fmu_facts(fmu)
        model = fmu.stem
        for fmi_type in types:
            for platform in platforms:
                path = root / "fmus" / version / fmi_type / platform / TOOL / TOOL_VERSION / model
                yield fmu, model, fmi_type, export.experiments[fmi_type], path


def staircase(experiment: Experiment) -> np.ndarray:
    """The held inputs as fmpy's input signal and the _in.csv rows: each jump at
    t_k written as two rows with the same time (left and right value), which
    fmpy applies right-continuously, also as time events in Model Exchange."""
    t, values = experiment.held_inputs()
    names = list(values)
    rows = [(t[0], *(values[n][0] for n in names))]
    for k in range(1, t.size):
        rows.append((t[k], *(values[n][k - 1] for n in names)))
        if k < t.size - 1 and any(values[n][k] != values[n][k - 1] for n in names):
            rows.append((t[k], *(values[n][k] for n in names)))
    return np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])


def write_csv(path: Path, table: np.ndarray) -> None:
    np.savetxt(path, table, delimiter=",", header=",".join(table.dtype.names), comments="", fmt="%.17g")


def as_table(samples: masters.Samples, names) -> np.ndarray:
    table = np.zeros(samples.t.size, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    table["time"] = samples.t
    for n in names:
        table[n] = getattr(samples, n)
    return table


def reference(fmu: Path, experiment: Experiment) -> masters.Samples:
    """The FMU in Co-Simulation at REFERENCE_TOLERANCE, fed the staircase of _in.csv."""
    return masters.run_fmpy(fmu, {}, experiment.step, experiment.stop, tolerance=REFERENCE_TOLERANCE,
                            signal=staircase(experiment), outputs=experiment.outputs, with_start=True)


def readme(model: str, fmi_type: str, experiment: Experiment) -> str:
    return f"""{model} ({FMI_TYPES[fmi_type]}), exported by {TOOL} {TOOL_VERSION} (cargo run --release -p fmu-build)

Experiment ({model}_ref.opt): StartTime 0, StopTime {experiment.stop:g} s, StepSize {experiment.step:g} s,
RelTol {experiment.rel_tol:g}; no start values (the FMU's defaults).
Why: {experiment.why}.
Inputs ({model}_in.csv): {", ".join(experiment.inputs)}, each sampled at t_k = k*StepSize and held
over [t_k, t_k+1) (a repeated time stamp marks each jump; apply the value after it).
Reference ({model}_ref.csv): this FMU in Co-Simulation through fmpy {importlib.metadata.version("fmpy")}
(simulate_fmu) at relative tolerance {REFERENCE_TOLERANCE:g}, output_interval = StepSize, fed that
staircase; outputs {", ".join(experiment.outputs)} at t_0 .. t_N (after each step). Checked against the
independent scipy models of the repository (tests/python/test_cross_check.py).
Generated by: python examples/cross_check.py tree DIR
"""


def write_tree(root: Path, exports=EXPORTS, fmu_dir: Path = FMU_DIR) -> list[Path]:
    """Writes DIR/fmus; returns the model directories.  One reference run per
    (FMU, experiment), shared by the platforms and the types with that experiment."""
    cache = {}
    dirs = []
    for fmu, model, fmi_type, experiment, path in model_dirs(root, exports, fmu_dir):
        path.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(fmu, path / f"{model}.fmu")
        (path / f"{model}_ref.opt").write_text(
            f"StartTime,0\nStopTime,{experiment.stop!r}\nStepSize,{experiment.step!r}\nRelTol,{experiment.rel_tol!r}\n")
        write_csv(path / f"{model}_in.csv", staircase(experiment))
        key = (fmu, experiment.stop, experiment.step, tuple(experiment.inputs.items()), experiment.outputs)
        if key not in cache:
            cache[key] = as_table(reference(fmu, experiment), experiment.outputs)
        write_csv(path / f"{model}_ref.csv", cache[key])
        (path / "ReadMe.txt").write_text(readme(model, fmi_type, experiment))
        dirs.append(path)
    return dirs


# ---------------------------------------------------------------------------
# the importers' results


@dataclasses.dataclass(frozen=True)
class Importer:
    name: str
    version: Callable[[], str]  # names the result directory
    types: tuple  # cross-check types it imports
    versions: tuple  # FMI versions it was checked with here (libcosimpy 0.0.6 segfaults on FMI 3.0)
    run: Callable  # (fmu, model, fmi_type, opt, in_csv, outputs) -> masters.Samples
    how: str


def read_csv(path: Path) -> np.ndarray:
    from fmpy.cross_check.validate_vendor_repo import read_csv as fmpy_read_csv

    return fmpy_read_csv(str(path))


def held(table: np.ndarray, name: str) -> Callable[[float], float]:
    """A staircase input of _in.csv as a right-continuous function of t (the value
    after a jump at t_k), for the masters that set inputs at the communication points."""
    t, v = table["time"], table[name]

    def value(time: float) -> float:
        return float(v[max(np.searchsorted(t, time + 1e-9 * max(1.0, abs(time)), side="right") - 1, 0)])

    return value


def input_functions(table: np.ndarray) -> dict:
    return {name: held(table, name) for name in table.dtype.names[1:]}


def run_fmpy(fmu, model, fmi_type, opt, in_csv, outputs):
    return masters.run_fmpy(fmu, {}, opt["StepSize"], opt["StopTime"], tolerance=opt["RelTol"], signal=read_csv(in_csv),
                            outputs=outputs, fmi_type=FMI_TYPES[fmi_type], with_start=True)


def run_libcosim(fmu, model, fmi_type, opt, in_csv, outputs):
    return masters.run_libcosim(fmu, {}, opt["StepSize"], opt["StopTime"], inputs=input_functions(read_csv(in_csv)),
                                outputs=outputs, instance=model, with_start=True)


def run_ecos(fmu, model, fmi_type, opt, in_csv, outputs):
    return masters.run_ecos(fmu, {}, opt["StepSize"], opt["StopTime"], inputs=input_functions(read_csv(in_csv)),
                            outputs=outputs, instance=model, with_start=True)


def fmi_sim_version() -> str:
    """``fmi-sim --version`` prints "fmi-sim X.Y.Z" (0.7.0 on stderr, exit code 1)."""
    done = subprocess.run([shutil.which("fmi-sim"), "--version"], capture_output=True, text=True, timeout=60)
    return re.search(r"fmi-sim (\S+)", done.stdout + done.stderr).group(1)


def run_fmi_sim(fmu, model, fmi_type, opt, in_csv, outputs):
    """fmi-sim's command line, which reads _in.csv and writes the cross-check CSV itself."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.csv"
        command = [shutil.which("fmi-sim"), "-q", "--model", str(fmu), "-i", str(in_csv), "-o", str(out),
                   {"cs": "co-simulation", "me": "model-exchange"}[fmi_type], "-s", repr(opt["StartTime"]),
                   "-f", repr(opt["StopTime"]), "--output-interval", repr(opt["StepSize"]),
                   "--tolerance", repr(opt["RelTol"])]
        done = subprocess.run(command, capture_output=True, text=True, timeout=600)
        if done.returncode != 0:
            raise RuntimeError(f"fmi-sim exited with {done.returncode}: {done.stderr.strip().splitlines()[:1]}")
        table = read_csv(out)
    return masters.Samples(table["time"], {name: table[name] for name in outputs})


IMPORTERS = [
    Importer("FMPy", lambda: importlib.metadata.version("fmpy"), ("cs", "me"), ("2.0",), run_fmpy,
             "FMPy (PyPI): simulate_fmu(output_interval=StepSize, relative_tolerance=RelTol, "
             "input=<_in.csv as read>); Model Exchange with its CVODE"),
    Importer("libcosim", lambda: importlib.metadata.version("libcosimpy"), ("cs",), ("2.0",), run_libcosim,
             "libcosimpy (PyPI): fixed-step execution at StepSize, inputs of _in.csv at t_k through an override "
             "manipulator (their t_0 values as initial values), no tolerance passed (the FMU uses 1e-4)"),
    Importer("Ecos", lambda: importlib.metadata.version("ecospy"), ("cs",), ("2.0",), run_ecos,
             "ecospy (PyPI): EcosSimulation(step_size=StepSize), inputs of _in.csv set at t_k (their t_0 values "
             "in the initialization parameter set), no tolerance passed (the FMU uses 1e-4)"),
]
if shutil.which("fmi-sim"):  # crates.io; not installed by tests/run (its build takes 8-25 min here)
    IMPORTERS.append(Importer(
        "fmi-sim", fmi_sim_version, ("cs", "me"), ("2.0",), run_fmi_sim,
        "fmi-sim (crates.io): fmi-sim --model M.fmu -i M_in.csv -o M_out.csv <co-simulation|model-exchange> "
        "-s StartTime -f StopTime --output-interval StepSize --tolerance RelTol (its Model Exchange: "
        "forward Euler at the output interval)"))


def judge(out_csv: Path, ref_csv: Path, opt: dict) -> Optional[str]:
    """fmpy's cross-check rule: None (passed) or the reason it failed."""
    from fmpy.cross_check import validate_result

    return validate_result(result=read_csv(out_csv), reference=read_csv(ref_csv),
                           t_start=opt["StartTime"], t_stop=opt["StopTime"])


def write_verdict(result_dir: Path, problem: Optional[str]) -> None:
    for name in ("passed", "failed"):
        (result_dir / name).unlink(missing_ok=True)
    if problem is None:
        (result_dir / "passed").write_text("")
    else:
        (result_dir / "failed").write_text(problem + "\n")


def write_results(root: Path, importers=IMPORTERS, exports=EXPORTS) -> dict:
    """Runs every importer on the tree under root/fmus; returns {result dir: problem or None}."""
    import fmpy
    from fmpy.util import read_ref_opt_file

    here = {fmpy.platform, fmpy.platform_tuple}  # the binaries this machine runs (FMI 2.0, 3.0 names)
    verdicts = {}
    for importer in importers:
        for _, model, fmi_type, _, path in model_dirs(root, exports):
            version, _, platform = path.parts[-6], path.parts[-5], path.parts[-4]
            if fmi_type not in importer.types or version not in importer.versions or platform not in here:
                continue
            importer_version = importer.version()
            result_dir = (root / "results" / version / fmi_type / platform / importer.name / importer_version
                          / TOOL / TOOL_VERSION / model)
            result_dir.mkdir(parents=True, exist_ok=True)
            opt = read_ref_opt_file(str(path / f"{model}_ref.opt"))
            ref_csv = path / f"{model}_ref.csv"
            outputs = read_csv(ref_csv).dtype.names[1:]
            try:
                samples = importer.run(path / f"{model}.fmu", model, fmi_type, opt, path / f"{model}_in.csv", outputs)
            except Exception as e:  # a failed simulation is a result too
                problem = f"the simulation failed: {type(e).__name__}: {e}"
            else:
                write_csv(result_dir / f"{model}_out.csv", as_table(samples, outputs))
                problem = judge(result_dir / f"{model}_out.csv", ref_csv, opt)
            write_verdict(result_dir, problem)
            (result_dir / "ReadMe.txt").write_text(
                f"{importer.name} {importer_version}, {importer.how}.\n"
                f"Judged by fmpy.cross_check.validate_result against {ref_csv.name}.\n"
                "Generated by: python examples/cross_check.py results DIR\n")
            verdicts[result_dir] = problem
    return verdicts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", choices=("tree", "results"))
    parser.add_argument("dir", type=Path)
    args = parser.parse_args(argv)
    if args.what == "tree":
        for path in write_tree(args.dir):
            print(path)
        return 0
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)  # its debug level narrates every XML element
    verdicts = write_results(args.dir)
    for path, problem in verdicts.items():
        print(f"{'passed' if problem is None else 'FAILED: ' + problem}  {path}")
    return 0  # a failed verdict is a result (written to its `failed` file), not an error of the command


if __name__ == "__main__":
    sys.exit(main())
