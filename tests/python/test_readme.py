"""The README's example and the docs pages' examples run as written and do what they say; the
README stays short and its links resolve."""

import math
import re
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
DOCS = ROOT / "docs"


def run_block(index: int, page: Path = README) -> dict:
    """Execute the python block number `index` of `page` (the README or a docs page); its namespace."""
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S)
    assert len(blocks) > index, f"{page.name} has no python block {index}"
    namespace = {}
    exec(compile(blocks[index], page.name, "exec"), namespace)
    return namespace


def test_readme_is_at_most_200_lines_with_the_commands_first():
    text = README.read_text()
    assert len(text.splitlines()) <= 200
    first_block = re.search(r"```sh\n(.*?)```", text, flags=re.S).group(1)
    assert first_block.splitlines()[0].startswith("make demo") and "make test" in first_block.splitlines()[1]


def test_readme_links_resolve():
    links = re.findall(r"\]\(([^)]+)\)", README.read_text())
    relative = [link for link in links if not re.match(r"[a-z]+:", link)]
    assert relative, "the README links into docs/"
    for link in relative:
        target = (ROOT / link.split("#")[0]).resolve()
        assert target.is_file(), f"README link {link!r} does not resolve"


def test_readme_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # it writes run.h5
    namespace = run_block(0)
    res = namespace["res"]
    assert res.time[-1] == 0.2 and res.positions.shape[0] == res.time.shape[0] == 21
    assert abs(res.energy["numerical"][-1]) < 1e-2 * res.energy["external_work"][-1]
    assert res.energy["friction_dissipation"][-1] > 0
    back = namespace["es"].Results.load(tmp_path / "run.h5")
    assert back.time.shape == res.time.shape


def test_getting_started_static_example_runs():
    namespace = run_block(0, DOCS / "getting-started.md")
    static = namespace["static"]
    assert abs(static.end_angles[-1, 0] - 2 * math.pi) < 0.01 * 2 * math.pi
    assert abs(static.reaction_moment[-1, 1] + namespace["moment"]) < 1e-6 * namespace["moment"]


def test_getting_started_dynamics_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # it writes run.h5
    namespace = run_block(1, DOCS / "getting-started.md")
    res = namespace["res"]
    assert res.time[-1] == 0.2 and res.positions.shape[0] == res.time.shape[0] == 21
    assert abs(res.energy["numerical"][-1]) < 1e-2 * res.energy["external_work"][-1]


def test_actuation_example_runs():
    namespace = run_block(0, DOCS / "actuation.md")
    res = namespace["res"]
    # No external torque: only gravity works, a little, as the bending body settles.
    assert res.energy["active_work"][-1] > 0
    assert abs(res.energy["external_work"][-1]) < 1e-3 * res.energy["active_work"][-1]
    assert namespace["squeeze"](0.1) == 1.2e-3
    assert namespace["turn"].loads[0].program(0.025) == 0.6e-3  # the callable, sampled by the core


def test_design_study_example_runs(tmp_path, monkeypatch):
    # The block reads examples/ and writes runs/ relative to the working directory.
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    namespace = run_block(0, DOCS / "studies.md")
    table = namespace["done"].table
    assert len(table) == 20 and (table["status"] == "ok").all() and (table["lateral_step_per_period"] < 0).all()
    assert (tmp_path / "runs" / "study_coarse" / "heat_map_lateral_step_per_period.png").exists()
    best = namespace["strategy"].result
    assert best.fbest < 0 and 0.2e-3 <= best.xbest[0] <= 1.2e-3 and 0.35 <= best.xbest[1] <= 0.8


def test_control_example_runs(tmp_path, monkeypatch):
    # The block reads examples/ and writes runs/ relative to the working directory.
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    (tmp_path / "runs").mkdir()
    monkeypatch.chdir(tmp_path)
    namespace = run_block(0, DOCS / "control.md")
    problem, result = namespace["problem"], namespace["result"]
    assert problem.size == 16 and namespace["gradient"].shape == (16,)
    assert result.evaluations == 4 and result.value <= namespace["value"]
    assert (tmp_path / "runs" / "control_history.csv").exists()
