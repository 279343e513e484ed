"""A recorded measurement: the command, the tree, the machine, the date and
the values, as a markdown file that docs/ cites (one number per fact)."""

from __future__ import annotations

import datetime
import os
import pathlib
import platform
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def machine() -> str:
    """CPU model, cores and load: enough to tell two machines apart."""
    model = "unknown CPU"
    cpuinfo = pathlib.Path("/proc/cpuinfo")
    if cpuinfo.exists():
        # The first processor's fields; "model name" alone can hide the
        # generation (an EPYC of family 23 is Zen 1/2, of family 25 Zen 3/4).
        fields: dict[str, str] = {}
        for line in cpuinfo.read_text().splitlines():
            if not line.strip():
                break
            key, _, value = line.partition(":")
            fields.setdefault(key.strip(), value.strip())
        model = fields.get("model name", model)
        if "cpu family" in fields:
            model += f" (family {fields['cpu family']}, model {fields.get('model', '?')})"
    load = ", load average {:.1f}".format(os.getloadavg()[0]) if hasattr(os, "getloadavg") else ""
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}{load}"


def tree() -> str:
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()

    dirty = " with uncommitted changes" if git("status", "--porcelain", "--untracked-files=no") else ""
    return f"{git('rev-parse', '--short', 'HEAD')}{dirty}"


def write(path: pathlib.Path, title: str, lines: list[str]) -> None:
    """Writes the record of the measurement whose output is `lines`."""
    script = pathlib.Path(sys.argv[0]).resolve()
    shown = script.relative_to(ROOT).as_posix() if script.is_relative_to(ROOT) else sys.argv[0]
    command = " ".join([shown, *sys.argv[1:]])
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = [f"# {title}: the recorded measurement", "",
            f"- Command: `python3 {command}`",
            f"- Tree: {tree()}",
            f"- Machine: {machine()}",
            f"- Date: {now}", "", "```", *lines, "```", ""]
    path.write_text("\n".join(text))
    print(f"recorded in {path}")
