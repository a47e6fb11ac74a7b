"""The validation page's tables: the rows of docs/validation.toml, their numbers read from the
validation report that the test suite writes (build/validation/report.json; see
tests/python/validation_report.py). A row whose record is missing or failed is a problem the docs
build reports as a warning (an error under ``make docs``'s ``-W``)."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
ROWS = ROOT / "docs/validation.toml"


def report_path() -> Path:
    return Path(os.environ.get("ELASTOSLIDE_VALIDATION_REPORT", ROOT / "build/validation/report.json"))


def load_rows(path: Path = ROWS) -> tuple[list[dict], list[dict]]:
    data = tomllib.loads(path.read_text())
    return data["section"], data["row"]


def load_records(path: Path | None = None) -> dict:
    path = report_path() if path is None else path
    if not path.is_file():
        return {}
    return json.loads(path.read_text())["records"]


def number(x) -> str:
    """A measured or reference number as the page prints it (4 significant digits)."""
    if x is None:
        return "—"
    if x == 0:
        return "0"
    text = f"{x:.4g}"
    mantissa, _, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}" if exponent else mantissa


def tolerance_text(record: dict) -> str:
    relation, tol = record["relation"], number(record["tolerance"])
    return {"below": f"< {tol}", "above": f"> {tol}", "rel": f"{tol} relative", "abs": f"± {tol}"}[relation]


def result_text(record: dict) -> str:
    value = number(record["value"])
    if record["relation"] in ("rel", "abs"):
        return f"{value} (reference {number(record['reference'])})"
    return value


def test_text(test: str) -> str:
    if test.startswith("tests/cpp::"):
        return "`" + test.split("::", 1)[1] + "`"
    path, _, name = test.partition("::")
    return f"`{Path(path).name}::{name.split('[')[0]}`"


def render_section(section: str, rows: list[dict], records: dict) -> tuple[str, list[str]]:
    """The section's table (MyST Markdown) and the problems found (rows without a passing record)."""
    lines = ["| check | reference | tolerance | result | test |", "|---|---|---|---|---|"]
    problems = []
    for row in rows:
        if row["section"] != section:
            continue
        if "records" in row:
            found = [records.get(name) for name in row["records"]]
            for name, record in zip(row["records"], found):
                if record is None:
                    problems.append(f"validation row {name!r}: not in the report {report_path()} (run `make test`)")
                elif not record["passed"]:
                    problems.append(f"validation row {name!r}: the report says it failed its tolerance")
            found = [r for r in found if r is not None]
            tolerances = [tolerance_text(r) for r in found]  # one per result, or one for all
            tolerance = "; ".join(tolerances if len(set(tolerances)) > 1 else tolerances[:1])
            result = "; ".join(result_text(r) for r in found)
            tests = ", ".join(dict.fromkeys(test_text(r["test"]) for r in found))
        else:
            tolerance, result = row["tolerance"], "passes"
            path, _, test = row["asserted_by"].partition("::")
            tests = f"`{Path(path).name}::{test}`" if path.endswith(".py") else f"`{test}`"
        cells = [row["check"], row["reference"], tolerance, result, tests]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n", problems


def render_all(records: dict | None = None) -> tuple[dict[str, str], list[str]]:
    """Section id -> its table, and every problem."""
    sections, rows = load_rows()
    records = load_records() if records is None else records
    out, problems = {}, []
    for section in sections:
        out[section["id"]], found = render_section(section["id"], rows, records)
        problems += found
    return out, problems


def quoted_numbers(markdown: str) -> list[str]:
    """The numbers of a rendered table's tolerance and result columns (for the test)."""
    numbers = []
    for line in markdown.splitlines()[2:]:
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        numbers += re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", cells[2] + " " + cells[3])
    return numbers
