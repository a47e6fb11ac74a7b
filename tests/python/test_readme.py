"""The README's Python example runs as written and does what it says."""

import math
import re
import shutil
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def run_block(index: int) -> dict:
    """Execute the README's python block number `index`; its namespace."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) > index, f"README has no python block {index}"
    namespace = {}
    exec(compile(blocks[index], "README.md", "exec"), namespace)
    return namespace


def test_readme_example_runs():
    namespace = run_block(0)
    static = namespace["static"]
    assert abs(static.end_angles[-1, 0] - 2 * math.pi) < 0.01 * 2 * math.pi
    assert abs(static.reaction_moment[-1, 1] + namespace["moment"]) < 1e-6 * namespace["moment"]


def test_readme_dynamics_example_runs():
    namespace = run_block(1)
    res = namespace["res"]
    assert res.time[-1] == 0.2 and res.positions.shape[0] == res.time.shape[0] == 21
    assert abs(res.energy["numerical"][-1]) < 1e-2 * res.energy["external_work"][-1]


def test_readme_actuation_example_runs():
    namespace = run_block(2)
    res = namespace["res"]
    # No external torque: only gravity works, a little, as the bending body settles.
    assert res.energy["active_work"][-1] > 0
    assert abs(res.energy["external_work"][-1]) < 1e-3 * res.energy["active_work"][-1]
    assert namespace["squeeze"](0.1) == 1.2e-3
    assert namespace["turn"].loads[0].program(0.025) == 0.6e-3  # the callable, sampled by the core


def test_readme_design_study_example_runs(tmp_path, monkeypatch):
    # The block reads examples/ and writes runs/ relative to the working directory.
    shutil.copytree(README.parent / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    namespace = run_block(3)
    table = namespace["done"].table
    assert len(table) == 20 and (table["status"] == "ok").all() and (table["lateral_step_per_period"] < 0).all()
    assert (tmp_path / "runs" / "study_coarse" / "heat_map_lateral_step_per_period.png").exists()
    best = namespace["strategy"].result
    assert best.fbest < 0 and 0.2e-3 <= best.xbest[0] <= 1.2e-3 and 0.35 <= best.xbest[1] <= 0.8


def test_readme_control_example_runs(tmp_path, monkeypatch):
    # The block reads examples/ and writes runs/ relative to the working directory.
    shutil.copytree(README.parent / "examples", tmp_path / "examples")
    (tmp_path / "runs").mkdir()
    monkeypatch.chdir(tmp_path)
    namespace = run_block(4)
    problem, result = namespace["problem"], namespace["result"]
    assert problem.size == 16 and namespace["gradient"].shape == (16,)
    assert result.evaluations == 4 and result.value <= namespace["value"]
    assert (tmp_path / "runs" / "control_history.csv").exists()
