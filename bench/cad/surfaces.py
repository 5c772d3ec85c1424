#!/usr/bin/env python3
"""The surfaces of a part for the mesh generators, and the checks of what Gmsh exported (make-parts.sh).

    surfaces.py PART.msh OUT_PREFIX [STL...]

Reads the Gmsh 4.1 surface mesh PART.msh (triangles per CAD face, the volumes' bounding faces in $Entities),
orients every volume's boundary outwards (face by face: Gmsh orients a face's triangles by the face's own
parametrisation, not by the side the solid is on) and writes
  OUT_PREFIX.off            the boundary of the part (faces on one volume only), closed, oriented outwards:
                            the input of CGAL's Polyhedral_mesh_domain_with_features_3;
  OUT_PREFIX.complex        with more than one volume: one line per patch, "FILE.off FIRST SECOND", the
                            patch OUT_PREFIX-patchK.off holding the faces between the same two volumes, oriented
                            outwards of FIRST (CGAL's Polyhedral_complex_mesh_domain_3: FIRST is the subdomain
                            behind the triangles' normals, SECOND the one in front, 0 the outside; subdomains
                            numbered 1.. in the order of the volumes' tags).
Each volume's boundary must be closed and manifold (every edge in exactly two of its triangles) and
orientable, or the exit code is 1. Then every STL file given is checked as a reader sees it: vertices
welded by their exact coordinates, the edges in one triangle (open), in more than two (non-manifold: the
interfaces between volumes) and the edges whose two triangles run along them the same way (mixed
orientation). Prints one JSON object.
"""
import json
import struct
import sys

import gmsh
import numpy as np


def edges_of(tris):
    """Directed edges (a, b) of every triangle, as an (3n, 2) array, and the triangle of each."""
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    return e, np.tile(np.arange(len(tris)), 3)


def edge_census(tris):
    """Undirected edge -> (count, number of pairs running the same way) over a triangle list."""
    e, _ = edges_of(tris)
    key = np.sort(e, axis=1)
    forward = e[:, 0] < e[:, 1]
    uniq, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inv = inv.reshape(-1)
    nfwd = np.bincount(inv, weights=forward, minlength=len(uniq))
    # an edge in two triangles is consistently oriented when one runs along it each way
    same_way = (count == 2) & (nfwd != 1)
    return count, same_way


def signed_volume(x, tris):
    a, b, c = x[tris[:, 0]], x[tris[:, 1]], x[tris[:, 2]]
    return float(np.einsum('ij,ij->i', a, np.cross(b, c)).sum() / 6)


def orient_volume(x, faces, surfaces):
    """Flip (bool) per face of a volume so that its boundary is consistently oriented outwards."""
    tris = np.concatenate([surfaces[s] for s in faces])
    owner = np.concatenate([np.full(len(surfaces[s]), k) for k, s in enumerate(faces)])
    count, _ = edge_census(tris)
    problems = {'open_edges': int((count == 1).sum()), 'nonmanifold_edges': int((count > 2).sum())}
    # faces sharing an edge: the same direction along it means one of the two must be flipped
    e, t = edges_of(tris)
    key = np.sort(e, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    rel = {}
    for i, j in zip(order[:-1], order[1:]):
        if (key[i] == key[j]).all() and owner[t[i]] != owner[t[j]]:
            same = bool((e[i] == e[j]).all())
            rel.setdefault(owner[t[i]], []).append((owner[t[j]], same))
            rel.setdefault(owner[t[j]], []).append((owner[t[i]], same))
    flip = [None] * len(faces)
    conflicts = 0
    for start in range(len(faces)):
        if flip[start] is not None:
            continue
        flip[start] = False
        stack = [start]
        while stack:
            f = stack.pop()
            for g, same in rel.get(f, []):
                want = flip[f] ^ same
                if flip[g] is None:
                    flip[g] = want
                    stack.append(g)
                elif flip[g] != want:
                    conflicts += 1
    problems['orientation_conflicts'] = conflicts // 2
    oriented = np.concatenate([surfaces[s][:, ::-1] if fl else surfaces[s] for s, fl in zip(faces, flip)])
    vol = signed_volume(x, oriented)
    if vol < 0:
        flip = [not f for f in flip]
        vol = -vol
    return flip, vol, problems


def write_off(path, x, tris):
    used = np.unique(tris)
    new = np.full(len(x), -1)
    new[used] = np.arange(len(used))
    with open(path, 'w') as f:
        f.write('OFF\n%d %d 0\n' % (len(used), len(tris)))
        for p in x[used]:
            f.write('%.17g %.17g %.17g\n' % tuple(p))
        for t in new[tris]:
            f.write('3 %d %d %d\n' % tuple(t))


def read_stl(path):
    """Triangles of an STL file as (n, 3, 3) coordinates and the number of solids; a binary file may be
    several binary STLs one after the other (Gmsh's Mesh.Binary=1 with Mesh.StlOneSolidPerSurface)."""
    data = open(path, 'rb').read()
    if data[:5] == b'solid' and b'facet' in data[:1000]:
        text = data.decode('ascii', 'replace').split()
        v = [tuple(map(float, text[i + 1:i + 4])) for i, w in enumerate(text) if w == 'vertex']
        solids = sum(1 for w in text if w == 'endsolid')
        return np.array(v).reshape(-1, 3, 3), solids, 'ascii'
    tris, off, solids = [], 0, 0
    while off + 84 <= len(data):
        n = struct.unpack_from('<I', data, off + 80)[0]
        rec = np.frombuffer(data, dtype=np.dtype([('n', '<f4', 3), ('v', '<f4', (3, 3)), ('a', '<u2')]), count=n,
                            offset=off + 84)
        tris.append(rec['v'].astype(float))
        off += 84 + 50 * n
        solids += 1
    return np.concatenate(tris), solids, 'binary'


def check_stl(path):
    tri, solids, kind = read_stl(path)
    pts, idx = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
    tris = idx.reshape(-1, 3)
    degenerate = int(((tris[:, 0] == tris[:, 1]) | (tris[:, 1] == tris[:, 2]) | (tris[:, 0] == tris[:, 2])).sum())
    count, same_way = edge_census(tris)
    header_count = None
    if kind == 'binary':
        header_count = struct.unpack_from('<I', open(path, 'rb').read(84), 80)[0]
    r = {'file': path, 'encoding': kind, 'solids': solids, 'triangles': len(tris), 'vertices': len(pts),
         'open_edges': int((count == 1).sum()), 'nonmanifold_edges': int((count > 2).sum()),
         'mixed_orientation_edges': int(same_way.sum()), 'degenerate_triangles': degenerate}
    if header_count is not None:
        r['first_header_count'] = header_count
    return r


def main():
    msh, prefix, stls = sys.argv[1], sys.argv[2], sys.argv[3:]
    gmsh.initialize(['surfaces.py', '-v', '0'])
    gmsh.open(msh)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    x = coords.reshape(-1, 3)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    surfaces, names = {}, {}
    for _, s in gmsh.model.getEntities(2):
        types, _, nodes = gmsh.model.mesh.getElements(2, s)
        if any(t != 2 for t in types):
            raise SystemExit('%s: surface %d has elements other than 3-node triangles' % (msh, s))
        if len(types):
            surfaces[s] = index[nodes[0].astype(np.int64)].reshape(-1, 3)
    for dim in (2, 3):
        for _, p in gmsh.model.getPhysicalGroups(dim):
            for e in gmsh.model.getEntitiesForPhysicalGroup(dim, p):
                names[(dim, int(e))] = gmsh.model.getPhysicalName(dim, p)
    volumes = sorted(t for _, t in gmsh.model.getEntities(3))
    faces_of = {v: [int(s) for s in gmsh.model.getAdjacencies(3, v)[1]] for v in volumes}
    gmsh.finalize()
    missing = sorted({s for v in volumes for s in faces_of[v]} - set(surfaces))
    if missing:
        raise SystemExit('%s: faces %s of the volumes have no triangles (not in a physical surface?)' % (msh, missing))

    report = {'part': prefix.rsplit('/', 1)[-1], 'volumes': [], 'faces': len(surfaces), 'ok': True}
    outward = {}  # (volume, face) -> the face's triangles oriented outwards of the volume
    inward_faces = 0
    for v in volumes:
        flip, vol, problems = orient_volume(x, faces_of[v], surfaces)
        inward_faces += sum(flip)
        for s, fl in zip(faces_of[v], flip):
            outward[(v, s)] = surfaces[s][:, ::-1] if fl else surfaces[s]
        ok = not any(problems.values())
        report['ok'] &= ok
        report['volumes'].append(dict(tag=v, name=names.get((3, v), ''), faces=len(faces_of[v]), volume=round(vol, 3),
                                      gmsh_inward_faces=int(sum(flip)), closed_manifold=ok, **problems))
    report['gmsh_inward_faces'] = int(inward_faces)
    volumes_of = {}
    for v in volumes:
        for s in faces_of[v]:
            volumes_of.setdefault(s, []).append(v)
    # the part's boundary: the faces on one volume only
    boundary = np.concatenate([outward[(vs[0], s)] for s, vs in sorted(volumes_of.items()) if len(vs) == 1])
    count, same_way = edge_census(boundary)
    report['boundary'] = {'triangles': len(boundary), 'vertices': int(len(np.unique(boundary))),
                          'open_edges': int((count == 1).sum()), 'nonmanifold_edges': int((count > 2).sum()),
                          'mixed_orientation_edges': int(same_way.sum())}
    report['ok'] &= not (count != 2).any() and not same_way.any()
    lo, hi = x[np.unique(boundary)].min(axis=0), x[np.unique(boundary)].max(axis=0)
    report['bbox_diagonal'] = round(float(np.linalg.norm(hi - lo)), 4)
    write_off(prefix + '.off', x, boundary)
    if len(volumes) > 1:
        sub = {v: k + 1 for k, v in enumerate(volumes)}
        patches = {}
        for s, vs in sorted(volumes_of.items()):
            key = (sub[vs[0]], sub[vs[1]] if len(vs) > 1 else 0)
            patches.setdefault(key, []).append(outward[(vs[0], s)])
        with open(prefix + '.complex', 'w') as f:
            for k, (key, tris) in enumerate(sorted(patches.items())):
                name = '%s-patch%d.off' % (prefix, k + 1)
                write_off(name, x, np.concatenate(tris))
                f.write('%s %d %d\n' % (name.rsplit('/', 1)[-1], key[0], key[1]))
        report['patches'] = [list(k) for k in sorted(patches)]
        report['subdomains'] = {names.get((3, v), str(v)): sub[v] for v in volumes}
    report['stl'] = [check_stl(p) for p in stls]
    print(json.dumps(report))
    return 0 if report['ok'] else 1


if __name__ == '__main__':
    sys.exit(main())
