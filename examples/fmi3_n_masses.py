#!/usr/bin/env python3
"""The FMI 3.0 FMU with another number of point masses per fibre, in fmpy.

``n_masses`` is a structural parameter: FMI 3.0 lets a master set it only in
Configuration Mode (section 2.4.7.4), and fmpy's ``simulate_fmu`` sets its
``start_values`` later, in Instantiated, where the FMU refuses it. The recipe:
instantiate, enter Configuration Mode, set ``n_masses``, exit, and pass the
configured instance to ``simulate_fmu`` with ``fmu_instance=``:

    .venv/bin/python examples/fmi3_n_masses.py --n-masses 2 --stop 1.0

(build the FMU first: ``cargo run --release -p fmu-build``). Co-Simulation only;
docs/fmi3.md says why fmpy's Model Exchange loop needs more.
"""

from __future__ import annotations

import argparse
import math
import pathlib
import tempfile

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.simulation import instantiate_fmu

DEFAULT_FMU = pathlib.Path(__file__).resolve().parents[1] / "target" / "fmu" / "FibrePendulum-fmi3.fmu"


def simulate(fmu: str | pathlib.Path, n_masses: int, stop_time: float = 1.0, output_interval: float = 1e-3,
             output=("phi", "F_v1", "F_v2")):
    """The FMU's Co-Simulation with ``n_masses`` point masses per fibre, as fmpy's result."""
    with tempfile.TemporaryDirectory() as unzipped:
        extract(str(fmu), unzipdir=unzipped)
        return _simulate(unzipped, n_masses, stop_time, output_interval, output)


def _simulate(unzipped: str, n_masses: int, stop_time: float, output_interval: float, output):
    md = read_model_description(unzipped)
    n_masses_vr = next(v.valueReference for v in md.modelVariables if v.name == "n_masses")
    instance = instantiate_fmu(unzipped, md, fmi_type="CoSimulation")
    try:
        instance.enterConfigurationMode()
        instance.setUInt64([n_masses_vr], [n_masses])
        instance.exitConfigurationMode()
        return simulate_fmu(unzipped, model_description=md, fmu_instance=instance, fmi_type="CoSimulation",
                            stop_time=stop_time, output_interval=output_interval, output=list(output))
    finally:
        instance.freeInstance()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=str(DEFAULT_FMU), help="the FMI 3.0 FMU (default: %(default)s)")
    parser.add_argument("--n-masses", type=int, default=2, help="point masses per fibre, 0..50 (default: 2)")
    parser.add_argument("--stop", type=float, default=1.0, help="stop time [s] (default: 1)")
    args = parser.parse_args()
    res = simulate(args.fmu, args.n_masses, args.stop)
    print(f"n_masses = {args.n_masses}: max |phi| = {math.degrees(max(abs(res['phi']))):.4f} deg, "
          f"peak F_v2 = {max(res['F_v2']):.3f} N over 0-{args.stop:g} s")


if __name__ == "__main__":
    main()
