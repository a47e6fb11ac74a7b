"""
Roll-up of a cantilever into a circle
=====================================

A follower end moment ``M = 2πEI/l`` bends a slender cantilever into a full circle. The
stabilized element follows the inextensible elastica on a coarse mesh; the plain element
(full 2×2×2 integration) locks.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import elastoslide as es

L, B, E = 0.1, 0.001, 1.7e8
EI = E * B**4 / 12
moment = 2 * math.pi * EI / L
material = es.StVenantKirchhoff(young=E, poisson=0.0, density=1.7e3)
body = es.Beam(length=L, width=B, height=B, divisions=(30, 1, 1))

fig, ax = plt.subplots(figsize=(5, 5))
for element, style in (("stabilized", "-"), ("plain", "--")):
    result = es.solve_static(body, material, loads=[es.EndTorque("head", moment)], clamp="tail", steps=8,
                             element=element)
    axis = np.abs(body.nodes[:, 0]) < 1e-12  # nodes on the centre plane X = 0, bottom and top
    for k in range(1, 8, 2):
        x = result.positions[k][axis]
        order = np.argsort(body.nodes[axis, 2])
        ax.plot(x[order, 0], x[order, 2], style, color=f"C{k // 2}", lw=1)
    print(f"{element}: end angle / 2π = {result.end_angles[-1, 0] / (2 * math.pi):.3f}")

theta = np.linspace(1e-6, 2 * math.pi, 200)
ax.plot(L * (1 - np.cos(theta)) / theta, L * np.sin(theta) / theta, "k:", lw=1, label="elastica tip")
ax.set_aspect("equal")
ax.set_xlabel("X [m]")
ax.set_ylabel("Z [m]")
ax.set_title("stabilized (solid) and plain (dashed) element")
ax.legend()
