"""The validation report: every number the docs' validation page quotes is recorded here by
the test that asserts it.

A test marked ``@pytest.mark.validation`` takes the ``record_validation`` fixture and calls
``record_validation(name, value, tolerance=..., reference=..., relation=...)``: the fixture
asserts the tolerance (a row cannot quote a tolerance its test does not assert) and records the
row. At the end of the session the records are merged, by name, into
``build/validation/report.json`` (``ELASTOSLIDE_VALIDATION_REPORT`` overrides the path), together
with the C++ suite's records, which ``tests/cpp/validation_record.hpp`` appends to
``build/validation/cpp.jsonl`` during ``ctest``. ``docs/_ext/generated_tables.py`` renders the
page's tables from that file; ``test_validation_report.py`` checks that every row of
``docs/validation.toml`` has a producing test.

Relations (``value`` the measured number):

- ``"below"``: ``value < tolerance`` (an error measure against its bound);
- ``"above"``: ``value > tolerance``;
- ``"rel"``: ``|value - reference| <= tolerance |reference|``;
- ``"abs"``: ``|value - reference| <= tolerance``.
"""

from __future__ import annotations

import json
import math
import numbers
import os
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RELATIONS = ("below", "above", "rel", "abs")
_records: dict[str, dict] = {}


def report_path() -> Path:
    return Path(os.environ.get("ELASTOSLIDE_VALIDATION_REPORT", ROOT / "build/validation/report.json"))


def cpp_records_path() -> Path:
    return report_path().with_name("cpp.jsonl")


def holds(value: float, tolerance: float, relation: str, reference) -> bool:
    """Whether a record meets its tolerance (the one rule, shared with the C++ helper)."""
    if not math.isfinite(value):
        return False
    if relation == "below":
        return value < tolerance
    if relation == "above":
        return value > tolerance
    if relation == "rel":
        return abs(value - reference) <= tolerance * abs(reference)
    return abs(value - reference) <= tolerance


def make_record(name: str, value, tolerance, reference, relation: str, unit: str, test: str) -> dict:
    if relation not in RELATIONS:
        raise ValueError(f"relation must be one of {RELATIONS}, got {relation!r}")
    if relation in ("rel", "abs"):
        if not isinstance(reference, numbers.Real):
            raise ValueError(f"{name}: relation {relation!r} needs a numeric reference, got {reference!r}")
        reference = float(reference)
    value = float(value)
    return {"name": name, "value": value, "tolerance": float(tolerance), "reference": reference,
            "relation": relation, "unit": unit, "test": test,
            "passed": bool(holds(value, float(tolerance), relation, reference)),
            "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


@pytest.fixture
def record_validation(request):
    """``record(name, value, *, tolerance, reference=None, relation="below", unit="")``: assert the
    row's tolerance and record it for the validation page (see the module docstring)."""

    def record(name, value, *, tolerance, reference=None, relation="below", unit=""):
        row = make_record(name, value, tolerance, reference, relation, unit, request.node.nodeid)
        _records[name] = row
        assert row["passed"], (f"validation row {name!r}: {row['value']:.6g} fails its tolerance "
                               f"({relation} {tolerance:g}, reference {reference!r})")
        return row["value"]

    return record


record_fixture = record_validation


def read_report(path: Path | None = None) -> dict:
    path = report_path() if path is None else path
    if not path.is_file():
        return {}
    return json.loads(path.read_text()).get("records", {})


def write_report() -> None:
    """Merge this session's records and the C++ suite's into the report (by name)."""
    cpp = cpp_records_path()
    if not _records and not cpp.is_file():
        return
    records = read_report()
    if cpp.is_file():
        for line in cpp.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                records[row["name"]] = row
    records.update(_records)
    path = report_path()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"records": dict(sorted(records.items()))}, indent=1) + "\n")
