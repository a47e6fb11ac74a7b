"""Shared fixtures: one local Dask cluster of 2 single-threaded worker processes for the
tests of design studies and populations (started once, ~1 s); SIGINT raising
KeyboardInterrupt (Ctrl-C tests); and ``record_validation``, which asserts a validation
row's tolerance and records its number for the docs."""

import signal

import pytest

from validation_report import record_fixture, write_report

record_validation = record_fixture


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "validation: produces rows of the docs' validation page through the record_validation "
                   "fixture (its number lands in build/validation/report.json)")
    config.addinivalue_line("markers", "validation_report: checks of the validation report, run last")


def pytest_collection_modifyitems(session, config, items):
    # The report's checks (test_validation_report.py) after every test that records a row.
    items.sort(key=lambda item: item.get_closest_marker("validation_report") is not None)


def pytest_sessionfinish(session, exitstatus):
    write_report()


@pytest.fixture
def sigint_raises():
    """SIGINT raising KeyboardInterrupt for the test: Python installs that handler only if
    it did not start with SIGINT ignored (as a background job of a shell script does)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.fixture(scope="session")
def dask_cluster():
    from elastoslide.studies.distributed import dask_client

    with dask_client(workers=2) as client:
        yield client


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


@pytest.fixture
def write_problem():
    """A writer of a control problem's specification (a dict) as a TOML file: (path, spec) -> path."""

    def write(path, spec):
        lines = []
        for table in ("body", "material", "floor", "run"):
            lines.append(f"[{table}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in spec[table].items()]
        lines.append("[control]")
        control = spec["control"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in control.items() if not isinstance(v, list)]
        for key in ("torques", "waves", "objective", "constraints"):
            for entry in control.get(key, []):
                lines.append(f"[[control.{key}]]")
                lines += [f"{k} = {_toml_value(v)}" for k, v in entry.items()]
        path.write_text("\n".join(lines) + "\n")
        return path

    return write
