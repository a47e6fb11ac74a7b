"""The performance page's tables, read from the benchmark's report bench/results.json
(`make bench` writes it). Sections the report does not hold are said to be missing, not
invented."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "bench/results.json"


def load(path: Path = REPORT) -> dict:
    return json.loads(path.read_text()) if path.is_file() else {}


def n(x, digits=3) -> str:
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return f"{x:,}"
    if x == 0:
        return "0"
    if abs(x) >= 1000:
        return f"{x:,.0f}"
    text = f"{x:.{digits}g}"
    mantissa, _, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}" if exponent else mantissa


def table(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def missing(section: str) -> str:
    return (f"*The report `bench/results.json` has no `{section}` section: run `make bench` "
            f"(or `build/python/elastoslide_bench --only {section} --out bench/results.json`).*\n")


def machine(r: dict) -> str:
    m = r.get("machine")
    if not m:
        return missing("machine")
    rows = [["CPU", m.get("cpu")], ["cores", m.get("nproc")], ["SIMD", m.get("simd")],
            ["compiler (GCC)", m.get("compiler")], ["Eigen", m.get("eigen")], ["BLAS threads", m.get("blas_threads")],
            ["date", m.get("date")], ["other processes' load [cores]", n(m.get("other_processes_cores"))],
            ["benchmark wall time [s]", n(m.get("benchmark_wall_seconds"))]]
    return table(["machine", ""], rows)


def kernel(r: dict) -> str:
    k = r.get("kernel")
    if not k:
        return missing("kernel")
    rows = [[c["element"], c["material"].replace("_", " "), n(c["elements_per_s"]), n(c["gflops"]),
             f"{100 * c['fraction_of_dense_gemm']:.0f} %"] for c in k["cases"]]
    return (table(["element", "material", "elements/s", "GFLOP/s", "of dense GEMM"], rows)
            + f"\nOne thread; dense 512×512 GEMM: {n(k.get('dense_gemm_gflops'))} GFLOP/s.\n")


def assembly(r: dict) -> str:
    a = r.get("assembly")
    if not a:
        return missing("assembly")
    rows = []
    for c in a["cases"]:
        times = {t["threads"]: t["seconds"] for t in c["timings"]}
        rows.append([c["mesh"], n(c["elements"]), n(c["dofs"]), n(1e3 * times.get(1, float("nan"))),
                     n(1e3 * times[max(times)]) + f" ({max(times)})", n(c.get("speedup"))])
    return table(["mesh", "elements", "DOFs", "1 thread [ms]", "threads [ms]", "speed-up"], rows)


def cholmod(r: dict) -> str:
    c = r.get("cholmod")
    if not c:
        return missing("cholmod")
    rows = []
    for case in c["cases"]:
        band = case.get("band", {})
        rows.append([case["mesh"], n(case["dofs"]), n(1e3 * case["factorize_seconds"]), n(1e3 * case["solve_seconds"]),
                     n(case.get("fill_ratio")),
                     n(1e3 * band["factorize_seconds"]) if "factorize_seconds" in band else "—"])
    return table(["mesh", "DOFs", "CHOLMOD factorize [ms]", "solve [ms]", "fill ratio", "band Cholesky factorize [ms]"],
                 rows)


def run_row(name: str, b: dict) -> list:
    split = b.get("time_split", {})
    return [name, b.get("mesh"), n(b.get("dofs")), n(b.get("t_end")), n(b.get("wall_seconds")), n(b.get("steps")),
            n(b.get("newton_iterations")), n(split.get("factorizations")),
            n(1e3 * b["seconds_per_step"]) if "seconds_per_step" in b else "—"]


def runs(r: dict) -> str:
    names = [k for k in ("B1", "B1_80x4x4", "B1_160x8x8") if k in r]
    if not names:
        return missing("B1")
    rows = [run_row(k, r[k]) for k in names]
    return table(["run", "mesh", "DOFs", "simulated [s]", "wall [s]", "steps", "Newton iterations", "factorizations",
                  "ms a step"], rows)


def time_split(r: dict) -> str:
    b = r.get("B1")
    if not b or "time_split" not in b:
        return missing("B1")
    s = b["time_split"]
    rows = [[k.replace("_seconds", ""), n(s[k]), f"{100 * s[k] / s['advance_seconds']:.0f} %"]
            for k in ("assembly_seconds", "factorization_seconds", "solve_seconds", "other_seconds")]
    return table(["B1: where the time goes", "seconds", "share"], rows)


def dt_check(r: dict) -> str:
    c = r.get("B1_dt_check")
    if not c:
        return missing("B1_dt_check")
    rows = [[n(run["dt"]), n(run["wall_seconds"]), n(run["steps"]),
             f"{100 * run['history_relative_to_max_excursion']:.2f} %", n(run["within_1_percent"])]
            for run in c["runs"]]
    return (table(["largest step [s]", "wall [s]", "steps", "CoM history error", "within 1 %"], rows)
            + f"\nAgainst a reference at Δt = {n(c['reference_dt'])} s ({n(c['reference_steps'])} steps).\n")


def scaling(r: dict) -> str:
    s = r.get("scaling")
    if not s:
        return missing("scaling")
    rows = [[c["mesh"], n(c["dofs"]), n(1e3 * c["seconds_per_step"]), n(c["iterations_per_step"])] for c in s["cases"]]
    return table(["mesh", "DOFs", "ms a step", "Newton iterations a step"], rows)


def workloads(r: dict) -> str:
    w = r.get("workloads")
    if not w:
        return missing("workloads")

    def percent(x):
        return "—" if x is None else f"{100 * x:.2f} %"

    rows = [[c["name"], c.get("mesh"), n(c["t_end"]), n(c["wall_seconds"]), f"{n(c['steps'])} ({n(c['rejections'])})",
             n(c["newton_iterations"]), n(c["factorizations"]), percent(c.get("com_error")),
             percent(c.get("rotation_error")), n(c.get("within_1_percent"))] for c in w["cases"]]
    out = table(["workload", "mesh", "simulated [s]", "wall [s]", "steps (rejected)", "Newton iterations",
                 "factorizations", "CoM error", "rotation error", "within 1 %"], rows)
    for c in w["cases"]:  # a workload held to its mean speed (W10)
        if c.get("mean_speed_error") is not None:
            out += (f"\n\n{c['name']} is held to its mean CoM speed along Z from t = {n(c['mean_speed_from'])} s: "
                    f"{n(c['mean_speed'])} m/s against the reference's {n(c['reference_mean_speed'])} m/s "
                    f"({percent(c['mean_speed_error'])}); with its pegs moved by 1e-9 of their X its CoM "
                    f"history moves by {percent(c['round_off_com_error'])} of its excursion and its mean "
                    f"speed by {percent(c['round_off_mean_speed_error'])}.")
    failed = [f"{c['name']}: {c['failure']}" for c in w["cases"] if c.get("failure")]
    if failed:
        out += "\n\nNot completed: " + "; ".join(failed) + "."
    m = w.get("machine")  # a workloads run of its own (`--only workloads`): its machine and load
    if m:
        out += f"\n\nMeasured {measured_on(m)}."
    for c in w["cases"]:  # a case added by a run of its own (`--workloads NAME`)
        if "machine" in c:
            out += f" {c['name']} was measured {measured_on(c['machine'])}."
    return out


def measured_on(m: dict) -> str:
    """When, where and under which load a section of its own was measured."""
    return (f"{m['date']} on {m['cpu']} ({m['nproc']} cores) with {m['other_processes_cores']:.2f} cores busy "
            "with other processes")


def control(r: dict) -> str:
    c = r.get("control")
    if not c:
        return missing("control")
    rows = [[k["floor"], n(k["parameters"]), n(k["steps"]), n(k["forward_seconds"]), n(k["gradient_seconds"]),
             n(k["gradient_over_forward"])] for k in c["cases"]]
    out = table(["floor", "parameters", "steps", "forward run [s]", "value and gradient [s]", "ratio"], rows)
    if c.get("machine"):  # a control run of its own (`--only control`)
        out += f"\n\nMeasured {measured_on(c['machine'])}."
    return out


# table -> the report's section it reads
SECTIONS = {"machine": "machine", "kernel": "kernel", "assembly": "assembly", "cholmod": "cholmod", "runs": "B1",
            "time_split": "B1", "dt_check": "B1_dt_check", "scaling": "scaling", "workloads": "workloads",
            "control": "control"}
TABLES = {"machine": machine, "kernel": kernel, "assembly": assembly, "cholmod": cholmod, "runs": runs,
          "time_split": time_split, "dt_check": dt_check, "scaling": scaling, "workloads": workloads,
          "control": control}


def render_all(report: dict | None = None) -> dict[str, str]:
    report = load() if report is None else report
    return {name: make(report) for name, make in TABLES.items()}
