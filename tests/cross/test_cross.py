"""The FMU's foreign binaries, run where they run: win64 under Wine, aarch64 Linux under QEMU.

tests/cross/run.sh builds the two FMUs first (`fmu-build --platforms ...`): the multi-platform
FMU (binaries/linux64 and binaries/win64) and the aarch64 one (its binaries/linux64 holds the
aarch64 library: FMI 2.0 has one 64-bit Linux folder, see fmu-build/src/platform.rs). For each
platform tests/cross/driver.c, compiled for it with the FMI headers fmpy ships, loads the binary,
runs the DefaultExperiment and an FMU-state save/restore, and prints phi, F_v1 and F_v2 after
every communication step; the foreign runs must agree with the linux64 run.
"""

import os
import pathlib
import re
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.model_description import read_model_description
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target").resolve()
PLATFORMS_DIR = TARGET / "fmu" / "platforms"
MULTI_FMU = PLATFORMS_DIR / "FibrePendulum.fmu"
ARM_FMU = PLATFORMS_DIR / "FibrePendulum_aarch64-linux.fmu"
HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"
HERE = pathlib.Path(__file__).parent
OUTPUTS = ("phi", "F_v1", "F_v2")
AARCH64_SYSROOT = "/usr/aarch64-linux-gnu"


class Platform:
    def __init__(self, name, fmu, entry, compiler, runner, flags=()):
        self.name, self.fmu, self.entry = name, fmu, entry
        self.compiler, self.runner, self.flags = compiler, runner, list(flags)
        self.windows = entry.endswith(".dll")


PLATFORMS = {
    "x86_64-linux": Platform(
        "x86_64-linux", MULTI_FMU, "binaries/linux64/FibrePendulum.so", "cc", [], ["-ldl"]
    ),
    # -static: the driver needs no MinGW runtime DLL beside it under Wine.
    "x86_64-windows": Platform(
        "x86_64-windows", MULTI_FMU, "binaries/win64/FibrePendulum.dll",
        "x86_64-w64-mingw32-gcc-posix", ["wine"], ["-static"],
    ),
    "aarch64-linux": Platform(
        "aarch64-linux", ARM_FMU, "binaries/linux64/FibrePendulum.so", "aarch64-linux-gnu-gcc",
        ["qemu-aarch64", "-L", AARCH64_SYSROOT], ["-ldl"],
    ),
}
FOREIGN = ("x86_64-windows", "aarch64-linux")


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    for fmu in (MULTI_FMU, ARM_FMU):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: tests/cross/run.sh builds it before the tests")
    return tmp_path_factory.mktemp("cross")


def wine_env():
    env = dict(os.environ)
    # A prefix of its own (created on first use, ~10 s), the stub DLL before Wine's builtin one,
    # and no Wine debug chatter on stderr.
    env["WINEPREFIX"] = str(TARGET / "wine-prefix")
    env["WINEDLLOVERRIDES"] = "bcryptprimitives=n,b;mscoree,mshtml="
    env["WINEDEBUG"] = "-all"
    return env


def windows_path(path):
    """Wine maps the Unix root to drive Z:."""
    return "Z:" + str(path).replace("/", "\\")


def compile_driver(platform, work):
    exe = work / f"driver-{platform.name}" / ("driver.exe" if platform.windows else "driver")
    exe.parent.mkdir(exist_ok=True)
    cmd = [platform.compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror",
           f"-I{HEADERS}", str(HERE / "driver.c"), "-o", str(exe)] + platform.flags
    subprocess.run(cmd, check=True)
    if platform.windows:
        subprocess.run([platform.compiler, "-shared", "-O2", str(HERE / "bcryptprimitives.c"),
                        "-o", str(exe.parent / "bcryptprimitives.dll"), "-lbcrypt"], check=True)
    return exe


def run_driver(platform, work):
    """Extracts the platform's FMU, runs the driver on its binary; returns (time, outputs, log)."""
    unzipped = work / f"fmu-{platform.name}"
    with zipfile.ZipFile(platform.fmu) as z:
        z.extractall(unzipped)
    md = read_model_description(str(unzipped / "modelDescription.xml"))
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    e = md.defaultExperiment
    exe = compile_driver(platform, work)
    library, resources = unzipped / platform.entry, unzipped / "resources"
    env = dict(os.environ)
    if platform.windows:
        env = wine_env()
        library, resources = windows_path(library), windows_path(resources)
        uri = "file:///" + resources.replace("\\", "/")
    else:
        uri = resources.as_uri()
    args = [str(library), md.guid, uri, e.startTime or "0", e.stopTime, e.stepSize, e.tolerance]
    args += [str(vrs[name]) for name in OUTPUTS]
    done = subprocess.run(platform.runner + [str(exe)] + [str(a) for a in args],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, f"{platform.name} driver failed:\n{done.stderr}\n{done.stdout[-2000:]}"
    rows = [line.split() for line in done.stdout.splitlines() if not line.startswith("#")]
    data = np.array(rows, dtype=float)
    notes = [line for line in done.stdout.splitlines() if line.startswith("#")]
    return data[:, 0], data[:, 1:], notes, done.stderr, md


@pytest.fixture(scope="session")
def runs(work):
    return {name: run_driver(platform, work) for name, platform in PLATFORMS.items()}


def test_the_aarch64_fmu_holds_an_aarch64_library():
    """ELF header: e_machine 183 is EM_AARCH64 (62 would be x86_64)."""
    with zipfile.ZipFile(ARM_FMU) as z:
        header = z.read(PLATFORMS["aarch64-linux"].entry)[:20]
    assert header[:4] == b"\x7fELF" and int.from_bytes(header[18:20], "little") == 183
    with zipfile.ZipFile(MULTI_FMU) as z:
        header = z.read(PLATFORMS["x86_64-linux"].entry)[:20]
    assert int.from_bytes(header[18:20], "little") == 62


# The window of the comparison: the first 2 s, as the accuracy budget of tests/python (conftest.py,
# accuracy_bound) for the same reason (see test_foreign_binary_agrees_with_linux64).
T_CMP = 2.0


@pytest.mark.parametrize("name", FOREIGN)
def test_foreign_binary_agrees_with_linux64(runs, name):
    """The default experiment (10 s, tolerance 1e-4, steps of 1 ms) on a foreign binary against
    the linux64 one, at every communication point of the first T_CMP = 2 s.

    Both binaries run the same code on the same inputs; they differ in compiler (rustup's rustc
    1.95 and Debian's 1.96, each with its LLVM) and libm (glibc x86_64, glibc aarch64, MinGW-w64),
    whose sin/cos/exp results may differ by an ulp. Such rounding differences stay far below what
    the solver resolves at rtol = atol = tol, so the bound is tol x (the output's largest
    magnitude): 3.5e-5 rad for phi, 0.19 N for F_v1 (measured here: about 1e-8 rad and 1e-3 N
    under Wine and QEMU). A wrong C type (a 32-bit read of a size_t), a mis-built model or another
    parameter set differs by the order of the signal itself.

    Later the motion amplifies any perturbation about 30-fold per second (measured between the
    builds: |dphi| 1e-13 rad at 0.5 s, 8e-9 at 2 s, 4e-5 at 4 s, 2e-2 at 8 s, then no more than
    the signal), so from ~4 s on no bound below the signal holds for two correct builds, nor for
    two correct solvers. Beyond T_CMP the runs are checked for what still holds: the same
    communication points, finite outputs, every call fmi2OK (the driver) and the state replay."""
    t_ref, ref, _, _, md = runs["x86_64-linux"]
    t, out, _, _, _ = runs[name]
    e = md.defaultExperiment
    assert np.array_equal(t, t_ref)
    assert len(t) == round(float(e.stopTime) / float(e.stepSize)) + 1
    assert np.all(np.isfinite(out))
    tol = float(e.tolerance)
    window = t <= T_CMP + 1e-9
    for k, output in enumerate(OUTPUTS):
        diff = float(np.max(np.abs(out[window, k] - ref[window, k])))
        bound = tol * float(np.max(np.abs(ref[window, k])))
        print(f"{name} vs x86_64-linux, 0..{T_CMP} s: max |d{output}| = {diff:.3g} (bound {bound:.3g})")
        assert diff <= bound, f"{output}: {diff} > {bound}"


@pytest.mark.parametrize("name", PLATFORMS)
def test_fmu_state_replays_bit_for_bit(runs, name):
    """The driver restored the state of t = 9 s (directly and through serialization) and ran
    the last second again; it checks the replay bit for bit and reports here."""
    _, _, notes, log, _ = runs[name]
    assert any("fmi2SetFMUstate: steps 9001..10000 reproduced bit for bit" in n for n in notes), notes
    assert any("fmi2DeSerializeFMUstate: steps 9001..10000 reproduced" in n for n in notes), notes
    # No warning (status 1) or worse was logged: the resource URI (file:///Z:/... under Wine) was
    # understood and every call went through.
    assert not re.search(r"^\[[1-4]\]", log, re.M), log


def exported_names(dll):
    """The export table of a PE DLL, from objdump's [Ordinal/Name Pointer] Table."""
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)],
                          capture_output=True, text=True, check=True).stdout
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    return set(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", table, re.M))


def test_dll_exports_every_fmi2_function(work):
    """Every function that fmi2Functions.h declares (fmpy's copy: 44) is in the export table."""
    declared = set(re.findall(r"#define\s+(fmi2\w+)\s+fmi2FullName\(",
                              (HEADERS / "fmi2Functions.h").read_text()))
    assert len(declared) == 44
    with zipfile.ZipFile(MULTI_FMU) as z:
        z.extract(PLATFORMS["x86_64-windows"].entry, work / "exports")
    exports = exported_names(work / "exports" / PLATFORMS["x86_64-windows"].entry)
    assert declared - exports == set()


def test_fmpy_validates_and_lists_both_platforms():
    assert validate_fmu(str(MULTI_FMU)) == []
    assert {"linux64", "win64"} <= set(fmpy.supported_platforms(str(MULTI_FMU)))
    assert validate_fmu(str(ARM_FMU)) == []


def test_no_c_long_in_the_library():
    """C `long` is 64 bits on Linux (LP64) and 32 on Windows (LLP64): the FMI 2.0 API has none,
    and a `c_long`/`c_ulong` in the library's source would be one of the two wrong somewhere."""
    sources = [p for d in ("src", "fmi-export/src") for p in (ROOT / d).rglob("*.rs")]
    hits = [f"{p.relative_to(ROOT)}:{i + 1}" for p in sources
            for i, line in enumerate(p.read_text().splitlines())
            if re.search(r"\bc_u?long\b", line)]
    assert hits == []
