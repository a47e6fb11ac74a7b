"""The public names of ``elastoslide`` (``es.*``): the curated names of ``__all__`` and every
module path the package had, with the names each module defined, import as the kind of
object they were. The lists are those of the package as it was before it was grouped by
area (issue 26); a name that leaves them is a change of the API, not of its layout. Each
former module path is the module of its area now (one module, two names), and the API
reference documents every name of ``__all__``."""

import importlib
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

import elastoslide as es

# es.*: elastoslide.__all__, and the version.
TOP = {
    "class": "ActiveMoment Beam Box CheckpointMismatch ControlProblem EndTorque HalfSpace HexMesh Incline "
             "NeoHookean NodalForce NothingToResume Parameter Peg Results RoughPlane RoundBeam SectionTorque "
             "Simulation SolverError StVenantKirchhoff StaticResult Study Terrain",
    "function": "build_info load_study optimize read_mesh solve_static",
    "module": "programs",
    "value": "__version__",
}

# Every module path elastoslide.<name>, with the public names the module defined (kind -> names).
MODULES = {
    "elastoslide.animation": {"function": "animate_top_view", "value": "GIF_DPI"},
    "elastoslide.arguments": {"function": "real whole word"},
    "elastoslide.cli": {"function": "describe_state draw main plot_case reproduce_paper run_case sweep_study "
                                    "version_line within_run write_summary", "value": "PRESETS REPRODUCE"},
    "elastoslide.config": {"class": "Config ConfigError UnknownKey",
                           "function": "checked guarded load_config make_field make_load make_program matches "
                                       "parse_config read_toml terms whole",
                           "value": "LOADS MATERIALS PROGRAMS REQUIRED SCHEMA WAVE"},
    "elastoslide.config_paths": {"class": "UnknownPath", "function": "child get_path set_path split_path walk",
                                 "value": "PART"},
    "elastoslide.control": {"class": "Problem", "value": "BASES CONTROL PARAMETER TORQUE WAVE WAVE_PARAMETERS"},
    "elastoslide.control_terms": {"class": "Constraint", "function": "constraint number_pair objective_term",
                                  "value": "CONSTRAINT FEASIBILITY_TOLERANCE OBJECTIVE TERMS TERM_KEYS"},
    "elastoslide.derived": {"function": "check_quantity com_step_per_period derived_value mean_com_speed",
                            "value": "AXES QUANTITIES"},
    "elastoslide.distributed": {"function": "dask_client default_workers map_tasks",
                                "value": "DEFAULT_RETRIES THREAD_ENVIRONMENT"},
    "elastoslide.floor": {"class": "RoughPlane", "value": "PATCH_KEYS"},
    "elastoslide.loads": {"class": "ActiveMoment EndTorque NodalForce SectionTorque", "value": "Torque"},
    "elastoslide.mesh": {"class": "Beam HexMesh RoundBeam"},
    "elastoslide.optimization_case": {"function": "draw_history optimize_case write_history_h5"},
    "elastoslide.optimizers": {"class": "HistoryMismatch OptimizationResult", "function": "optimize",
                               "value": "CONSTRAINED_METHODS METHODS"},
    "elastoslide.plots": {"function": "centreline_deflection check_magnify check_results com_displacement "
                                      "contact_sections house_style new_figure output_indices plot_com "
                                      "plot_contact_state plot_energies plot_programs plot_shapes "
                                      "plot_sliding_velocity plot_snapshots plot_trajectory save_figure save_figures "
                                      "section_contact_state section_sliding_speed start_label time_label "
                                      "top_view_figure top_view_outlines",
                          "value": "DPI ENERGY_LABELS LINE_STYLES PROFILE_COUNT PROGRAM_SAMPLES SNAPSHOT_COUNT"},
    "elastoslide.population": {"class": "ConfigProblem Population RunFailed",
                               "function": "evaluate_member evaluate_population"},
    "elastoslide.programs": {"function": "PiecewiseLinear PulseTrain Scaled Sine Sum Trapezoid TravellingWave "
                                         "as_program"},
    "elastoslide.provenance": {"function": "provenance"},
    "elastoslide.results": {"class": "Results ResultsWriter",
                            "value": "CONTACT_STATES ENERGY_KEYS LAYOUT_VERSION READABLE_LAYOUTS STATES STEP_FIELDS"},
    "elastoslide.simulation": {"class": "Simulation", "function": "deferred_sigint landing_tolerance",
                               "value": "DEFAULTS"},
    "elastoslide.specification": {"class": "CheckpointMismatch NothingToResume",
                                  "function": "callable_name check_resume specification", "value": "PARTS SAMPLE_TIMES"},
    "elastoslide.statics": {"class": "StaticResult", "function": "solve_static"},
    "elastoslide.study": {"class": "Parameter Study StudyError", "function": "sample", "value": "DESIGNS ROW_COLUMNS"},
    "elastoslide.study_file": {"function": "load_study parse_study", "value": "PARAMETER STUDY"},
    "elastoslide.study_plots": {"function": "plot_heat_map plot_lines plot_scatter_matrix positions save_study_figures "
                                           "tick", "value": "FAILED"},
    "elastoslide.study_task": {"function": "run_point worker_name"},
    "elastoslide.summary": {"function": "run_summary scalars", "value": "SCALARS"},
    "elastoslide.sweep": {"class": "SweepResult",
                          "function": "execute finished_rows lost_row resume_study run_study totals"},
    "elastoslide.vtk": {"function": "write_vtk"},
}

# The modules that are attributes of es right after `import elastoslide` (es.simulation.DEFAULTS,
# es.results.ResultsWriter: code reaches them so, without importing them).
ATTRIBUTES = ("arguments config config_paths control control_terms derived floor loads mesh optimizers programs "
              "provenance results simulation specification statics study study_file summary").split()


def kind(value) -> str:
    if inspect.ismodule(value):
        return "module"
    if inspect.isclass(value):
        return "class"
    return "function" if callable(value) else "value"


def named(table: dict) -> list:
    return [(name, expected) for expected, names in table.items() for name in names.split()]


def test_all_is_the_listed_names():
    assert sorted(es.__all__) == sorted(name for name, _ in named(TOP) if name != "__version__")


@pytest.mark.parametrize("name, expected", named(TOP))
def test_top_level_name(name, expected):
    assert kind(getattr(es, name)) == expected


@pytest.mark.parametrize("path", sorted(MODULES))
def test_module_path_imports_with_its_names(path):
    module = importlib.import_module(path)
    assert getattr(es, path.rpartition(".")[2]) is module
    for name, expected in named(MODULES[path]):
        assert kind(getattr(module, name, None)) == expected, f"{path}.{name}"


def test_modules_are_attributes_after_import():
    # A fresh interpreter: here the other tests have imported the modules already.
    code = (f"import elastoslide as es, importlib\n"
            f"for name in {ATTRIBUTES!r}:\n"
            f"    assert getattr(es, name) is importlib.import_module('elastoslide.' + name), name\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_former_paths_are_the_modules_of_the_areas():
    from elastoslide._former_paths import FORMER_PATHS

    assert sorted(FORMER_PATHS) == sorted(path.rpartition(".")[2] for path in MODULES
                                          if path not in ("elastoslide.cli", "elastoslide.config",
                                                          "elastoslide.config_paths", "elastoslide.control"))
    for former, now in FORMER_PATHS.items():
        module = importlib.import_module(f"elastoslide.{now}")
        assert importlib.import_module(f"elastoslide.{former}") is module  # one module, two names
        assert module.__name__ == module.__spec__.name == f"elastoslide.{now}"
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("elastoslide.no_such_module")
    with pytest.raises(AttributeError):
        es.no_such_name


def test_api_reference_documents_every_name():
    # docs/api.md documents es.* under those names, area by area.
    text = (Path(__file__).resolve().parents[2] / "docs" / "api.md").read_text()
    documented = set(re.findall(r"^\.\. auto\w+:: elastoslide\.(\w+)$", text, flags=re.M))
    assert set(es.__all__) <= documented
