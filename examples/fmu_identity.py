"""The identity of an FMU: what it computes, and which binary it is.

    results_sha256  the results fingerprint (``fingerprint.results_fingerprint``):
                    SHA-256 over the outputs and calculated parameters of a
                    few short runs, and whether a not representable
                    parameter set is refused; ``results_cases`` holds one
                    hash per case
    binary_sha256   SHA-256 of the shared library inside the .fmu
                    (``binaries/<platform>/*.so|dll|dylib``; the zip itself
                    carries timestamps), for the reader
    git_commit      HEAD of the tree the FMU was built in, for the reader

Two FMUs are the same for the verification data when their results
fingerprints are equal: a test-only change, a reworded message, a comment
or a refactoring that keeps every result bit for bit changes the sources
(and often the library) but not the results.  The library hash and the
commit say which FMU made the data; they are not compared (the library
differs also with the build directory and the toolchain).  The verification
data record the identity (``docs/verification/data/fmu_identity.json``);
``verification_report.py --check`` compares its results fingerprint with the
current FMU's and, only where they differ, re-runs spot points
(``paper_spot.py``).
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
import zipfile
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
IDENTITY_JSON = "fmu_identity.json"
_LIB_SUFFIXES = (".so", ".dll", ".dylib")
#: results fingerprints computed in this process, by (library hash, cases):
#: one library computes the same results (the runs are deterministic).
_RESULTS_MEMO: dict[tuple[str, str], dict] = {}


class IdentityError(Exception):
    """Data of one FMU would be mixed with another's, or their FMU is unknown."""


def binary_sha256(fmu: Path) -> str:
    """SHA-256 of the shared library(ies) inside the .fmu (sorted by name)."""
    h = hashlib.sha256()
    with zipfile.ZipFile(fmu) as z:
        libs = sorted(n for n in z.namelist() if n.startswith("binaries/") and n.endswith(_LIB_SUFFIXES))
        if not libs:
            raise ValueError(f"{fmu}: no shared library under binaries/")
        for name in libs:
            h.update(name.encode() + b"\0")
            h.update(z.read(name))
    return h.hexdigest()


def git_commit(root: Path = REPO_ROOT) -> str | None:
    """HEAD of the repository, for the reader (not part of the comparison)."""
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout.strip()


def results(fmu: Path, binary: str | None = None) -> dict:
    """The results fingerprint of ``fmu`` (computed once per library and process)."""
    if str(Path(__file__).resolve().parent) not in sys.path:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
    import fingerprint  # sibling module: needs fmpy, which the data's makers use anyway

    key = (binary or binary_sha256(fmu), repr(fingerprint.RESULT_CASES))
    if key not in _RESULTS_MEMO:
        _RESULTS_MEMO[key] = fingerprint.results_fingerprint(fmu)
    return _RESULTS_MEMO[key]


def identity(fmu: Path, root: Path = REPO_ROOT) -> dict:
    """The identity of ``fmu`` built in the tree at ``root``."""
    binary = binary_sha256(fmu)
    res = results(fmu, binary)
    return {
        "results_sha256": res["sha256"],
        "results_cases": res["cases"],
        "results_version": res["version"],
        "binary_sha256": binary,
        "git_commit": git_commit(root),
    }


def differences(recorded: dict, current: dict) -> list[str]:
    """The cases whose results differ (all of them when ``recorded`` has no
    results fingerprint or one of another definition), empty if none."""
    if recorded.get("results_sha256") == current["results_sha256"]:
        return []
    old = recorded.get("results_cases")
    if not old or recorded.get("results_version") != current.get("results_version"):
        return ["results (not recorded)" if not old else "results (another fingerprint version)"]
    cases = sorted(n for n in set(old) | set(current["results_cases"]) if old.get(n) != current["results_cases"].get(n))
    return cases or ["results"]


def load(data_dir: Path) -> dict | None:
    path = data_dir / IDENTITY_JSON
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else None


def record(data_dir: Path, fmu: Path) -> dict:
    """Write the identity of ``fmu`` to ``data_dir`` when the directory holds
    no data yet, or check that the data there were made by the same FMU
    (resuming an interrupted computation).  Raises IdentityError when data
    of another FMU would be mixed with this one's."""
    current = identity(fmu)
    recorded = load(data_dir)
    if recorded is None:
        stale = [p.name for p in data_dir.glob("*") if p.is_file()] if data_dir.is_dir() else []
        if stale:
            raise IdentityError(
                f"{data_dir} holds data ({', '.join(sorted(stale))}) but no {IDENTITY_JSON}: the FMU that made "
                "them is unknown; delete them to regenerate everything with this FMU"
            )
        data_dir.mkdir(parents=True, exist_ok=True)
        (data_dir / IDENTITY_JSON).write_text(json.dumps(current, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        return current
    diff = differences(recorded, current)
    if diff:
        raise IdentityError(
            f"{data_dir} was made by another FMU (its results differ from {fmu}'s: {', '.join(diff)}): adding runs of this "
            "FMU would mix two FMUs' results; delete the directory's files to regenerate everything"
        )
    return recorded
