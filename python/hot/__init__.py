"""hot: Hodge-optimized triangulations (Mullen, Memari, de Goes, Desbrun) from Python.

Regular (weighted Delaunay) triangulations, their power-diagram duals, the HOT energies with gradients,
diagonal Hodge stars, exterior derivatives and Laplacians as scipy.sparse matrices, dual improvement by
weights, and HOT mesh generation -- the same library calls as the `hot` command line (no second
implementation). Arrays are numpy arrays; meshes are hot.Mesh objects, whose points / simplices / weights
are views of the mesh's memory.

    import numpy as np, hot
    rng = np.random.default_rng(1)
    tri = hot.regular_triangulation(rng.random((200, 2)), 1e-4 * rng.random(200))
    mesh = tri.mesh
    print(hot.stats(mesh)["outcentered"])            # the `hot stats --json` object
    value, dx, dw = hot.energy(mesh, star=1)          # *1-HOT_{2,2} and its gradients
    star1, d0 = hot.hodge_star(mesh, 1), hot.d(mesh, 0)
    laplacian = d0.T @ star1 @ d0                     # == hot.primal_laplacian(mesh)
    better = hot.improve_weights(mesh, star=2).mesh   # *2-optimal weights, same connectivity
    result = hot.optimize("disk", vertices=300, seed=1)

Errors are hot.Error (a ValueError) with the message `hot` prints after "hot: error: "; hot.InputError for
files ("FILE:LINE: ..."), hot.GeometryError for degenerate geometry.
"""
from __future__ import annotations

import json as _json
import warnings as _warnings

import numpy as _np

from ._hot import (  # noqa: F401  (re-exported)
    Error,
    Geometry,
    GeometryError,
    InputError,
    Mesh,
    OptimizeResult,
    RegularTriangulation,
    WeightResult,
    __version__,
    cells,
    d,
    dual,
    dual_laplacian,
    dual_volumes,
    energy,
    hodge_star,
    improve_weights,
    optimize,
    primal_laplacian,
    primal_volumes,
    read,
    regular_triangulation,
    set_threads,
    simd_kernel,
    threads,
    weighted_circumcenters,
    write,
    write_dual,
    write_mpas,
)
from . import _hot

__all__ = [
    "Error", "Geometry", "GeometryError", "InputError", "Mesh", "OptimizeResult", "RegularTriangulation", "WeightResult",
    "cells", "d", "dual", "dual_laplacian", "dual_volumes", "energy", "from_meshio", "hodge_star", "improve_weights",
    "measure_features", "measure_sizing", "optimize", "primal_laplacian", "primal_volumes", "read", "regular_triangulation", "set_threads", "simd_kernel", "stats", "threads",
    "to_meshio", "weighted_circumcenters", "write", "write_dual", "write_mpas",
]


def stats(mesh: Mesh, hot11: bool = False, metrics: bool = False, far_fraction: float = 0.005) -> dict:
    """The quality statistics of a weighted mesh: the object `hot stats --json` prints (same keys, same
    values to the last bit: the same library function, hot::to_json, serialised and parsed).

    hot11: also HOT_{1,1} of every star (`--hot11`); metrics: the DEC metrics (`--metrics`);
    far_fraction: `--far-fraction`. A mesh that is no embedding (inverted, duplicated, folded, overlapping
    simplices) gives a UserWarning, as `hot stats` warns on stderr.
    """
    text, warning = _hot._stats_json(mesh, hot11=hot11, metrics=metrics, far_fraction=far_fraction)
    if warning:
        _warnings.warn(warning, UserWarning, stacklevel=2)
    return _json.loads(text)


def measure_features(domain, mesh: Mesh, feature_angle: float = 60.0, features: str = "") -> dict:
    """How well a mesh keeps the domain's features: the object hot optimize's report has as "features" (same
    keys, the same library function): curves, corners, corners_kept, curve_vertices, chain_edges (consecutive
    mesh vertices along the curves), missing_chain_edges and missing [{curve, a, b, from, to}] (the pairs that
    are not mesh edges), hausdorff (two-sided, chains to curves) and hausdorff_relative (to the bounding-box
    diagonal), longest_chain_edge, longest_edge. domain, feature_angle, features: as optimize's.
    """
    return _json.loads(_hot._measure_features_json(domain, mesh, feature_angle=feature_angle, features=features))


def measure_sizing(mesh: Mesh, size, bands: int = 5) -> dict:
    """How closely a mesh's edge lengths follow a sizing field: the object hot optimize's report has as "sizing":
    field, edges, median_length_over_size and max_length_over_size (edge length / h at its midpoint),
    worst_band_deviation and bands [{h_lo, h_hi, edges, median_ratio}] (bands of equal width in log h).
    size: a number or a field spec, as optimize's.
    """
    return _json.loads(_hot._measure_sizing_json(mesh, size, bands=bands))


_MESHIO_CELLS = {3: ("triangle", 2), 4: ("tetra", 3)}


def to_meshio(mesh: Mesh):
    """A meshio.Mesh of the mesh: its points, one cell block ("triangle" or "tetra") and the weights as the
    point data "weight" (what hot's own .vtu writer calls them); the boundary faces as a second block
    ("triangle" of a tet mesh, "line" of a triangle mesh) and the refs as the cell data "ref" when the mesh
    has them. Every meshio format (Gmsh, XDMF, VTK, ...) can then write it."""
    import meshio

    kind = "tetra" if mesh.dim == 3 else "triangle"
    cells = [(kind, _np.array(mesh.simplices, dtype=_np.int64))]
    refs = [_np.array(mesh.simplex_refs, dtype=_np.int64) if len(mesh.simplex_refs) else
            _np.zeros(mesh.num_simplices, dtype=_np.int64)]
    if len(mesh.boundary_faces):
        cells.append(("triangle" if mesh.dim == 3 else "line", _np.array(mesh.boundary_faces, dtype=_np.int64)))
        refs.append(_np.array(mesh.boundary_refs, dtype=_np.int64) if len(mesh.boundary_refs) else
                    _np.zeros(len(mesh.boundary_faces), dtype=_np.int64))
    has_refs = len(mesh.simplex_refs) or len(mesh.boundary_refs)
    return meshio.Mesh(_np.array(mesh.points), cells, point_data={"weight": _np.array(mesh.weights)},
                       cell_data={"ref": refs} if has_refs else None)


def from_meshio(m, weights: str = "weight", validate: bool = True) -> Mesh:
    """A hot.Mesh from a meshio.Mesh: the tetrahedra when it has any, else its triangles (other cells --
    lines, vertices, boundary faces of a tet mesh -- are ignored, as hot's readers do). Points with an
    all-zero z column on a triangle mesh make a planar 2D mesh (as hot's OFF reader decides). Weights: the
    point data `weights` ("weight") when present, else zero."""
    points = _np.asarray(m.points, dtype=_np.float64)
    blocks = {}
    for block in m.cells:
        blocks.setdefault(block.type, []).append(_np.asarray(block.data))
    if "tetra" in blocks:
        simplices = _np.concatenate(blocks["tetra"])
    elif "triangle" in blocks:
        simplices = _np.concatenate(blocks["triangle"])
    else:
        raise Error("meshio mesh: no triangle or tetra cells (found: %s)" % (", ".join(sorted(blocks)) or "none"))
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise Error("meshio mesh: expected points of shape (n, 2) or (n, 3), got %s" % (points.shape,))
    if simplices.shape[1] == 3 and points.shape[1] == 3 and not _np.any(points[:, 2]):
        points = points[:, :2]
    w = m.point_data.get(weights) if weights else None
    if w is not None:
        w = _np.asarray(w, dtype=_np.float64).reshape(-1)
    mesh = Mesh(points, simplices, w, validate=validate)
    # refs ("ref", meshio's "gmsh:physical" or "medit:ref" cell data) and the faces one dimension lower
    top, face = ("tetra", "triangle") if "tetra" in blocks else ("triangle", "line")
    name = next((k for k in ("ref", "gmsh:physical", "medit:ref") if k in m.cell_data), None)
    def block_refs(kind):
        if name is None:
            return None
        parts = [_np.asarray(d).reshape(-1) for b, d in zip(m.cells, m.cell_data[name]) if b.type == kind]
        return _np.concatenate(parts).astype(_np.int64) if parts else None
    r = block_refs(top)
    if r is not None and len(r) == mesh.num_simplices:
        mesh.simplex_refs = r
    if face in blocks:
        mesh.boundary_faces = _np.concatenate(blocks[face]).astype(_np.int64)
        fr = block_refs(face)
        if fr is not None and len(fr) == len(mesh.boundary_faces):
            mesh.boundary_refs = fr
    return mesh
