#!/usr/bin/env python3
"""hot dual's files read by the tools users have: VTK's XML reader (python3-vtk9) for every VTU, ASCII and
binary, and scipy's netCDF reader for the MPAS mesh. Checks that the arrays are the library's numbers (the
.dual.json) bit for bit, that VTK's own polyhedra have the dual volumes, and the MPAS identities.

usage: dual_readers.py HOT_BINARY WORK_DIR      (exit 77 = skipped: a Python module is missing)
"""
import json
import os
import sys

try:
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    from scipy.io import netcdf_file
except ImportError as e:  # pragma: no cover
    print(f"SKIP: {e}")
    sys.exit(77)

from hot_cli import run, work  # noqa: E402  (after the import check)


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        raise SystemExit(f"VTK cannot read {path}")
    return r.GetOutput()


def cell_array(g, name):
    a = g.GetCellData().GetArray(name)
    assert a is not None, f"no cell array {name}"
    return vtk_to_numpy(a)


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def check_culled_mpas(path, simplices):
    """MPAS-Tools' culled form: the complete cells of the interior vertices, in their order; every edge with two
    vertices and its cell 1; the wall edges (cell 2 = 0) are the edges from a kept cell to a boundary vertex."""
    with netcdf_file(path, "r", mmap=False) as nc:
        v = {k: nc.variables[k][:].copy() for k in nc.variables}
        check(b"culled" in nc.history, "MPAS culled: history says so")
    boundary = np.array(simplices[0]["boundary"]) != 0
    in_edge = np.zeros(len(boundary), bool)  # a hidden vertex has no cell to keep
    in_edge[np.array(simplices[1]["vertices"]).ravel()] = True
    kept = np.nonzero(~boundary & in_edge)[0]
    check(len(v["areaCell"]) == len(kept), f"MPAS culled: one cell per interior vertex ({len(v['areaCell'])} of {len(kept)})")
    check(np.array_equal(v["areaCell"], np.array(simplices[0]["dual_volume"])[kept]), "MPAS culled: areaCell = *0 of the interior vertices")
    check(np.all(v["verticesOnEdge"] > 0), "MPAS culled: every edge has two vertices (the cell culler keeps no other)")
    check(np.all(v["cellsOnEdge"][:, 0] > 0), "MPAS culled: every edge has its cell 1")
    wall = v["cellsOnEdge"][:, 1] == 0
    check(wall.any(), "MPAS culled: wall edges (cellsOnEdge(2) = 0)")
    check(np.allclose(v["kiteAreasOnVertex"].sum(axis=1), v["areaTriangle"], rtol=1e-12, atol=1e-15), "MPAS culled: kites sum to areaTriangle")
    area = np.zeros(len(v["areaCell"]))
    for t in range(len(v["areaTriangle"])):
        for j in range(3):
            c = v["cellsOnVertex"][t, j]
            if c > 0:
                area[c - 1] += v["kiteAreasOnVertex"][t, j]
    check(np.allclose(area, v["areaCell"], rtol=1e-12, atol=1e-15), "MPAS culled: the kites of every cell sum to its areaCell")


for dim, domain in ((2, "disk"), (3, "ball")):
    mesh = os.path.join(work, f"{domain}.mesh")
    run("triangulate", "--domain", domain, "--vertices", "150", "--seed", "3", "--weight-noise", "0.3", "-o", mesh)
    js = None
    for enc in ("binary", "ascii"):
        out = os.path.join(work, f"{domain}_{enc}")
        run("dual", mesh, "-o", out, *(["--ascii"] if enc == "ascii" else []))
        if js is None:
            with open(out + ".dual.json") as f:
                js = json.load(f)
        simplices = js["simplices"]
        # power cells
        g = read_vtu(out + ".cells.vtu")
        vid = cell_array(g, "vertex_id")
        dv = cell_array(g, "dual_volume")
        ref = np.array(simplices[0]["dual_volume"])
        check(np.array_equal(dv, ref[vid]), f"{domain} {enc}: cells dual_volume == JSON")
        check(np.array_equal(cell_array(g, "star0"), np.array(simplices[0]["star"])[vid]), f"{domain} {enc}: star0")
        # VTK's own geometry of the cells
        worst = 0.0
        for i in range(g.GetNumberOfCells()):
            c = g.GetCell(i)
            if dim == 3:
                vol = 0.0
                for f in range(c.GetNumberOfFaces()):
                    fc = c.GetFace(f)
                    P = [np.array(g.GetPoint(fc.GetPointId(j))) for j in range(fc.GetNumberOfPoints())]
                    for j in range(1, len(P) - 1):
                        vol += np.dot(P[0], np.cross(P[j], P[j + 1])) / 6
            else:
                P = [np.array(g.GetPoint(c.GetPointId(j)))[:2] for j in range(c.GetNumberOfPoints())]
                vol = 0.5 * sum(P[j][0] * P[(j + 1) % len(P)][1] - P[(j + 1) % len(P)][0] * P[j][1] for j in range(len(P)))
            worst = max(worst, abs(vol - dv[i]))
        check(worst < 1e-12 * max(1.0, js["volume"]), f"{domain} {enc}: VTK cell measures == dual volumes (worst {worst:.2e})")
        # dual segments and polygons
        k = dim - 1
        e = read_vtu(out + ".edges.vtu")
        check(np.array_equal(cell_array(e, "dual_length"), np.array(simplices[k]["dual_volume"])), f"{domain} {enc}: dual_length")
        check(np.array_equal(cell_array(e, f"star{k}"), np.array(simplices[k]["star"])), f"{domain} {enc}: star{k}")
        check(e.GetNumberOfCells() == simplices[k]["count"], f"{domain} {enc}: one segment per {k}-simplex")
        if dim == 3:
            fa = read_vtu(out + ".faces.vtu")
            check(np.array_equal(cell_array(fa, "dual_area"), np.array(simplices[1]["dual_volume"])), f"{enc}: dual_area")
        p = read_vtu(out + ".primal.vtu")
        cc = cell_array(p, "circumcenter")[:, :dim].ravel()
        check(np.array_equal(cc, np.array(simplices[dim]["circumcenters"])), f"{domain} {enc}: circumcentres")
    # MPAS (2D planar): the culled form (the default) and the closed one
    if dim == 2:
        culled_path = os.path.join(work, f"{domain}_binary.mpas.nc")
        if os.path.exists(culled_path):
            check_culled_mpas(culled_path, simplices)
            run("dual", mesh, "-o", os.path.join(work, f"{domain}_closed"), "--only", "mpas", "--mpas-boundary", "closed")
        nc_path = os.path.join(work, f"{domain}_closed.mpas.nc")
        if os.path.exists(nc_path):
            with netcdf_file(nc_path, "r", mmap=False) as nc:
                v = {k: nc.variables[k][:].copy() for k in nc.variables}
                check(nc.on_a_sphere == b"NO", "MPAS: on_a_sphere = NO")
                undescribed = [k for k, var in nc.variables.items() if not (hasattr(var, "units") and hasattr(var, "long_name"))]
                check(not undescribed, f"MPAS: units and long_name on every variable (not on {undescribed})")
                check(len(nc.file_id) == 10 and nc.history.startswith(b"hot "), "MPAS: file_id and history")
            density = v["meshDensity"]
            check(density.max() == 1.0 and density.min() > 0, "MPAS: meshDensity in (0, 1], largest 1")
            # meshDensity from the mean dcEdge h of each cell: rho = (h_min / h)^4
            h = np.zeros(len(density)); cnt = np.zeros(len(density))
            for ed in range(len(v["dcEdge"])):
                for c in v["cellsOnEdge"][ed]:
                    if c > 0:
                        h[c - 1] += v["dcEdge"][ed]; cnt[c - 1] += 1
            has = cnt > 0  # a hidden vertex's cell has no edges: density 1
            h = h[has] / cnt[has]
            check(np.allclose(density[has], (h.min() / h) ** 4, rtol=1e-12) and np.all(density[~has] == 1),
                  "MPAS: meshDensity = (h_min / h)^4")
            kites = v["kiteAreasOnVertex"]
            check(np.allclose(kites.sum(axis=1), v["areaTriangle"], rtol=1e-12, atol=1e-15), "MPAS: kites sum to areaTriangle")
            check(abs(v["areaCell"].sum() - js["volume"]) < 1e-12, "MPAS: areaCell sums to |M|")
            check(np.array_equal(v["areaCell"], np.array(simplices[0]["dual_volume"])), "MPAS: areaCell = *0 volumes")
            check(np.array_equal(v["dvEdge"], np.array(simplices[1]["dual_volume"])), "MPAS: dvEdge = signed dual lengths")
            # kites of a cell sum to its area (interior cells: the cell is the union of its kites)
            area = np.zeros(len(v["areaCell"]))
            for t in range(len(v["areaTriangle"])):
                for j in range(3):
                    area[v["cellsOnVertex"][t, j] - 1] += kites[t, j]
            interior = np.array(simplices[0]["boundary"]) == 0
            check(np.allclose(area[interior], v["areaCell"][interior], rtol=1e-12, atol=1e-15), "MPAS: kites of a cell sum to areaCell")
            # orientation: tangent (vertex 1 -> 2) = k x normal (cell 1 -> 2), times the sign of dvEdge
            xc, yc, xv, yv = v["xCell"], v["yCell"], v["xVertex"], v["yVertex"]
            bad = 0
            for ed in range(len(v["dvEdge"])):
                c1, c2 = v["cellsOnEdge"][ed] - 1
                v1, v2 = v["verticesOnEdge"][ed] - 1
                if v2 < 0:
                    continue
                cr = (xc[c2] - xc[c1]) * (yv[v2] - yv[v1]) - (yc[c2] - yc[c1]) * (xv[v2] - xv[v1])
                bad += cr * v["dvEdge"][ed] < -1e-14
            check(bad == 0, f"MPAS: verticesOnEdge along k x normal ({bad} wrong)")
            # verticesOnCell(j) is the triangle holding edgesOnCell(j) and edgesOnCell(j+1)
            bad = 0
            eov = v["edgesOnVertex"]
            for c in range(len(v["areaCell"])):
                ne = v["nEdgesOnCell"][c]
                for j in range(ne):
                    t = v["verticesOnCell"][c, j]
                    if t == 0:
                        continue
                    e1, e2 = v["edgesOnCell"][c, j], v["edgesOnCell"][c, (j + 1) % ne]
                    bad += not (e1 in eov[t - 1] and e2 in eov[t - 1])
            check(bad == 0, f"MPAS: verticesOnCell between consecutive edgesOnCell ({bad} wrong)")
        else:
            print("note: no MPAS file (hot built without netCDF)")

if failures:
    sys.exit(1)
print("dual files: every reader agrees")
