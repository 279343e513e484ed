"""The packaged FMU's portable fallback: its hot loops exist twice, for the
target's baseline and for AVX2 with FMA (src/simd.rs), and
`FIBRE_PENDULUM_SIMD=portable` keeps the baseline on any CPU. Both versions
perform the same IEEE operations (their fused multiply-adds correctly rounded
in both: an instruction in one, libm's fma in the other), so a run of the
default case returns the same bits either way, with DOPRI5 (its choice) and
with Rodas4 (the reduced banded LU and solves).

Each run is a process of its own: the choice is made at the library's first
call and kept."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

RUN = """
import sys
import numpy as np
from fmpy import simulate_fmu
r = simulate_fmu(sys.argv[1], stop_time=1.0, output_interval=1e-3,
                 start_values={"solver": int(sys.argv[3])},
                 output=["phi", "omega", "F_v1", "F_v2"])
np.save(sys.argv[2], np.stack([r[name] for name in r.dtype.names]))
"""


def run(fmu_dir: str, out: str, simd: str | None, solver: int) -> np.ndarray:
    env = {k: v for k, v in os.environ.items() if k != "FIBRE_PENDULUM_SIMD"}
    if simd is not None:
        env["FIBRE_PENDULUM_SIMD"] = simd
    subprocess.run([sys.executable, "-c", RUN, fmu_dir, out, str(solver)], env=env, check=True)
    return np.load(out)


def cpu_has_avx2_and_fma() -> bool:
    """Whether the dispatch would choose the AVX2 versions here (else both runs are portable)."""
    try:
        flags = pathlib.Path("/proc/cpuinfo").read_text().split()
    except OSError:
        return False
    return "avx2" in flags and "fma" in flags


@pytest.mark.skipif(
    os.uname().machine != "x86_64" or not cpu_has_avx2_and_fma(),
    reason="the AVX2 versions exist on x86-64 only and run only where the CPU has AVX2 and FMA",
)
@pytest.mark.parametrize("solver", [0, 2], ids=["automatic", "rodas4"])
def test_portable_build_returns_the_bits_of_the_avx2_one(fmu_dir, tmp_path, solver):
    chosen = run(fmu_dir, str(tmp_path / "chosen.npy"), None, solver)
    portable = run(fmu_dir, str(tmp_path / "portable.npy"), "portable", solver)
    assert chosen.shape == (5, 1001)
    assert np.array_equal(chosen.view(np.uint64), portable.view(np.uint64))
