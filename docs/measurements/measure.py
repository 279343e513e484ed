"""Runs one measurement and writes its record (command, tree, FMU, machine, date, output).

    python3 docs/measurements/measure.py NAME "TITLE" [--note TEXT] -- COMMAND ...

writes docs/measurements/NAME.md with the command's output as it printed it, its wall time
and the CPU time of its processes, and the results fingerprint of target/fmu/FibrePendulum.fmu
(`examples/fingerprint.py --results`: which FMU results the figures are of, whatever its
sources). Run from the repository root after `cargo run --release -p fmu-build` and
`tests/venv`. The pages of docs/ cite these records; re-running the command re-writes one.
"""

from __future__ import annotations

import argparse
import pathlib
import resource
import shlex
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benches"))
import record  # noqa: E402  (benches/record.py: tree, machine, the record's form)


def fingerprint() -> str:
    fmu = ROOT / "target/fmu/FibrePendulum.fmu"
    if not fmu.exists():
        return "no target/fmu/FibrePendulum.fmu"
    out = subprocess.run([str(ROOT / ".venv/bin/python"), "examples/fingerprint.py", "--results", str(fmu)],
                         cwd=ROOT, capture_output=True, text=True).stdout.split()
    return out[out.index("overall") - 1] if "overall" in out else "not computed"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("name")
    ap.add_argument("title")
    ap.add_argument("--note", action="append", default=[], help="a line said about the figures")
    if "--" not in sys.argv:
        ap.error("the command follows --")
    split = sys.argv.index("--")
    a = ap.parse_args(sys.argv[1:split])
    command = sys.argv[split + 1:]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    run = subprocess.run(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if run.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({run.returncode}):\n{run.stdout}")
    lines = [f"$ {shlex.join(command)}", *run.stdout.rstrip().splitlines(),
             f"(wall {wall:.1f} s, CPU {cpu:.1f} s of the command's processes)"]
    path = ROOT / "docs/measurements" / f"{a.name}.md"
    sys.argv[1:] = [shlex.quote(x) for x in sys.argv[1:]]  # the record's command line, as typed
    record.write(path, a.title, lines)
    text = path.read_text().replace(
        "\n- Date:", f"\n- FMU: target/fmu/FibrePendulum.fmu, results fingerprint {fingerprint()}\n- Date:", 1)
    if a.note:
        text = text.rstrip("\n") + "\n\n" + "\n".join(a.note) + "\n"
    path.write_text(text)


if __name__ == "__main__":
    main()
