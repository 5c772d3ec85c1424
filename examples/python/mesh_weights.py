"""Improve the dual of a given mesh by its weights only (examples/mesh_weights.cpp in Python): the
*d-optimal weights (one sparse solve), then *1 keeping the mesh regular. Without an argument: a perturbed
lattice of the unit square."""
import sys

import numpy as np

import hot

if len(sys.argv) > 1:
    mesh = hot.read(sys.argv[1])
else:
    rng = np.random.default_rng(3)
    g = np.linspace(0.0, 1.0, 12)
    points = np.array([(x, y) for y in g for x in g])
    points[:, :] += 0.02 * rng.standard_normal(points.shape) * (0 < points) * (points < 1)
    mesh = hot.regular_triangulation(points).mesh

d = mesh.dim
r = hot.improve_weights(mesh, star=d)
print(f"*{d}-HOT22: {r.energy_before:.6g} -> {r.energy_after:.6g} ({r.method})")
r1 = hot.improve_weights(mesh, star=1, keep_regular=True)
print(f"*1-HOT22: {r1.energy_before:.6g} -> {r1.energy_after:.6g} ({r1.method}, {r1.iterations} iterations)")
s = hot.stats(r.mesh)
print(f"with the *{d} weights: {s['outcentered']} outcentred simplices, {s['negative_dual_edges']} negative dual edges")
assert r.energy_after <= r.energy_before and r1.energy_after <= r1.energy_before
if len(sys.argv) > 2:
    hot.write(r.mesh, sys.argv[2])
