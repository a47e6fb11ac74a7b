"""The hex8 kernels' instruction set, chosen at run time: a run forced onto the baseline
kernels (ELASTOSLIDE_ISA=baseline, what a CPU without AVX-512 runs) gives the run of the
kernels chosen for this CPU (AVX-512 ones where it has them), and a bad name is a clear error."""

import json
import os
import subprocess
import sys

import numpy as np

import elastoslide as es

# A bending, sliding beam: every kernel (stabilized SVK with tangents and residuals) runs.
RUN = """
import json, elastoslide as es
body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 2, 2))
material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
loads = [es.EndTorque("head", es.programs.Sine(amplitude=2e-3, period=0.05))]
# Fixed steps: the same step sequence whatever the last bits of the error estimates.
res = es.Simulation(body, material, es.RoughPlane(mu=1.0), loads, gravity=9.81).run(t_end=0.02, dt=1e-3,
                                                                                      adaptive=False)
print(json.dumps({"isa": es.build_info()["kernel_isa"], "displacements": res.displacements[-1].tolist()}))
"""


def run(isa=None):
    env = {k: v for k, v in os.environ.items() if k != "ELASTOSLIDE_ISA"}
    if isa is not None:
        env["ELASTOSLIDE_ISA"] = isa
    done = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True, timeout=300)
    return done


def test_forced_baseline_runs_the_baseline_kernels_and_agrees_with_the_chosen_ones():
    info = es.build_info()
    baseline, chosen = run("baseline"), run()
    assert baseline.returncode == 0, baseline.stderr
    assert chosen.returncode == 0, chosen.stderr
    b, c = json.loads(baseline.stdout), json.loads(chosen.stdout)
    assert b["isa"] == info["kernel_isas"][0] == info["isa_baseline"]
    assert c["isa"] in info["kernel_isas"]
    if "ELASTOSLIDE_ISA" not in os.environ:
        assert c["isa"] == info["kernel_isa"]
    # Other instructions round differently (FMA, vector widths), and Newton stops within its
    # tolerance: the runs agree to 1e-6 of the displacement (a wrong kernel is off by O(1)).
    u_b, u_c = np.array(b["displacements"]), np.array(c["displacements"])
    assert np.abs(u_c).max() > 1e-5  # the beam moved: 20 steps of bending and sliding
    assert np.abs(u_b - u_c).max() <= 1e-6 * np.abs(u_c).max()


def test_an_isa_that_is_not_compiled_in_is_named():
    done = run("pentium-mmx")
    assert done.returncode != 0
    assert "'pentium-mmx' is not compiled in: choose baseline or one of " + ", ".join(es.build_info()["kernel_isas"]) \
        in done.stderr
