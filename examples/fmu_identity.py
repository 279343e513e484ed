"""The identity of an FMU: which sources built it and which binary it carries.

    sources_sha256  SHA-256 over (path, content) of every file that builds the
                    FMU (``SOURCE_PATHS`` below, walked in sorted order, build
                    output and caches left out)
    binary_sha256   SHA-256 of the shared library inside the .fmu
                    (``binaries/<platform>/*.so|dll|dylib``; the zip itself
                    carries timestamps)

The sources hash says what the FMU computes; the binary hash differs also
with the build directory and the toolchain (the library embeds paths), so a
fresh clone elsewhere has another binary hash for the same sources.  The
verification data record both (``docs/verification/data/fmu_identity.json``);
``verification_report.py --check`` compares them with the current tree and
FMU and, where they differ, re-runs spot points (``paper_spot.py``).
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import zipfile
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
IDENTITY_JSON = "fmu_identity.json"

#: Files and directories whose content builds the FMU (relative to the repo
#: root), the FMI layer (fmi-export/), the generator of the Rust interface (fmi-codegen/), the
#: build script's modules (build/: the FMI 3.0 description, the icon) and the FMU's prose (fmu/).
SOURCE_PATHS = (
    "Cargo.toml", "Cargo.lock", "build.rs", "build", "src", "modelDescription", "fmu", "fmu-build", "fmi-export",
    "fmi-codegen"
)
_SKIP_DIRS = {"target", "__pycache__", ".git"}
_LIB_SUFFIXES = (".so", ".dll", ".dylib")


class IdentityError(Exception):
    """Data of one FMU would be mixed with another's, or their FMU is unknown."""


def source_files(root: Path = REPO_ROOT) -> list[Path]:
    """The files of SOURCE_PATHS under ``root``, sorted by relative path."""
    out = []
    for rel in SOURCE_PATHS:
        p = root / rel
        if p.is_file():
            out.append(p)
        elif p.is_dir():
            out.extend(
                f for f in p.rglob("*") if f.is_file() and not _SKIP_DIRS.intersection(f.relative_to(root).parts)
            )
    return sorted(out, key=lambda f: f.relative_to(root).as_posix())


def sources_sha256(root: Path = REPO_ROOT) -> str:
    """SHA-256 over the relative path and content of every source file."""
    h = hashlib.sha256()
    for f in source_files(root):
        data = f.read_bytes()
        h.update(f.relative_to(root).as_posix().encode() + b"\0")
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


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


def identity(fmu: Path, root: Path = REPO_ROOT) -> dict:
    """The identity of ``fmu`` built from the tree at ``root``."""
    return {
        "sources_sha256": sources_sha256(root),
        "binary_sha256": binary_sha256(fmu),
        "source_paths": list(SOURCE_PATHS),
        "git_commit": git_commit(root),
    }


def differences(recorded: dict, current: dict) -> list[str]:
    """Which of the two hashes differ ('sources', 'binary'), empty if none."""
    return [k for k in ("sources", "binary") if recorded.get(f"{k}_sha256") != current.get(f"{k}_sha256")]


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
            f"{data_dir} was made by another FMU ({' and '.join(diff)} hash differ from {fmu}): adding runs of this "
            "FMU would mix two FMUs' results; delete the directory's files to regenerate everything"
        )
    return recorded
