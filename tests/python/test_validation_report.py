"""The validation page cannot go stale: every row of docs/validation.toml has a producing test,
and the page's numbers are the report's.

These tests run last in the session (conftest.py), after every test that records a row, and
read this session's records with the C++ suite's (``make test`` runs ctest first, which writes
build/validation/cpp.jsonl) over the last report.
"""

import json
import re
import sys
from pathlib import Path

import pytest

import validation_report

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "docs/_ext"))

import validation_tables  # noqa: E402

pytestmark = pytest.mark.validation_report


@pytest.fixture(scope="module")
def records():
    merged = dict(validation_report.read_report())
    cpp = validation_report.cpp_records_path()
    if cpp.is_file():
        for line in cpp.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                merged[row["name"]] = row
    merged.update(validation_report._records)
    if not merged:
        pytest.skip("no validation records: run `make test` (ctest records the C++ rows, pytest the Python ones)")
    return merged


@pytest.fixture(scope="module")
def rows():
    return validation_tables.load_rows()[1]


def source_of_test(path: Path, suite: str, name: str) -> str:
    """The source of TEST(suite, name) / TEST_P(suite, name) in `path`, braces matched."""
    text = path.read_text()
    match = re.search(rf"TEST(?:_P|_F)?\(\s*{re.escape(suite)}\s*,\s*{re.escape(name)}\s*\)\s*\{{", text)
    if match is None:
        return ""
    depth, k = 1, match.end()
    while depth and k < len(text):
        depth += {"{": 1, "}": -1}.get(text[k], 0)
        k += 1
    return text[match.start():k]


def source_of_python_test(path: Path, function: str) -> str:
    """The source of the test function `function` in `path` (to the next top-level statement)."""
    text = path.read_text() if path.is_file() else ""
    match = re.search(rf"^def {re.escape(function)}\(", text, flags=re.M)
    if match is None:
        return ""
    following = re.search(r"^(def |class |@)", text[match.end():], flags=re.M)
    return text[match.start():match.end() + (following.start() if following else len(text))]


def producing_test_exists(test: str) -> bool:
    if test.startswith("tests/cpp::"):
        suite, _, name = test.split("::", 1)[1].partition(".")
        suite, name = suite.split("/")[-1], name.split("/")[0]  # parameterized: Instance/Suite.Name/Param
        return any(source_of_test(path, suite, name) for path in (ROOT / "tests/cpp").glob("*.cpp"))
    path, _, function = test.partition("::")
    source = ROOT / path
    return source.is_file() and re.search(rf"def {re.escape(function.split('[')[0])}\(", source.read_text()) is not None


def test_every_row_has_a_producing_test(records, rows):
    problems = []
    for row in rows:
        for name in row.get("records", []):
            record = records.get(name)
            if record is None:
                problems.append(f"{name}: no test recorded it (run `make test`)")
            elif not producing_test_exists(record["test"]):
                problems.append(f"{name}: its test {record['test']} no longer exists")
            elif not record["passed"]:
                problems.append(f"{name}: failed its tolerance")
        if "asserted_by" in row:
            path, _, test = row["asserted_by"].partition("::")
            if path.endswith(".py"):
                body = source_of_python_test(ROOT / path, test)
            else:
                suite, _, name = test.partition(".")
                body = source_of_test(ROOT / path, suite, name)
            if not body:
                problems.append(f"{row['asserted_by']}: no such test")
            elif row["tolerance"] not in body:
                problems.append(f"{row['asserted_by']}: its body does not assert the row's tolerance {row['tolerance']}")
        if ("records" in row) == ("asserted_by" in row):
            problems.append(f"{row['check']!r}: give either records or asserted_by")
    assert problems == []


def test_every_record_is_a_row(records, rows):
    listed = {name for row in rows for name in row.get("records", [])}
    assert sorted(set(records) - listed) == [], "recorded but on no row of docs/validation.toml"


def test_the_tables_quote_the_report(records, rows):
    tables, _ = validation_tables.render_all(records)
    text = "\n".join(tables.values())
    for row in rows:
        line = next(li for li in text.splitlines() if li.startswith("| " + row["check"].replace("|", "\\|") + " |"))
        quoted = validation_tables.quoted_numbers("h\nh\n" + line)
        for name in row.get("records", []):
            record = records.get(name)
            if record is None:
                continue  # test_every_row_has_a_producing_test names it
            for value in (record["value"], record["tolerance"]):
                assert validation_tables.number(value) in quoted, (name, value, line)
            assert float(validation_tables.number(record["value"])) == pytest.approx(record["value"], rel=5e-4)


def test_the_fixture_asserts_its_tolerance(record_validation):
    with pytest.raises(AssertionError, match="fails its tolerance"):
        record_validation("zz.probe", 2.0, tolerance=1.0, relation="below")
    validation_report._records.pop("zz.probe")
    assert validation_report.holds(0.995, 0.01, "rel", 1.0) and not validation_report.holds(0.98, 0.01, "rel", 1.0)
    assert validation_report.holds(3.0, 2.0, "above", None) and not validation_report.holds(2.0, 2.0, "above", None)
