"""The point-mass reference run that several tests compare the FMU with, stored
with its provenance.

reference_point_mass.simulate of the paper's case over 0-0.5 s on the 1 ms grid,
DOP853 at rtol 1e-10, takes some 590,000 right-hand sides of numpy; its result depends only on
reference_point_mass.py (the independent model, which shares no code with the
FMU), the call below and numpy/scipy. So it is computed once and stored in
data/point_mass_reference.npz with those as its provenance. ``load()`` returns
the stored result when its provenance is the current one and computes it
otherwise; test_reference_data.py fails on a stale file, naming the command that
writes it anew:

    .venv/bin/python tests/python/reference_data.py
"""

from __future__ import annotations

import hashlib
import json
import pathlib
import sys
from dataclasses import dataclass

import numpy as np
import scipy

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = HERE / "reference_point_mass.py"
DATA = HERE / "data" / "point_mass_reference.npz"
COMMAND = "python tests/python/reference_data.py"

T_END = 0.5  # [s]
SAMPLES = 501  # the 1 ms grid on [0, T_END]
CALL = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12}
SIGNALS = ("t", "phi", "F_v1", "F_v2")


@dataclass(frozen=True)
class Reference:
    """The samples the tests compare with: time, phi and the first segments' tensions."""

    t: np.ndarray
    phi: np.ndarray
    F_v1: np.ndarray
    F_v2: np.ndarray
    nfev: int


def provenance() -> dict:
    """What the stored result depends on: the model's source, the call, the numerics' versions."""
    return {
        "reference_point_mass.py sha256": hashlib.sha256(SOURCE.read_bytes()).hexdigest(),
        "call": {**CALL, "t_eval": f"linspace(0, {T_END}, {SAMPLES})"},
        "numpy": np.__version__,
        "scipy": scipy.__version__,
    }


def compute() -> Reference:
    """The run itself (1-2 min)."""
    import reference_point_mass as rpm

    result = rpm.simulate(np.linspace(0.0, T_END, SAMPLES), **CALL)
    return Reference(**{name: getattr(result, name) for name in (*SIGNALS, "nfev")})


def stored_provenance() -> dict | None:
    """The provenance the stored file was written with, None without a file."""
    if not DATA.is_file():
        return None
    with np.load(DATA) as f:
        return json.loads(str(f["provenance"]))


def load() -> Reference:
    """The stored result if its provenance is the current one, else a fresh run."""
    if stored_provenance() != provenance():
        return compute()
    with np.load(DATA) as f:
        return Reference(**{name: f[name] for name in SIGNALS}, nfev=int(f["nfev"]))


def write() -> None:
    """Runs the reference and stores it with its provenance."""
    result = compute()
    DATA.parent.mkdir(exist_ok=True)
    signals = {name: getattr(result, name) for name in SIGNALS}
    np.savez_compressed(DATA, **signals, nfev=result.nfev, provenance=json.dumps(provenance()))
    print(f"wrote {DATA.relative_to(HERE.parents[1])}: {result.nfev} right-hand sides, provenance {provenance()}")


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    write()
