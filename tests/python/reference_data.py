"""Runs of the independent reference models that the tests compare the FMU with, stored with
their provenance.

A reference run depends only on its model's source (reference_model.py or
reference_point_mass.py, which share no code with the FMU), the call (parameters, grid, solver
settings) and numpy/scipy; DOP853 at rtol 1e-10 takes minutes of numpy for some of them. So each
is stored in data/references/<hash of its call>.npz with that provenance, and ``Run.load()``
returns the stored samples when the file's provenance is the run's current one, and computes
them otherwise (the test stays correct, only slower). test_reference_data.py fails on a stale,
missing or orphaned file, naming the command that writes them anew:

    .venv/bin/python tests/python/reference_data.py

The runs: the paper's point-mass case over 0-0.5 s (PAPER_POINT_MASS, the fixture
``point_mass_reference``) and the cases of the independent-model matrix
(test_independent_models.stored_runs()).
"""

from __future__ import annotations

import hashlib
import json
import pathlib
import sys
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy

HERE = pathlib.Path(__file__).resolve().parent
STORE = HERE / "data" / "references"
COMMAND = "python tests/python/reference_data.py"


@dataclass(frozen=True)
class Run:
    """One reference run: its model's source file, the call as JSON-able data (what the samples
    depend on besides that source), and the computation, which returns named sample arrays."""

    source: str  # file name beside this one
    call: dict
    compute: Callable[[], dict[str, np.ndarray]] = field(compare=False)

    def provenance(self) -> dict:
        return {
            f"{self.source} sha256": hashlib.sha256((HERE / self.source).read_bytes()).hexdigest(),
            "call": json.loads(json.dumps(self.call)),  # as stored: tuples become lists
            "numpy": np.__version__,
            "scipy": scipy.__version__,
        }

    @property
    def path(self) -> pathlib.Path:
        key = json.dumps({"source": self.source, "call": self.call}, sort_keys=True)
        return STORE / f"{hashlib.sha256(key.encode()).hexdigest()[:16]}.npz"

    def stored_provenance(self) -> dict | None:
        """The provenance the stored file was written with, None without a file."""
        if not self.path.is_file():
            return None
        with np.load(self.path) as f:
            return json.loads(str(f["provenance"]))

    def load(self) -> dict[str, np.ndarray]:
        """The stored samples if their provenance is the current one, else a fresh run."""
        if self.stored_provenance() != self.provenance():
            return self.compute()
        with np.load(self.path) as f:
            return {name: f[name] for name in f.files if name != "provenance"}

    def write(self) -> None:
        samples = self.compute()
        STORE.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(self.path, **samples, provenance=json.dumps(self.provenance()))


# The paper's point-mass case (reference_point_mass.Params()) over 0-0.5 s on the 1 ms grid.
T_END = 0.5  # [s]
SAMPLES = 501
SIGNALS = ("t", "phi", "F_v1", "F_v2")
_CALL = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12}


def _paper_point_mass() -> dict[str, np.ndarray]:
    import reference_point_mass as rpm

    result = rpm.simulate(np.linspace(0.0, T_END, SAMPLES), **_CALL)
    return {**{name: getattr(result, name) for name in SIGNALS}, "nfev": np.array(result.nfev)}


PAPER_POINT_MASS = Run(
    "reference_point_mass.py",
    {"params": "Params()", **_CALL, "t_eval": f"linspace(0, {T_END}, {SAMPLES})"},
    _paper_point_mass,
)


def all_runs() -> list[Run]:
    """Every stored run, each call once."""
    import test_independent_models

    runs = {run.path: run for run in (PAPER_POINT_MASS, *test_independent_models.stored_runs())}
    return list(runs.values())


def main() -> None:
    sys.path.insert(0, str(HERE))
    runs = all_runs()
    kept = {run.path for run in runs}
    for orphan in sorted(set(STORE.glob("*.npz")) - kept):
        orphan.unlink()
        print(f"removed {orphan.relative_to(HERE.parents[1])} (no run has its call)")
    for run in runs:
        if run.stored_provenance() != run.provenance():
            run.write()
            print(f"wrote {run.path.relative_to(HERE.parents[1])}: {run.call}")


if __name__ == "__main__":
    main()
