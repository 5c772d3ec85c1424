#!/usr/bin/env bash
# The CAD parts of bench/cad.sh (issue 23), exported as users export them from Gmsh: for every bench/cad/*.geo
# (OpenCASCADE solids with named Physical Surfaces and Volumes), the gmsh CLI makes a curvature-adapted surface
# mesh (Mesh.MeshSizeFromCurvature 24 elements per 2 pi, Mesh.MeshSizeMax = the bounding-box diagonal / 40: a few
# thousand to ~17,000 triangles per part) and writes, in OUT_DIR:
#   PART.msh                Gmsh 4.1 ASCII surface mesh: the triangles of the physical surfaces, the physical
#                           groups and their names, the volumes in $Entities (Mesh.SaveAll=0, the default)
#   PART.stl                ASCII STL, one `solid` block per CAD face (Mesh.StlOneSolidPerSurface=1)
#   PART-binary.stl         binary STL (Mesh.Binary=1), one solid (Mesh.StlOneSolidPerSurface=0: the binary
#                           format has room for one)
#   PART-binary-solids.stl  what Mesh.Binary=1 gives with Mesh.StlOneSolidPerSurface=1 left on: one complete
#                           binary STL per CAD face, concatenated (the first header counts the first face only)
# then, with surfaces.py (python3-gmsh, numpy):
#   PART.off                the part's boundary, closed and oriented outwards (faces on one volume only), for CGAL
#   PART.complex            parts of several volumes: the patches PART-patchK.off between two volumes with their
#                           subdomain indices, for hot_mesh3 --complex (Polyhedral_complex_mesh_domain_3)
#   PART.json               the checks: every volume's boundary closed, manifold, orientable; how many CAD faces
#                           Gmsh oriented inwards; per STL file its solids, open / non-manifold edges and the edges
#                           whose two triangles disagree in orientation (as a reader that welds vertices sees it)
# A part whose volumes are not closed and manifold stops the script (exit 1).
#
#   bench/cad/make-parts.sh OUT_DIR        env PARTS="flange csg": only these (default: every .geo)
# Idempotent: a part is remade only when an output is missing or older than its .geo, remap.inc, surfaces.py
# or this script. Needs the Debian packages gmsh and python3-gmsh.
set -euo pipefail
out=${1:?usage: bench/cad/make-parts.sh OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3   # Debian's python3-gmsh is for Debian's python
command -v gmsh >/dev/null || { echo "make-parts.sh: gmsh not found (apt-get install gmsh python3-gmsh)" >&2; exit 1; }
mkdir -p "$out"
parts=${PARTS:-$(cd "$here" && ls *.geo | sed 's/\.geo$//')}

# The bounding-box diagonal of a .geo's model (the mesh size bound is a fraction of it).
diagonal() {
  "$py" - "$1" <<'EOF'
import sys, gmsh
gmsh.initialize(['diagonal', '-v', '0'])
gmsh.open(sys.argv[1])
b = gmsh.model.getBoundingBox(-1, -1)
print('%.6g' % sum((b[k + 3] - b[k]) ** 2 for k in range(3)) ** 0.5)
EOF
}

for part in $parts; do
  geo=$here/$part.geo
  [ -f "$geo" ] || { echo "make-parts.sh: no part $geo" >&2; exit 1; }
  outputs=("$out/$part.msh" "$out/$part.stl" "$out/$part-binary.stl" "$out/$part-binary-solids.stl" "$out/$part.off" "$out/$part.json")
  fresh=1
  for f in "${outputs[@]}"; do
    for dep in "$geo" "$here/remap.inc" "$here/surfaces.py" "$0"; do
      [ -f "$f" ] && [ "$f" -nt "$dep" ] || fresh=0
    done
  done
  if [ "$fresh" = 1 ]; then continue; fi
  clmax=$("$py" -c "print('%.4g' % ($(diagonal "$geo") / 40))")
  mesh=(-2 -clcurv 24 -clmax "$clmax" -v 1)
  # gmsh meshes the same way every time: the four exports below hold the same triangles
  gmsh "$geo" "${mesh[@]}" -format msh41 -string "Mesh.SaveAll=0;" -o "$out/$part.msh"
  gmsh "$geo" "${mesh[@]}" -format stl -string "Mesh.StlOneSolidPerSurface=1;" -o "$out/$part.stl"
  gmsh "$geo" "${mesh[@]}" -format stl -bin -string "Mesh.StlOneSolidPerSurface=0;" -o "$out/$part-binary.stl"
  gmsh "$geo" "${mesh[@]}" -format stl -bin -string "Mesh.StlOneSolidPerSurface=1;" -o "$out/$part-binary-solids.stl"
  if ! "$py" "$here/surfaces.py" "$out/$part.msh" "$out/$part" "$out/$part.stl" "$out/$part-binary.stl" \
      "$out/$part-binary-solids.stl" >"$out/$part.json.tmp"; then
    cat "$out/$part.json.tmp" >&2
    echo "make-parts.sh: $part: a volume's boundary is not closed, manifold and orientable" >&2
    exit 1
  fi
  mv "$out/$part.json.tmp" "$out/$part.json"
done

# One line per part: what Gmsh exported and what the checks found.
"$py" - "$out" $parts <<'EOF'
import json, sys
out = sys.argv[1]
print('%-15s %6s %5s %7s %6s %8s %7s | %s' % ('part', 'faces', 'vols', 'tris', 'inward', 'diag', 'closed',
                                             'STL (solids: open / non-manifold / mixed-orientation edges)'))
for p in sys.argv[2:]:
    r = json.load(open('%s/%s.json' % (out, p)))
    stl = '  '.join('%s %d: %d/%d/%d' % (s['file'].rsplit('/', 1)[-1].replace(p, '', 1) or '.stl', s['solids'], s['open_edges'],
                                         s['nonmanifold_edges'], s['mixed_orientation_edges']) for s in r['stl'])
    print('%-15s %6d %5d %7d %6d %8.1f %7s | %s' % (p, r['faces'], len(r['volumes']), r['stl'][0]['triangles'],
                                                  r['gmsh_inward_faces'], r['bbox_diagonal'], 'yes' if r['ok'] else 'NO', stl))
EOF
