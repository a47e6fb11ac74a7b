"""
A muscle wave on anisotropic friction
=====================================

A travelling muscle wave (:class:`elastoslide.ActiveMoment`) from head to tail on a soft
Neo-Hookean body. On friction in the body frame (forward : backward : lateral = 1 : 1.5 : 2) the
body moves head-ward, against its wave; on the isotropic plane it barely moves. Coarse mesh and
one period only: ``examples/snake_anisotropic.toml`` is the full-size preset.
"""

import matplotlib.pyplot as plt

import elastoslide as es

body = es.Beam(length=0.1, width=0.005, height=0.005, divisions=(16, 1, 1))
soft = es.NeoHookean(young=1.7e6, poisson=0.48, density=1.7e3)
wave = es.programs.TravellingWave(amplitude=2e-3, period=0.5, wavelength=-0.1,
                                  envelope=es.programs.PiecewiseLinear([0, 0.25], [0, 1]))

fig, ax = plt.subplots(figsize=(6, 4))
for label, floor in (("1 : 1.5 : 2", es.RoughPlane(forward=1.0, backward=1.5, lateral=2.0)),
                     ("isotropic μ = 1", es.RoughPlane(mu=1.0))):
    res = es.Simulation(body, soft, floor, [es.ActiveMoment(wave)], gravity=9.81).run(
        t_end=0.5, output_interval=0.01)
    ax.plot(res.time, 1e3 * (res.com[:, 2] - res.com[0, 2]), label=label)
    print(f"{label}: CoM moved {1e3 * (res.com[-1, 2] - res.com[0, 2]):+.3f} mm along Z")
ax.set_xlabel("t [s]")
ax.set_ylabel("CoM displacement along Z [mm]")
ax.legend()
