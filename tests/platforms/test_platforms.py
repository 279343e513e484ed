"""The FMU's foreign binaries, run where they run: win64 under Wine, aarch64 Linux under QEMU.

tests/platforms/run.sh builds the FMUs first (`fmu-build --platforms ...`): the FMI 2.0
multi-platform FMU (binaries/linux64, binaries/win64 and binaries/darwin64), the FMI 2.0 aarch64
one (its binaries/linux64 holds the aarch64 library: FMI 2.0 has one 64-bit Linux folder, see
fmu-build/src/platform.rs) and the FMI 3.0 one with all five (binaries/x86_64-linux,
x86_64-windows, aarch64-linux, aarch64-darwin, x86_64-darwin). The darwin libraries cannot run
here; test_darwin.py checks them statically. For each platform and FMI version a C driver (driver.c for FMI 2.0,
driver3.c for FMI 3.0, both on driver_common.h), compiled for the platform with the FMI headers
fmpy ships, loads the binary, runs the DefaultExperiment and an FMU-state save/restore, and
prints phi, F_v1 and F_v2 after every communication step; the foreign runs must agree with the
x86_64 Linux run of the same FMI version, and the FMI 3.0 runs with the FMI 2.0 ones.
"""

import os
import pathlib
import re
import subprocess
import zipfile
from concurrent.futures import ThreadPoolExecutor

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
# The FMI 3.0 FMU of `fmu-build --platforms all`: binaries/x86_64-linux, x86_64-windows and
# aarch64-linux, the same libraries as the two FMI 2.0 FMUs.
FMI3_FMU = PLATFORMS_DIR / "FibrePendulum-fmi3.fmu"
HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"
HERE = pathlib.Path(__file__).parent
OUTPUTS = ("phi", "F_v1", "F_v2")
AARCH64_SYSROOT = "/usr/aarch64-linux-gnu"


class Platform:
    """One binary to run: a platform's library in the FMU of one FMI version (2 or 3)."""

    def __init__(self, fmi, name, fmi2_fmu, fmi2_folder, extension, compiler, runner, flags):
        self.fmi, self.name = fmi, name
        self.key = f"fmi{fmi}-{name}"
        folder = fmi2_folder if fmi == 2 else name  # FMI 3.0 folders are the platform tuples
        self.fmu = fmi2_fmu if fmi == 2 else FMI3_FMU
        self.entry = f"binaries/{folder}/FibrePendulum.{extension}"
        self.driver = "driver.c" if fmi == 2 else "driver3.c"
        self.compiler, self.runner, self.flags = compiler, runner, list(flags)
        self.windows = extension == "dll"


# Per platform: its FMI 2.0 FMU and folder, the library's extension, the C compiler of the driver,
# what runs the driver, the driver's link flags. Each platform runs in both FMUs.
NATIVE = [
    ("x86_64-linux", MULTI_FMU, "linux64", "so", "cc", [], ["-ldl"]),
    # -static: the driver needs no MinGW runtime DLL beside it under Wine.
    ("x86_64-windows", MULTI_FMU, "win64", "dll", "x86_64-w64-mingw32-gcc-posix", ["wine"],
     ["-static"]),
    ("aarch64-linux", ARM_FMU, "linux64", "so", "aarch64-linux-gnu-gcc",
     ["qemu-aarch64", "-L", AARCH64_SYSROOT], ["-ldl"]),
]
PLATFORMS = {p.key: p for fmi in (2, 3) for p in (Platform(fmi, *row) for row in NATIVE)}
NAMES = [row[0] for row in NATIVE]
FOREIGN = [key for key, p in PLATFORMS.items() if p.name != "x86_64-linux"]
# The ELF e_machine of each Linux platform's library (the Windows one: PE32+ for AMD64).
ELF_MACHINE = {"x86_64-linux": 62, "aarch64-linux": 183}


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    for fmu in (MULTI_FMU, ARM_FMU, FMI3_FMU):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: tests/platforms/run.sh builds it before the tests")
    return tmp_path_factory.mktemp("platforms")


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
    exe = work / f"driver-{platform.key}" / ("driver.exe" if platform.windows else "driver")
    exe.parent.mkdir(exist_ok=True)
    cmd = [platform.compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror",
           f"-I{HEADERS}", str(HERE / platform.driver), "-o", str(exe)] + platform.flags
    subprocess.run(cmd, check=True)
    if platform.windows:
        subprocess.run([platform.compiler, "-shared", "-O2", str(HERE / "bcryptprimitives.c"),
                        "-o", str(exe.parent / "bcryptprimitives.dll"), "-lbcrypt"], check=True)
    return exe


def resource_argument(platform, resources):
    """FMI 2.0: the resource folder's URI (file:///Z:/... under Wine); FMI 3.0: its native path
    with a trailing separator (FMI 3.0, fmi3InstantiateXXX: Z:\\...\\resources\\ under Wine)."""
    if platform.windows:
        path = windows_path(resources)
        return "file:///" + path.replace("\\", "/") if platform.fmi == 2 else path + "\\"
    return resources.as_uri() if platform.fmi == 2 else str(resources) + "/"


def run_driver(platform, work):
    """Extracts the platform's FMU, runs the driver on its binary; returns (time, outputs, notes,
    log, model description, resource argument)."""
    unzipped = work / f"fmu-{platform.key}"
    with zipfile.ZipFile(platform.fmu) as z:
        z.extractall(unzipped)
    # The FMUs ship no resource files, so no resources folder; an importer that extracts the FMU
    # has one to point to all the same. FMI 3.0's instance checks that its path is a directory
    # (and warns if not), so the run shows the DLL understood Z:\...\resources\ under Wine.
    (unzipped / "resources").mkdir(exist_ok=True)
    md = read_model_description(str(unzipped / "modelDescription.xml"))
    assert md.fmiVersion == f"{platform.fmi}.0"
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    e = md.defaultExperiment
    exe = compile_driver(platform, work)
    library = unzipped / platform.entry
    resources = resource_argument(platform, unzipped / "resources")
    env = wine_env() if platform.windows else dict(os.environ)
    if platform.windows:
        library = windows_path(library)
    # fmpy reads FMI 3.0's instantiationToken into .guid too.
    args = [str(library), md.guid, resources, e.startTime or "0", e.stopTime, e.stepSize,
            e.tolerance]
    args += [str(vrs[name]) for name in OUTPUTS]
    done = subprocess.run(platform.runner + [str(exe)] + [str(a) for a in args],
                          capture_output=True, text=True, env=env, timeout=900)
    assert done.returncode == 0, f"{platform.key} driver failed:\n{done.stderr}\n{done.stdout[-2000:]}"
    rows = [line.split() for line in done.stdout.splitlines() if not line.startswith("#")]
    data = np.array(rows, dtype=float)
    notes = [line for line in done.stdout.splitlines() if line.startswith("#")]
    return data[:, 0], data[:, 1:], notes, done.stderr, md, resources


@pytest.fixture(scope="session")
def runs(work):
    """Every platform's run: the Wine runs one after the other (they share one prefix), beside the
    others; each run is a process of its own, so the two threads keep two cores busy."""
    wine = [key for key, platform in PLATFORMS.items() if platform.windows]
    others = [key for key in PLATFORMS if key not in wine]
    with ThreadPoolExecutor(max_workers=2) as pool:
        done = pool.map(lambda keys: {key: run_driver(PLATFORMS[key], work) for key in keys},
                        (wine, others))
        results = {key: run for chain in done for key, run in chain.items()}
    return {key: results[key] for key in PLATFORMS}


@pytest.mark.parametrize("key", PLATFORMS)
def test_each_folder_holds_the_library_of_its_platform(key):
    """ELF e_machine 62 is x86_64 and 183 AArch64; a PE file's COFF machine 0x8664 is AMD64."""
    platform = PLATFORMS[key]
    with zipfile.ZipFile(platform.fmu) as z:
        data = z.read(platform.entry)
    if platform.windows:
        assert data[:2] == b"MZ"
        pe = int.from_bytes(data[0x3C:0x40], "little")
        assert data[pe:pe + 4] == b"PE\0\0" and int.from_bytes(data[pe + 4:pe + 6], "little") == 0x8664
    else:
        assert data[:4] == b"\x7fELF"
        assert int.from_bytes(data[18:20], "little") == ELF_MACHINE[platform.name]


@pytest.mark.parametrize("name", NAMES)
def test_one_library_serves_both_standards(name):
    """The FMI 3.0 FMU's binary of each platform is byte for byte the FMI 2.0 FMU's: one library
    exports the fmi2* and the fmi3* functions (fmu-build packs the same build into both)."""
    fmi2, fmi3 = PLATFORMS[f"fmi2-{name}"], PLATFORMS[f"fmi3-{name}"]
    with zipfile.ZipFile(fmi2.fmu) as z2, zipfile.ZipFile(fmi3.fmu) as z3:
        assert z2.read(fmi2.entry) == z3.read(fmi3.entry)


# The window of the comparison: the first 2 s, as the accuracy budget of tests/python (conftest.py,
# accuracy_bound) for the same reason (see test_foreign_binary_agrees_with_linux64).
T_CMP = 2.0


@pytest.mark.parametrize("key", FOREIGN)
def test_foreign_binary_agrees_with_linux64(runs, key):
    """The default experiment (10 s, tolerance 1e-4, steps of 1 ms) on a foreign binary against
    the x86_64 Linux one of the same FMI version, at every communication point of the first
    T_CMP = 2 s.

    Both binaries run the same code on the same inputs; they differ in compiler (rustup's rustc
    1.95 and Debian's 1.96, each with its LLVM) and libm (glibc x86_64, glibc aarch64, MinGW-w64),
    whose sin/cos/exp results may differ by an ulp. Such rounding differences stay far below what
    the solver resolves at rtol = atol = tol, so the bound is tol x (the output's largest
    magnitude): 3.5e-5 rad for phi, 0.19 N for F_v1 (measured here: about 1e-8 rad and 1e-3 N
    under Wine and QEMU, the same for FMI 2.0 and 3.0: the same libraries, test_fmi3_runs_as_fmi2).
    A wrong C type (a 32-bit read of a size_t), a mis-built model or another parameter set differs
    by the order of the signal itself.

    Later the motion amplifies any perturbation about 30-fold per second (measured between the
    builds: |dphi| 1e-13 rad at 0.5 s, 8e-9 at 2 s, 4e-5 at 4 s, 2e-2 at 8 s, then no more than
    the signal), so from ~4 s on no bound below the signal holds for two correct builds, nor for
    two correct solvers. Beyond T_CMP the runs are checked for what still holds: the same
    communication points, finite outputs, every call OK (the driver) and the state replay."""
    platform = PLATFORMS[key]
    t_ref, ref, _, _, md, _ = runs[f"fmi{platform.fmi}-x86_64-linux"]
    t, out, _, _, _, _ = runs[key]
    e = md.defaultExperiment
    assert np.array_equal(t, t_ref)
    assert len(t) == round(float(e.stopTime) / float(e.stepSize)) + 1
    assert np.all(np.isfinite(out))
    tol = float(e.tolerance)
    window = t <= T_CMP + 1e-9
    for k, output in enumerate(OUTPUTS):
        diff = float(np.max(np.abs(out[window, k] - ref[window, k])))
        bound = tol * float(np.max(np.abs(ref[window, k])))
        print(f"{key} vs x86_64-linux, 0..{T_CMP} s: max |d{output}| = {diff:.3g} (bound {bound:.3g})")
        assert diff <= bound, f"{output}: {diff} > {bound}"


def bits(values):
    return np.ascontiguousarray(values).view(np.uint64)


@pytest.mark.parametrize("name", NAMES)
def test_fmi3_runs_as_fmi2(runs, name):
    """The FMI 3.0 run of each platform's binary equals its FMI 2.0 run bit for bit, over all
    10 s: the same library, whose FMI 3.0 front end is bit-identical to the FMI 2.0 one in
    Co-Simulation (docs/fmi3.md; tests/fmi3/co_simulation.rs over 0.3 s in-process). For
    x86_64-linux this ties the FMI 3.0 runs to the FMI 2.0 reference; for the foreign ones it
    shows that Wine and QEMU are deterministic too. (The drivers print %.17g, which round-trips
    every double; the bits are compared, so -0.0 and 0.0 would differ.)"""
    t2, out2, _, _, _, _ = runs[f"fmi2-{name}"]
    t3, out3, _, _, _, _ = runs[f"fmi3-{name}"]
    assert np.array_equal(bits(t2), bits(t3))
    differ = np.argwhere(bits(out2) != bits(out3))
    assert len(differ) == 0, f"first difference at t = {t2[differ[0][0]]}, {OUTPUTS[differ[0][1]]}"


@pytest.mark.parametrize("key", PLATFORMS)
def test_fmu_state_replays_bit_for_bit(runs, key):
    """The driver restored the state of t = 9 s (directly and through serialization) and ran
    the last second again; it checks the replay bit for bit and reports here."""
    _, _, notes, log, _, resources = runs[key]
    set_state, deserialize = {2: ("fmi2SetFMUstate", "fmi2DeSerializeFMUstate"),
                              3: ("fmi3SetFMUState", "fmi3DeserializeFMUState")}[PLATFORMS[key].fmi]
    assert any(f"{set_state}: steps 9001..10000 reproduced bit for bit" in n for n in notes), notes
    assert any(f"{deserialize}: steps 9001..10000 reproduced" in n for n in notes), notes
    # No warning (status 1) or worse was logged: the resource location (FMI 2.0: file:///Z:/...
    # under Wine; FMI 3.0: Z:\...\) was understood and every call went through.
    assert not re.search(r"^\[[1-4]\]", log, re.M), log
    if PLATFORMS[key].fmi == 3:
        # FMI 3.0 logs only with loggingOn, which driver3 sets: the instance reports the folder.
        assert f"resources {resources})" in log, log


def exported_names(dll):
    """The export table of a PE DLL, from objdump's [Ordinal/Name Pointer] Table."""
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)],
                          capture_output=True, text=True, check=True).stdout
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    return set(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", table, re.M))


@pytest.mark.parametrize("fmi, count", [(2, 44), (3, 75)])
def test_dll_exports_every_function_of_the_standard(work, fmi, count):
    """Every function that fmi<N>Functions.h declares (fmpy's copies: 44 for FMI 2.0, 75 for
    FMI 3.0) is in the export table of the FMU's DLL of that version."""
    header = (HEADERS / f"fmi{fmi}Functions.h").read_text()
    declared = set(re.findall(rf"#define\s+(fmi{fmi}\w+)\s+fmi{fmi}FullName\(", header))
    assert len(declared) == count
    platform = PLATFORMS[f"fmi{fmi}-x86_64-windows"]
    with zipfile.ZipFile(platform.fmu) as z:
        z.extract(platform.entry, work / f"exports-{fmi}")
    exports = exported_names(work / f"exports-{fmi}" / platform.entry)
    assert declared - exports == set()


def test_fmpy_validates_and_lists_the_platforms():
    assert validate_fmu(str(MULTI_FMU)) == []
    assert {"linux64", "win64"} <= set(fmpy.supported_platforms(str(MULTI_FMU)))
    assert validate_fmu(str(ARM_FMU)) == []


def test_fmpy_validates_the_fmi3_fmu_with_its_five_platforms():
    """fmpy 0.3.32's supported_platforms names FMI 3.0 folders in its FMI 2.0 words and knows
    only x86_64-linux (linux64), x86_64-windows (win64), i686-linux, x86-windows and the darwin
    ones: it lists no aarch64-linux even for a folder of that name, so that one is read from the
    archive (fmpy's own loader, on an aarch64 machine, opens binaries/aarch64-linux). The two
    darwin libraries, which nothing here runs, are checked in test_darwin.py."""
    assert validate_fmu(str(FMI3_FMU)) == []
    assert {"linux64", "win64"} <= set(fmpy.supported_platforms(str(FMI3_FMU)))
    with zipfile.ZipFile(FMI3_FMU) as z:
        libraries = {n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}
    darwin = {f"binaries/{arch}-darwin/FibrePendulum.dylib" for arch in ("aarch64", "x86_64")}
    assert libraries == {PLATFORMS[f"fmi3-{name}"].entry for name in NAMES} | darwin


def test_no_c_long_in_the_library():
    """C `long` is 64 bits on Linux (LP64) and 32 on Windows (LLP64): the FMI APIs have none,
    and a `c_long`/`c_ulong` in the library's source would be one of the two wrong somewhere."""
    sources = [p for d in ("src", "fmi-export/src") for p in (ROOT / d).rglob("*.rs")]
    hits = [f"{p.relative_to(ROOT)}:{i + 1}" for p in sources
            for i, line in enumerate(p.read_text().splitlines())
            if re.search(r"\bc_u?long\b", line)]
    assert hits == []
