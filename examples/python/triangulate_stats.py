"""Regular triangulation of random weighted points in the unit square and its `hot stats` object
(examples/triangulate_stats.cpp in Python)."""
import json
import sys

import numpy as np

import hot

n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
rng = np.random.default_rng(1)
points = rng.random((n, 2))
weights = 1e-3 * rng.random(n)  # small weights: a regular, non-Delaunay triangulation

tri = hot.regular_triangulation(points, weights)
stats = hot.stats(tri.mesh)
print(json.dumps(stats, indent=2))
print(f"{n} points: {tri.mesh.num_simplices} triangles, {len(tri.hidden)} hidden", file=sys.stderr)
assert stats["vertices"] == n and stats["simplices"] == tri.mesh.num_simplices
