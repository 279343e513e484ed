"""Trace the FMI calls a master makes (development tool, needs gdb).

    python tests/python/trace_calls.py {fmpy,libcosim,ecos}

runs a three-step case (massless, clamp_force, x driven) in that master
(masters.py) under gdb with a breakpoint on every fmi2* function of the FMU,
and prints each call with its key arguments (instantiate: name, resource
location, loggingOn; setup: tolerance and stop time; doStep: t, h; set*: the
first value reference and value), interleaved with the master's own log of
the FMU's messages (libcosim at trace level, Ecos at debug level).  This is
how the table of masters in docs/masters.md was observed.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
FMU = HERE.parents[1] / "target" / "fmu" / "FibrePendulum.fmu"

ARGS = {
    "fmi2Instantiate": r'"  name=%s resources=%s visible=%d loggingOn=%d\n", (char*)$rdi, (char*)$rcx, $r9d, '
                       r'*(int*)($rsp+8)',
    "fmi2SetupExperiment": r'"  toleranceDefined=%d tolerance=%g start=%g stopTimeDefined=%d stop=%.17g\n", '
                           r'$esi, $xmm0.v2_double[0], $xmm1.v2_double[0], $edx, $xmm2.v2_double[0]',
    "fmi2DoStep": r'"  t=%.17g h=%.17g noSetFMUStatePriorToCurrentPoint=%d\n", $xmm0.v2_double[0], '
                  r'$xmm1.v2_double[0], $esi',
    "fmi2SetReal": r'"  nvr=%lu vr[0]=%u value[0]=%.17g\n", $rdx, *(unsigned*)$rsi, *(double*)$rcx',
    "fmi2SetInteger": r'"  nvr=%lu vr[0]=%u value[0]=%d\n", $rdx, *(unsigned*)$rsi, *(int*)$rcx',
    "fmi2SetBoolean": r'"  nvr=%lu vr[0]=%u value[0]=%d\n", $rdx, *(unsigned*)$rsi, *(int*)$rcx',
    "fmi2GetReal": r'"  nvr=%lu\n", $rdx',
    "fmi2SetDebugLogging": r'"  loggingOn=%d nCategories=%lu\n", $esi, $rdx',
}


def exported_functions() -> list[str]:
    import zipfile

    with zipfile.ZipFile(FMU) as z, tempfile.TemporaryDirectory() as d:
        so = z.extract("binaries/linux64/FibrePendulum.so", d)
        out = subprocess.run(["nm", "-D", "--defined-only", so], check=True, capture_output=True, text=True)
    return sorted(line.split()[-1] for line in out.stdout.splitlines() if line.split()[-1].startswith("fmi2"))


def gdb_script() -> str:
    lines = ["set pagination off", "set breakpoint pending on", "set confirm off"]
    for name in exported_functions():
        lines += [f"break {name}", "commands", "silent", f'printf "CALL {name}\\n"']
        if name in ARGS:
            lines.append(f"printf {ARGS[name]}")
        lines += ["continue", "end"]
    return "\n".join(lines + ["run", "quit"]) + "\n"


def run_case(master: str) -> None:
    sys.path.insert(0, str(HERE))
    import masters

    if master == "libcosim":
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

        log_output_level(CosimLogLevel.TRACE)
    elif master == "ecos":
        from ecospy import EcosLib

        EcosLib.set_log_level("debug")
    params = {"n_masses": 0, "clamp_force": True}
    masters.MASTERS[master](FMU, params, 0.01, 0.03, x_input=lambda t: 0.001 * (1 + round(t / 0.01)))


def main() -> None:
    if len(sys.argv) == 3 and sys.argv[2] == "--run":
        run_case(sys.argv[1])
        return
    if len(sys.argv) != 2 or sys.argv[1] not in ("fmpy", "libcosim", "ecos"):
        sys.exit(__doc__)
    with tempfile.NamedTemporaryFile("w", suffix=".gdb") as script:
        script.write(gdb_script())
        script.flush()
        proc = subprocess.run(["gdb", "-q", "-batch", "-x", script.name, "--args", sys.executable, __file__,
                               sys.argv[1], "--run"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env={**os.environ, "PYTHONUNBUFFERED": "1"})
    noise = ("[New Thread", "[Thread", "[Switching", "[Detaching", "[Inferior", "Breakpoint", "Function \"",
             "warning:", "Using host", "auto-load", "Auto-loading", "\"Auto-loading", "To enable", "To completely",
             "add-auto-load", "set auto-load", "line to your", "For more", "info \"(gdb)")
    for line in proc.stdout.splitlines():
        if line.strip() and not line.strip().startswith(noise) and "FMI Library" not in line:
            print(line)


if __name__ == "__main__":
    main()
