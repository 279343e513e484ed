"""The README's variable table matches modelDescription.xml (names, causality,
units and start values), so the documentation cannot drift from the interface."""

from __future__ import annotations

import pathlib
import re
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]


def xml_variables() -> dict:
    root = ET.parse(ROOT / "modelDescription" / "modelDescription.xml").getroot()
    out = {}
    for v in root.find("ModelVariables"):
        t = v[0]
        unit = t.get("unit", "") if t.tag == "Real" else f"({t.tag})"
        out[v.get("name")] = (v.get("causality"), unit, t.get("start", ""))
    return out


def readme_rows() -> dict:
    rows = {}
    for line in (ROOT / "README.md").read_text().splitlines():
        m = re.match(r"^\| `([^`]+)`(?:, `[^`]+`)*(?: , i = 1..10| *[^|]*)? \| ([^|]+) \| ([^|]*) \| ([^|]*) \|", line)
        if m:
            causality = m.group(2).split(" (")[0].strip()
            rows[m.group(1)] = (causality, m.group(3).strip(), m.group(4).strip())
    return rows


def test_every_scalar_variable_is_documented_as_declared():
    xml, rows = xml_variables(), readme_rows()
    for name, declared in xml.items():
        key = "fibre1.x[i]" if name.startswith("fibre") else name
        assert key in rows, f"{name} missing from the README table"
        if key == name:
            assert rows[name] == declared, f"{name}: README {rows[name]} vs XML {declared}"
    assert set(rows) - {"fibre1.x[i]"} <= set(xml), "README documents variables the FMU lacks"
