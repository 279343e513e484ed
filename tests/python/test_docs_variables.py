"""The variable table of docs/model.md matches modelDescription.xml (names,
causality, units and start values), so the documentation cannot drift from the
interface."""

from __future__ import annotations

import pathlib
import re
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "model.md"


def xml_variables() -> dict:
    root = ET.parse(ROOT / "modelDescription" / "modelDescription.xml").getroot()
    out = {}
    # The scalars of the interface source that the FMI 2.0 FMU declares (its arrays and the
    # variables of the FMI 3.0 description only are documented in docs/fmi3.md).
    for v in root.find("ModelVariables").findall("ScalarVariable"):
        if v.get("only") == "fmi3":
            continue
        t = v[0]
        unit = t.get("unit", "") if t.tag == "Real" else f"({t.tag})"
        out[v.get("name")] = (v.get("causality"), unit, t.get("start", ""))
    return out


def documented_rows() -> dict:
    rows = {}
    for line in DOC.read_text(encoding="utf-8").splitlines():
        m = re.match(r"^\| `([^`]+)`(?:, `[^`]+`)*(?: , i = 1..10| *[^|]*)? \| ([^|]+) \| ([^|]*) \| ([^|]*) \|", line)
        if m:
            causality = m.group(2).split(" (")[0].strip()
            rows[m.group(1)] = (causality, m.group(3).strip(), m.group(4).strip())
    return rows


def test_every_scalar_variable_is_documented_as_declared():
    xml, rows = xml_variables(), documented_rows()
    assert rows, f"no variable table found in {DOC}"
    for name, declared in xml.items():
        key = "fibre1.x[i]" if name.startswith("fibre") else name
        assert key in rows, f"{name} missing from the table in {DOC}"
        if key == name:
            assert rows[name] == declared, f"{name}: docs/model.md {rows[name]} vs XML {declared}"
    assert set(rows) - {"fibre1.x[i]"} <= set(xml), "docs/model.md documents variables the FMU lacks"
