"""
A block sliding to rest
=======================

A stiff block launched at ``v0`` on the rough plane stops after ``v0²/(2μg)`` in ``v0/(μg)``;
its kinetic energy goes into friction.
"""

import matplotlib.pyplot as plt

import elastoslide as es

G, MU, V0 = 9.81, 1.0, 0.5
block = es.Beam(length=0.02, width=0.02, height=0.02, divisions=(2, 2, 2))
stiff = es.StVenantKirchhoff(young=1.7e10, poisson=0.48, density=1.7e3)
res = es.Simulation(block, stiff, floor=es.RoughPlane(mu=MU), gravity=G).run(
    t_end=0.07, dt=1e-4, output_interval=1e-3, initial_velocity=(0.0, 0.0, V0))

distance = res.com[-1, 2] - res.com[0, 2]
print(f"slid {1e3 * distance:.3f} mm; v0²/(2μg) = {1e3 * V0**2 / (2 * MU * G):.3f} mm")

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
top.plot(res.time, res.com_velocity[:, 2])
top.axvline(V0 / (MU * G), color="k", ls=":", label="v0/(μg)")
top.set_ylabel("CoM speed [m/s]")
top.legend()
for name in ("kinetic", "friction_dissipation"):
    bottom.plot(res.time, res.energy[name], label=name.replace("_", " "))
bottom.set_xlabel("t [s]")
bottom.set_ylabel("energy [J]")
bottom.legend()
