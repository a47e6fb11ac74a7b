"""
The paper's Program I on a coarse mesh
======================================

A torque pulse at the tail, then an opposite one at the head (``examples/paper_program_I.toml``),
on a 20×1×1 mesh of the paper's beam: the body turns and back, and its centre of mass runs a
small loop. The figure functions of :mod:`elastoslide.output.plots` draw the programs and the
trajectory, as ``elastoslide run`` does.
"""

import elastoslide as es
from elastoslide.output import plots

body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(20, 1, 1))
material = es.StVenantKirchhoff(young=1.7e8, poisson=0.48, density=1.7e3)
m1 = es.programs.Trapezoid(rise=0.05, hold=0.2, fall=0.05, start=0.0, amplitude=1.2e-3)
m2 = es.programs.Trapezoid(rise=0.05, hold=0.2, fall=0.05, start=0.3, amplitude=-1.2e-3)
loads = [es.EndTorque("tail", m1), es.EndTorque("head", m2)]
res = es.Simulation(body, material, es.RoughPlane(mu=1.0), loads, gravity=9.81).run(t_end=0.8,
                                                                                    output_interval=0.01)
print(f"{len(res.step_dt)} steps; the body turned by {res.rotation.max():.2f} rad and back to "
      f"{res.rotation[-1]:.2f} rad")

plots.plot_programs({"M1 (tail)": m1, "M2 (head)": m2}, t_end=0.8)
plots.plot_trajectory(res)
