"""Command line: ``elastoslide run CONFIG --out DIR``, ``elastoslide reproduce --out DIR``,
``elastoslide plot DIR``, ``elastoslide sweep STUDY --out DIR`` (a design study on Dask,
see :mod:`elastoslide.studies.sweep`), ``elastoslide optimize PROBLEM --out DIR`` (a control problem,
see :mod:`elastoslide.control.optimization_case`).

Exit codes: 0 done, 1 a solver failure, 2 bad input (a configuration, a file), 130
interrupted (Ctrl-C; what was computed is kept and plotted).

A run directory holds ``config.toml`` (the configuration run), ``results.h5`` (written
output by output during the run), the figures (PNG), ``top_view.gif``, ``vtk/``
(ParaView series) and ``summary.json`` (what the run did, in numbers).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

from ._core import SolverError, __version__, build_info
from .config import ConfigError, load_config
from .control.optimizers import METHODS
from .output.results import Results
from .output.summary import run_summary

PRESETS = Path(__file__).parent / "presets"
# The paper's Program I and Program II under both readings of "M1 = M2" (equal moment
# vectors: the preset; equal bending moments: the sign study).
REPRODUCE = ("paper_program_I", "paper_program_II", "paper_program_II_bending")


def version_line() -> str:
    """``elastoslide --version``: the version and the core's build."""
    b = build_info()
    return (f"elastoslide {__version__} (core: {b['compiler']}, {b['build_type']}, {b['isa_baseline']}; "
            f"hex8 kernels for {', '.join(b['kernel_isas'])}, running {b['kernel_isa']})")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="elastoslide", description=__doc__.split("\n\n")[0])
    parser.add_argument("--version", action="version", version=version_line())
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a TOML configuration")
    run.add_argument("config", type=Path, help="configuration file (see examples/*.toml)")
    run.add_argument("--out", type=Path, required=True, help="run directory (created)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    reproduce = commands.add_parser("reproduce", help="the paper's Programs I and II and the M1 = M2 sign study")
    reproduce.add_argument("--out", type=Path, required=True, help="directory of the run directories (created)")
    reproduce.add_argument("--quiet", action="store_true", help="no progress bar")
    plot = commands.add_parser("plot", help="redraw the figures of a run directory")
    plot.add_argument("directory", type=Path)
    plot.add_argument("--3d", dest="three_d", action="store_true",
                      help="also the 3D views: view_3d.png, view_3d_stress.png, view_3d_contact_state.png, view_3d.gif")
    optimize = commands.add_parser("optimize", help="optimize a control problem (see examples/control_*.toml)")
    optimize.add_argument("problem", type=Path, help="problem file: a run configuration with a [control] table")
    optimize.add_argument("--out", type=Path, required=True, help="optimization directory (created)")
    optimize.add_argument("--method", choices=METHODS, help="default: the problem's")
    optimize.add_argument("--max-evaluations", type=int, help="runs at most (default: the problem's)")
    optimize.add_argument("--resume", action="store_true", help="continue from DIR/history.csv")
    optimize.add_argument("--quiet", action="store_true", help="no progress bar")
    sweep = commands.add_parser("sweep", help="run a design study on Dask (a local cluster or --scheduler)")
    sweep.add_argument("study", type=Path, nargs="?", help="study file (see examples/study_program_II.toml)")
    sweep.add_argument("--out", type=Path, help="study directory (created)")
    sweep.add_argument("--resume", type=Path, metavar="DIR", help="continue the study in DIR")
    sweep.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: a local cluster)")
    sweep.add_argument("--workers", type=int, help="local cluster: worker processes (default: one per core)")
    sweep.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.command == "sweep" and (args.resume is None) == (args.study is None or args.out is None):
        parser.error("sweep takes STUDY --out DIR, or --resume DIR")
    try:
        if args.command == "run":
            run_case(args.config, args.out, progress=not args.quiet)
        elif args.command == "reproduce":
            reproduce_paper(args.out, progress=not args.quiet)
        elif args.command == "sweep":
            return sweep_study(args)
        elif args.command == "optimize":
            from .control.optimization_case import optimize_case

            optimize_case(args.problem, args.out, args.method, args.max_evaluations, args.resume, not args.quiet)
        else:
            plot_case(args.directory, three_d=args.three_d)
    except (ConfigError, ValueError, OSError) as error:
        print(f"elastoslide: error: {error}", file=sys.stderr)
        return 2
    except SolverError as error:
        print(f"elastoslide: the solver failed: {error} (results up to t = {error.time:g} s are kept)",
              file=sys.stderr)
        return 1
    except KeyboardInterrupt as interrupt:
        kept = getattr(interrupt, "results", None)
        where = f": results up to t = {kept.time[-1]:g} s are kept" if kept is not None and len(kept.time) else ""
        print(f"elastoslide: interrupted (Ctrl-C){where}", file=sys.stderr)
        return 130
    return 0


def run_case(config_path, out, progress: bool = True) -> Results:
    """Run one configuration into the directory `out`: results, figures, GIF, VTK, summary.

    On a failure during the run (SolverError, or a ValueError from a load callable) or
    Ctrl-C (KeyboardInterrupt) the results computed so far stay in ``results.h5`` and
    their figures are drawn before the error propagates."""
    config = load_config(config_path)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(config_path, out / "config.toml")
    print(f"elastoslide: {config.title or config_path} -> {out}", file=sys.stderr)
    start = time.perf_counter()
    failure = None
    try:
        results = config.run_simulation(progress=progress, out=out / "results.h5")
    except (SolverError, ValueError, KeyboardInterrupt) as error:
        if not hasattr(error, "results"):
            raise  # rejected (or interrupted) before the run started: nothing computed
        failure, results = error, error.results
    wall = time.perf_counter() - start
    draw(config, results, out)
    if config.output["vtk"]:
        results.to_vtk(out / "vtk", config.body, config.material, config.simulation["element"])
    write_summary(config, results, out, wall)
    if failure is not None:
        raise failure
    return results


def sweep_study(args) -> int:
    """``elastoslide sweep``: run or resume a study; 130 if interrupted (Ctrl-C), else 0."""
    from .studies.study_file import load_study
    from .studies.sweep import resume_study, run_study

    where = {"scheduler": args.scheduler, "workers": args.workers, "progress": not args.quiet}
    if args.resume is not None:
        out, done = args.resume, resume_study(args.resume, **where)
    else:
        out, done = args.out, run_study(load_study(args.study), args.out, **where)
    s = done.summary
    print(f"elastoslide: {s['title'] or 'study'} -> {out}: {s['ok']} ok, {s['failed']} failed, {s['lost']} lost "
          f"of {s['points']} points; ran {s['ran_this_session']} in {s['study_wall_seconds']:.1f} s on "
          f"{s['workers']} workers", file=sys.stderr)
    if s["interrupted"] or s["missing"] or s["lost"]:
        print(f"elastoslide: {s['missing'] + s['lost']} points not done: continue with "
              f"`elastoslide sweep --resume {out}`", file=sys.stderr)
    return 130 if s["interrupted"] else 0


def plot_case(directory, three_d: bool = False) -> None:
    """Redraw the figures and the GIF of a run directory from its files (`three_d`: and
    its 3D views, :func:`draw_3d`)."""
    directory = Path(directory)
    config = load_config(directory / "config.toml")
    results = Results.load(directory / "results.h5")
    if results.state != "complete":
        print(f"elastoslide: {directory / 'results.h5'}: {describe_state(results)}", file=sys.stderr)
    draw(config, results, directory)
    if three_d:
        draw_3d(config, results, directory)


def draw_3d(config, results, out: Path) -> list[Path]:
    """The 3D views of a run with its obstacles: ``view_3d.png`` (the body at the end,
    coloured by speed), ``view_3d_stress.png`` (by von Mises stress),
    ``view_3d_contact_state.png`` (its contact points, when it has any) and ``view_3d.gif``
    (the motion, coloured by speed; with two outputs or more)."""
    from .output.plots import save_figure
    from .output.view_3d import animate_3d, plot_3d

    magnify, floor = config.output["magnify"], len(results.contact_nodes) > 0
    world = {"floor": floor, "surfaces": config.obstacles, "magnify": magnify}
    written = [save_figure(plot_3d(results, **world), out / "view_3d.png"),
               save_figure(plot_3d(results, color_by="stress", material=config.material,
                                   element=config.simulation["element"], **world), out / "view_3d_stress.png")]
    if floor or results.obstacles:
        written.append(save_figure(plot_3d(results, color_by="contact_state", **world),
                                   out / "view_3d_contact_state.png"))
    if len(results.time) >= 2:
        written.append(animate_3d(results, out / "view_3d.gif", **world))
    return written


def describe_state(results) -> str:
    """One line on how a run that did not complete ended, and what its file holds."""
    kept = f"outputs up to t = {results.time[-1]:g} s" if len(results.time) else "no outputs"
    return {
        "running": f"the run never finished (state 'running': its process was killed or is still running); {kept}",
        "interrupted": f"the run was interrupted (Ctrl-C); {kept}",
        "failed": f"the run failed ({results.message}); {kept}",
    }[results.state]


def draw(config, results, out: Path) -> None:
    from .output.animation import animate_top_view
    from .output.plots import save_figures

    if len(results.time) < 2:
        return  # nothing happened yet: no figures to draw
    times = within_run(config.output["snapshot_times"], results)
    save_figures(results, out, programs=config.programs() or None, snapshot_times=times,
                 magnify=config.output["magnify"])
    if config.output["gif"] and len(results.contact_nodes):
        animate_top_view(results, out / "top_view.gif", magnify=config.output["magnify"])


def within_run(times, results):
    """The configured instants that lie within the run's outputs (None: none or all gone)."""
    if times is None:
        return None
    return [t for t in times if results.time[0] <= t <= results.time[-1]] or None


def write_summary(config, results, out: Path, wall: float) -> dict:
    summary = run_summary(config, results, wall)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def reproduce_paper(out, progress: bool = True) -> dict:
    """Programs I and II of the paper and the sign study, each in its own directory, plus
    ``sign_study.png`` comparing the two readings of M1 = M2."""
    from .output.plots import plot_shapes, save_figure

    out = Path(out)
    runs = {name: run_case(PRESETS / f"{name}.toml", out / name, progress) for name in REPRODUCE}
    study = {"equal moment vectors (preset)": runs["paper_program_II"],
             "equal bending moments (M2 = -M1)": runs["paper_program_II_bending"]}
    times = within_run(load_config(PRESETS / "paper_program_II.toml").output["snapshot_times"],
                       runs["paper_program_II"])
    times = times[:4] if times else runs["paper_program_II"].time[-1:]
    save_figure(plot_shapes(study, times, title="Program II: the two readings of M1 = M2"),
                out / "sign_study.png")
    return runs
