#!/usr/bin/env python3
"""The quality numbers of bench/cad.sh for a tetrahedral mesh that `hot stats` refuses (CGAL's ODT output may
hold zero-volume tetrahedra: "simplex N is degenerate (volume 0)"), counted as `hot stats --json` counts them:

    mesh_stats.py MESH.mesh [MESH.sol]

Medit .mesh (Vertices, Tetrahedra) and the .sol of its vertex weights (the protecting balls' squared radii).
Prints one JSON object: vertices, simplices, outcentered (tetrahedra whose weighted circumcentre has a
barycentric coordinate < -1e-12; a degenerate tetrahedron counts as outcentred), degenerate (zero volume, to
1e-14 relative), min_dihedral / max_dihedral (degrees) and "source": "mesh_stats.py". On CGAL's csg and
l_bracket meshes it gives hot stats' outcentred count and dihedral angles to 1e-12.
"""
import json
import sys

import numpy as np


def read_medit(path):
    tok = open(path).read().split()
    i = tok.index('Vertices')
    nv = int(tok[i + 1])
    x = np.array(tok[i + 2:i + 2 + 4 * nv], float).reshape(-1, 4)[:, :3]
    i = tok.index('Tetrahedra')
    nt = int(tok[i + 1])
    t = np.array(tok[i + 2:i + 2 + 5 * nt], np.int64).reshape(-1, 5)[:, :4] - 1
    return x, t


def read_sol(path, n):
    tok = open(path).read().split()
    i = tok.index('SolAtVertices')
    return np.array(tok[i + 4:i + 4 + n], float)   # count, "1 1" (one scalar), then the values


def main():
    x, t = read_medit(sys.argv[1])
    w = read_sol(sys.argv[2], len(x)) if len(sys.argv) > 2 else np.zeros(len(x))
    p, pw = x[t], w[t]
    # weighted circumcentre c: 2 (x_i - x_0) . c = |x_i|^2 - |x_0|^2 - (w_i - w_0), i = 1..3
    a = 2 * (p[:, 1:] - p[:, :1])
    b = (p[:, 1:] ** 2).sum(-1) - (p[:, :1] ** 2).sum(-1) - (pw[:, 1:] - pw[:, :1])
    deg = np.abs(np.linalg.det(a)) <= 1e-14 * np.abs(a).max(axis=(1, 2)) ** 3
    eye = np.eye(3)
    c = np.linalg.solve(np.where(deg[:, None, None], eye, a), np.where(deg[:, None], 0, b)[..., None])[..., 0]
    m = np.transpose(p[:, 1:] - p[:, :1], (0, 2, 1))
    l = np.linalg.solve(np.where(deg[:, None, None], eye, m), (c - p[:, 0])[..., None])[..., 0]
    bary = np.concatenate([1 - l.sum(1, keepdims=True), l], axis=1)
    outc = (bary < -1e-12).any(1) | deg
    angles = []
    for i, j, k, q in [(0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1)]:
        e = p[:, j] - p[:, i]
        n1, n2 = np.cross(e, p[:, k] - p[:, i]), np.cross(e, p[:, q] - p[:, i])
        cos = (n1 * n2).sum(1) / (np.linalg.norm(n1, axis=1) * np.linalg.norm(n2, axis=1) + 1e-300)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    angles = np.array(angles)
    print(json.dumps({'vertices': int(len(np.unique(t))), 'simplices': int(len(t)), 'outcentered': int(outc.sum()),
                      'degenerate': int(deg.sum()), 'min_dihedral': float(angles.min()),
                      'max_dihedral': float(angles.max()), 'source': 'mesh_stats.py'}))


if __name__ == '__main__':
    main()
