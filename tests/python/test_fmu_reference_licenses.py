"""What every FMU of the build carries besides the model: its own reference result
(the layered standard org.fmi-standard.fmi-ls-ref) and its licenses.

* extra/org.fmi-standard.fmi-ls-ref/: the manifest as modelica/Reference-FMUs write
  it, naming <model>_out.csv, the default experiment's result that fmu-build
  recorded from the packaged binary. Checked against a fresh fmpy run of the same
  FMU (Co-Simulation at the DefaultExperiment: the FMU is deterministic, so the
  run rounded to the CSV's 9 significant digits is the CSV, digit for digit), and
  against the independent models where they exist: reference_model.py (massless
  fibres) and reference_point_mass.py (the paper's case, 0-0.5 s), the controller
  against its law.
* documentation/licenses/: license.spdx and license.txt list exactly the crates
  that the lock file links into the library (the normal dependencies of the
  model's package, read here from the Cargo.toml files and Cargo.lock, not from
  cargo metadata as fmu-build does), each with the license its Cargo.toml
  declares and its license texts, and Rust's standard library.

~10 s (plus the point-mass reference, shared with test_fmu_point_mass).
"""

from __future__ import annotations

import os
import pathlib
import re
import sys
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from conftest import REPO_ROOT, accuracy_bound

sys.path.insert(0, str(REPO_ROOT / "examples"))
import closed_loop as cl  # noqa: E402
import reference_model as rm  # noqa: E402

FMU_DIR = REPO_ROOT / "target" / "fmu"
# Every FMU tests/run builds, and its model package's directory.
FMUS = {
    "FibrePendulum.fmu": REPO_ROOT,
    "FibrePendulum-fmi3.fmu": REPO_ROOT,
    "FibrePendulum_massless.fmu": REPO_ROOT,
    "PdController.fmu": REPO_ROOT / "examples" / "pd_controller",
}
LS = "extra/org.fmi-standard.fmi-ls-ref"
FMI_LS = "{http://fmi-standard.org/fmi-ls-manifest}"
DIGITS = 9  # fmu-build's reference.rs: significant digits of the CSV


def archive(name: str) -> dict[str, bytes]:
    path = FMU_DIR / name
    if not path.is_file():
        pytest.fail(f"{path} is missing: build the FMUs as tests/run does", pytrace=False)
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def model_identifier(files: dict[str, bytes]) -> str:
    root = ET.fromstring(files["modelDescription.xml"])
    return root.find("CoSimulation").get("modelIdentifier")


def reference_csv(name: str) -> np.ndarray:
    files = archive(name)
    text = files[f"{LS}/{model_identifier(files)}_out.csv"].decode()
    return np.genfromtxt(text.splitlines(), delimiter=",", names=True, deletechars="", dtype=float)


def rounded(x: np.ndarray) -> np.ndarray:
    return np.array([float(f"{v:.{DIGITS - 1}e}") for v in np.ravel(x)]).reshape(np.shape(x))


@pytest.mark.parametrize("name", FMUS)
def test_the_manifest_names_the_csv_as_the_layered_standard_says(name):
    files = archive(name)
    ident = model_identifier(files)
    root = ET.fromstring(files[f"{LS}/fmi-ls-manifest.xml"])
    assert root.tag == "fmiReferences"
    assert root.get(f"{FMI_LS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert root.get(f"{FMI_LS}fmi-ls-version") == "1.0.0-alpha.1"
    assert "default experiment" in root.get(f"{FMI_LS}fmi-ls-description")
    related = root.findall("Related")
    assert [(r.get("type"), r.get("source"), r.get("role")) for r in related] == [("text/csv", f"{ident}_out.csv", "result")]
    assert f"{LS}/{ident}_out.csv" in files


@pytest.mark.parametrize("name", FMUS)
def test_the_csv_is_a_fresh_run_of_the_fmu_digit_for_digit(name):
    """fmpy's Co-Simulation at the DefaultExperiment (its tolerance, its step as the
    communication step) steps exactly as fmu-build's runner (t_k = start + k h);
    the CSV keeps every k-th point, rounded to 9 significant digits."""
    from fmpy import read_model_description, simulate_fmu

    path = FMU_DIR / name
    md = read_model_description(str(path))
    e = md.defaultExperiment
    csv = reference_csv(name)
    columns = csv.dtype.names
    assert columns[0] == "time"
    variables = [v for v in md.modelVariables if v.causality == "output"]
    outputs = [v.name for v in variables]
    res = simulate_fmu(str(path), fmi_type="CoSimulation", relative_tolerance=float(e.tolerance),
                       output_interval=float(e.stepSize), output=outputs)
    every = round((csv["time"][1] - csv["time"][0]) / float(e.stepSize))
    assert every >= 1 and len(csv) == (len(res) - 1) // every + 1 and len(csv) <= 1001
    fresh = res[::every]
    np.testing.assert_array_equal(rounded(fresh["time"]), csv["time"])
    flat = []  # an FMI 3.0 array is one column per element, the FMI 2.0 names with [i]
    for v in variables:
        values = fresh[v.name].reshape(len(fresh), -1)
        if getattr(v, "dimensions", None):
            flat += [(f"{v.name}[{i + 1}]", values[:, i]) for i in range(values.shape[1])]
        else:
            flat.append((v.name, values[:, 0]))
    assert [n for n, _ in flat] == list(columns[1:])
    for column, values in flat:
        np.testing.assert_array_equal(rounded(values), csv[column], err_msg=column)


def test_the_fmi3_fmu_carries_the_fmi2_fmus_result():
    """The same library in both FMUs, so the same run (the fresh FMI 3.0 run above
    checks it through the FMI 3.0 API)."""
    two, three = archive("FibrePendulum.fmu"), archive("FibrePendulum-fmi3.fmu")
    name = f"{LS}/FibrePendulum_out.csv"
    assert two[name] == three[name]


def test_the_massless_csv_is_the_independent_model():
    """reference_model.simulate (scipy DOP853 at 1e-10, the switches located) over
    0-2 s against the FMU at its default tolerance 1e-4: phi within conftest's
    accuracy_bound(1e-4) = 5e-3 rad, the forces within that times k_v d ~ 1e4 N/rad."""
    csv = reference_csv("FibrePendulum_massless.fmu")
    head = csv[csv["time"] <= 2.0 + 1e-12]
    want = rm.simulate(head["time"], rm.Params())
    assert np.max(np.abs(head["phi"])) > 0.05  # it oscillates
    assert np.max(np.abs(head["phi"] - want["phi"])) < accuracy_bound(1e-4)
    for force in ("F_v1", "F_v2"):
        assert np.max(np.abs(head[force] - want[force])) < 1e4 * accuracy_bound(1e-4)


def test_the_point_mass_csv_is_the_independent_model(point_mass_reference):
    """The paper's case against reference_point_mass.py over 0-0.5 s (where it
    converges): test_fmu_point_mass's bounds at tolerance 1e-4 (5e-3 rad, 100 N)."""
    csv = reference_csv("FibrePendulum.fmu")
    want = point_mass_reference
    head = csv[csv["time"] <= want.t[-1] + 1e-12]
    k = np.round(head["time"] / (want.t[1] - want.t[0])).astype(int)
    assert len(head) == 51 and np.max(np.abs(want.t[k] - head["time"])) < 1e-9
    assert np.max(np.abs(head["phi"] - want.phi[k])) < 5e-3
    for force in ("F_v1", "F_v2"):
        assert np.max(np.abs(head[force] - getattr(want, force)[k])) < 100.0


def test_the_controller_csv_is_its_law_at_the_start_inputs():
    """Its default experiment sets no input: the command is the law of the start
    values (phi = omega = 0), exactly."""
    from fmpy import read_model_description

    md = read_model_description(str(FMU_DIR / "PdController.fmu"))
    start = {v.name: float(v.start) for v in md.modelVariables if v.start}
    law = cl.Gains(kp=start["Kp"], kd=start["Kd"], x_max=start["x_max"])
    csv = reference_csv("PdController.fmu")
    assert csv["time"][-1] == pytest.approx(float(md.defaultExperiment.stopTime))
    np.testing.assert_array_equal(csv["x"], law.command(start["phi"], start["omega"]))


# ---------------------------------------------------------------------------
# licenses


def lock_packages() -> dict[str, dict]:
    lock = tomllib.loads((REPO_ROOT / "Cargo.lock").read_text())
    return {p["name"]: p for p in lock["package"]}


def linked_crates(package_dir: pathlib.Path) -> dict[str, str]:
    """name -> version of the crates linked into the library of the package in
    package_dir on x86_64 Linux: its [dependencies] (and those of
    cfg(unix)/linux targets), then, for path crates, theirs, for registry crates
    their dependencies in the lock (no dev-dependencies are locked for them)."""
    lock = lock_packages()
    found: dict[str, str] = {}
    todo = [(package_dir, None)]
    while todo:
        directory, name = todo.pop()
        if directory is not None:
            manifest = tomllib.loads((directory / "Cargo.toml").read_text())
            name = manifest["package"]["name"]
            deps = dict(manifest.get("dependencies", {}))
            for target, table in manifest.get("target", {}).items():
                if any(k in target for k in ("unix", "linux", "x86_64")) and "not(" not in target:
                    deps.update(table.get("dependencies", {}))
            found[name] = lock[name]["version"]
            for dep, spec in deps.items():
                if isinstance(spec, dict) and spec.get("optional"):
                    continue
                if isinstance(spec, dict) and "path" in spec:
                    todo.append(((directory / spec["path"]).resolve(), None))
                else:
                    todo.append((None, dep))
        elif name not in found:
            found[name] = lock[name]["version"]
            for dep in lock[name].get("dependencies", []):
                todo.append((None, dep.split(" ")[0]))
    return found


def listed(files: dict[str, bytes]) -> dict[str, tuple[str, str, list[str]]]:
    text = files["documentation/licenses/license.txt"].decode()
    entries = re.findall(r"^(\S+) (\S+)\n  license: (.+)\n  texts: (.+)$", text, re.M)
    return {name: (version, expression, texts.split()) for name, version, expression, texts in entries}


@pytest.mark.parametrize("name", FMUS)
def test_the_licenses_cover_every_crate_the_lock_file_links(name):
    files = archive(name)
    entries = listed(files)
    crates = linked_crates(FMUS[name])
    assert {n: v for n, (v, _, _) in entries.items()} == crates
    spdx = files["documentation/licenses/license.spdx"].decode().strip()
    for crate, (version, expression, texts) in entries.items():
        assert expression == declared_license(crate, version), crate
        assert f"({expression})" in spdx or expression == spdx or f" {expression}" in spdx, crate
        assert texts, crate
        for text in texts:
            body = files[f"documentation/licenses/{text}"].decode(errors="replace")
            assert re.search(r"Permission is hereby granted|Apache License|Redistribution and use", body), text
    std = re.search(r"^Rust standard library \((.+)\)\n  license: .+\n  texts: (\S+)$",
                    files["documentation/licenses/license.txt"].decode(), re.M)
    assert std, "Rust's standard library is listed"
    assert b"Rust Standard Library" in files[f"documentation/licenses/{std.group(2)}"]
    assert "Apache-2.0 OR MIT" in spdx


def declared_license(crate: str, version: str) -> str:
    """The license field of the crate's Cargo.toml: a workspace member's (or the
    workspace's, if inherited), else the registry source's."""
    members = {tomllib.loads(p.read_text())["package"]["name"]: p
               for p in [REPO_ROOT / "Cargo.toml", *REPO_ROOT.glob("*/Cargo.toml"), *REPO_ROOT.glob("examples/*/Cargo.toml")]
               if "package" in tomllib.loads(p.read_text())}
    if crate in members:
        license = tomllib.loads(members[crate].read_text())["package"]["license"]
        if isinstance(license, dict):  # license.workspace = true
            license = tomllib.loads((REPO_ROOT / "Cargo.toml").read_text())["workspace"]["package"]["license"]
        return license
    cargo_home = pathlib.Path(os.environ.get("CARGO_HOME") or pathlib.Path.home() / ".cargo")
    sources = sorted(cargo_home.glob(f"registry/src/*/{crate}-{version}/Cargo.toml"))
    assert sources, f"{crate} {version} is not in {cargo_home}/registry"
    return tomllib.loads(sources[0].read_text())["package"]["license"]


def test_a_crate_added_to_the_library_would_be_missed():
    """The check above is not vacuous: the lock's closure for the pendulum holds
    libc (a registry crate) and fmi-export (a path crate), and dropping one from
    the FMU's list fails the comparison."""
    crates = linked_crates(REPO_ROOT)
    assert {"fibre-pendulum", "fmi-export", "libc"} <= set(crates)
    entries = listed(archive("FibrePendulum.fmu"))
    entries.pop("libc")
    assert {n: v for n, (v, _, _) in entries.items()} != crates
