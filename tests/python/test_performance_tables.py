"""docs/performance.md's tables come from the bench's report (docs/_ext/performance_tables.py):
every section of the committed bench/results.json renders and quotes the report's numbers."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def load_tables():
    spec = importlib.util.spec_from_file_location("performance_tables", ROOT / "docs/_ext/performance_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_performance_page_renders_every_section_of_the_report():
    tables_module = load_tables()
    report = json.loads((ROOT / "bench/results.json").read_text())
    tables = tables_module.render_all(report)
    for name, text in tables.items():
        if tables_module.SECTIONS[name] in report:
            assert "has no" not in text, (name, text)
        else:
            assert "run `make bench`" in text
    assert tables_module.n(report["B1"]["wall_seconds"]) in tables["runs"]
    for case in report.get("workloads", {}).get("cases", []):
        assert f"| {case['name']} |" in tables["workloads"]
