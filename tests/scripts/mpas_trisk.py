#!/usr/bin/env python3
"""TRiSK's tangential reconstruction (Thuburn et al. 2009: weightsOnEdge / edgesOnEdge) on hot's MPAS meshes, at
the wall and inside: a HOT-optimised square, its MPAS mesh in MPAS-Tools' culled form (the default) and in the
closed form, read by scipy; the tangential velocity of uniform flows reconstructed from their exact normal
velocities on every edge (walls included) against the exact one.

- culled: the edges of the first-row cells (cells with a wall edge) err no more than 10x the interior's worst;
- closed: the edges of the boundary vertices' cells err far more (their DEC closure through the vertex has no
  MPAS edge: docs/dual.md) -- what makes the culled form the default.

usage: mpas_trisk.py HOT_BINARY WORK_DIR      (exit 77 = skipped: numpy/scipy missing or no netCDF build)
"""
import os
import sys

try:
    import numpy as np
    from scipy.io import netcdf_file
except ImportError as e:  # pragma: no cover
    print(f"SKIP: {e}")
    sys.exit(77)

from hot_cli import run, work  # noqa: E402  (after the import check)

mesh = os.path.join(work, "square.mesh")
run("optimize", "--domain", "square", "--vertices", "1000", "--seed", "1", "-o", mesh)
paths = {}
for form in ("culled", "closed"):
    out = os.path.join(work, f"square_{form}")
    run("dual", mesh, "-o", out, "--only", "mpas", "--mpas-boundary", form)
    paths[form] = out + ".mpas.nc"
    if not os.path.exists(paths[form]):
        print("SKIP: no MPAS file (hot built without netCDF)")
        sys.exit(77)


def errors(path, flow):
    """|reconstructed - exact| tangential velocity per edge, and the edges of cells with a missing neighbour
    (culled: the first row; closed: the boundary vertices' cells), the wall edges (one cell)."""
    with netcdf_file(path, "r", mmap=False) as nc:
        v = {k: nc.variables[k][:].copy() for k in nc.variables}
    angle = v["angleEdge"]
    normal = np.stack([np.cos(angle), np.sin(angle)], 1)
    tangent = np.stack([-normal[:, 1], normal[:, 0]], 1)  # k x n
    un, ut = normal @ flow, tangent @ flow
    ne = len(angle)
    rec = np.array([sum(v["weightsOnEdge"][e, j] * un[v["edgesOnEdge"][e, j] - 1] for j in range(v["nEdgesOnEdge"][e]))
                    for e in range(ne)])
    coc, noc, coe, voc = v["cellsOnCell"], v["nEdgesOnCell"], v["cellsOnEdge"], v["verticesOnCell"]
    edge_cell = np.array([(coc[c, :noc[c]] == 0).any() or (voc[c, :noc[c]] == 0).any() for c in range(len(noc))])
    wall = (coe == 0).any(1)
    near = np.array([not wall[e] and edge_cell[coe[e] - 1].any() for e in range(ne)])
    return np.abs(rec - ut), near, wall


failures = []
for flow in (np.array([1.0, 0.0]), np.array([0.6, 0.8])):
    err, first_row, wall = errors(paths["culled"], flow)
    inside = ~first_row & ~wall
    print(f"culled, flow {flow}: interior median {np.median(err[inside]):.2e} max {err[inside].max():.2e}; "
          f"first row median {np.median(err[first_row]):.2e} max {err[first_row].max():.2e}")
    if not err[first_row].max() <= 10 * err[inside].max():
        failures.append(f"culled: the first row's worst error {err[first_row].max():.2e} is over 10x the interior's")
    err_c, boundary_cells, _ = errors(paths["closed"], flow)
    print(f"closed, flow {flow}: boundary cells' edges median {np.median(err_c[boundary_cells]):.2e} "
          f"max {err_c[boundary_cells].max():.2e}")
    if not np.median(err_c[boundary_cells]) > 10 * np.median(err[inside]):
        failures.append("closed: the boundary cells' edges are as accurate as the interior (then the closed form "
                        "would do: revisit docs/dual.md)")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
