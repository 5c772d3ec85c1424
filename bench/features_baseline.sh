#!/usr/bin/env bash
# The CGAL Mesh_3 baseline with feature protection, at a given vertex count: for the box [-1,1]^3 and the CGAL
# demo surfaces cube.off, fandisk.off and anchor.off, the mesh of
#   hot_mesh3 --domain D --features --optimize odt --iterations 0 --size H
# (detect_features(60), protecting balls with edge_size = H, odt_optimize_mesh_3 with CGAL's defaults: no
# iteration limit, convergence 0.02, freeze 0.01) whose vertex count is within 3% of N, H found by bisection
# (safeguarded log-log secant) on --size. Writes OUT_DIR/<name>-mesh3-odt.mesh (+ .sol: the protecting balls'
# weights) and prints domain, size (pass it to hot_mesh3 to reproduce the mesh exactly), vertices, tetrahedra,
# feature polylines, seconds (Mesh_3 refinement + ODT) and, with `hot stats --json` (if the hot binary exists),
# the outcentred tetrahedra (of the weighted mesh) and the longest edge.
#
#   bench/features_baseline.sh [BUILD_DIR] [N]     BUILD_DIR default build, N default 2000
#   env: DATA     the CGAL demo meshes (default data/external/data/meshes, after `make data`)
#        OUT_DIR  where the meshes go (default BUILD_DIR/features_baseline)
#        HOT      the hot binary for the stats (default BUILD_DIR/hot)
# hot_mesh3 is not in `all` (a Mesh_3 translation unit takes minutes and 3 GB): built here if missing, -j1.
set -euo pipefail
build=${1:-build}
n_target=${2:-2000}
data=${DATA:-data/external/data/meshes}
out_dir=${OUT_DIR:-$build/features_baseline}
hot=${HOT:-$build/hot}
py=python3
here_bench=$(cd "$(dirname "$0")" && pwd)  # bench/: size_search.py
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
[ -x "$build/hot_mesh3" ] || cmake --build "$build" --target hot_mesh3 -j1 >/dev/null
mkdir -p "$out_dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

json() { "$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# The bounding-box diagonal of an OFF file (the first size tried is a fifteenth of it).
off_diagonal() { "$py" "$here_bench/size_search.py" diagonal "$1"; }

# The next size: bisection in log(size) between the sizes known to give too many (lo) and too few (hi)
# vertices, at the log-log secant point when it falls in the middle 80% of the bracket; outside a bracket,
# the power law vertices ~ size^-3.
next_size() { "$py" "$here_bench/size_search.py" next "$@"; }  # size n lo n_lo hi n_hi target

longest_edge() {
  "$py" - "$1" <<'EOF'
import sys
tok = open(sys.argv[1]).read().split()
v, t, i = [], [], 0
while i < len(tok):
    if tok[i] == 'Vertices':
        m = int(tok[i + 1]); v = [tuple(map(float, tok[i + 2 + 4 * k:i + 5 + 4 * k])) for k in range(m)]; i += 2 + 4 * m
    elif tok[i] == 'Tetrahedra':
        m = int(tok[i + 1]); t = [tuple(int(x) - 1 for x in tok[i + 2 + 5 * k:i + 6 + 5 * k]) for k in range(m)]; i += 2 + 5 * m
    else:
        i += 1
edges = {(min(a, b), max(a, b)) for c in t for a in c for b in c if a != b}
print('%.4g' % max(sum((v[a][k] - v[b][k]) ** 2 for k in range(3)) ** 0.5 for a, b in edges))
EOF
}

printf "%-12s %9s %8s %8s %9s %8s | %11s %8s\n" domain size vertices tets polylines seconds outcentred longest
for domain in box cube.off fandisk.off anchor.off; do
  name=${domain%.off}
  if [ "$domain" = box ]; then path=box; diag=3.4641; else path=$data/$domain; diag=$(off_diagonal "$path"); fi
  mesh=$out_dir/$name-mesh3-odt.mesh
  # Search on the refinement alone (ODT moves vertices, it adds none), then confirm with ODT, searching on.
  size=$("$py" -c "print('%.6g' % ($diag / 15))")
  lo=0 nlo=0 hi=0 nhi=0 found=0 opt=none
  for step in $(seq 1 40); do
    "$build/hot_mesh3" --domain "$path" --features --optimize "$opt" --iterations 0 --size "$size" \
      -o "$tmp/m.mesh" >"$tmp/out.json" 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
    n=$(json "$tmp/out.json" 'd["vertices"]')
    if "$py" -c "import sys; sys.exit(0 if abs($n - $n_target) <= 0.03 * $n_target else 1)"; then
      if [ "$opt" = odt ]; then found=1; break; fi
      opt=odt
      continue
    fi
    if [ "$n" -gt "$n_target" ]; then lo=$size nlo=$n; else hi=$size nhi=$n; fi
    size=$(next_size "$size" "$n" "$lo" "$nlo" "$hi" "$nhi" "$n_target")
  done
  if [ "$found" != 1 ]; then
    echo "$domain: no size within 3% of $n_target vertices (last: size $size, $n vertices)" >&2
    continue
  fi
  mv "$tmp/m.mesh" "$mesh"
  mv "$tmp/m.sol" "${mesh%.mesh}.sol"
  outc=- longest=-
  if [ -x "$hot" ]; then
    "$hot" stats "$mesh" --json >"$tmp/stats.json"
    outc=$(json "$tmp/stats.json" 'd.get("outcentered", d.get("outcentred"))')
    longest=$(json "$tmp/stats.json" 'd.get("max_edge", d.get("longest_edge", "-"))')
  fi
  [ "$longest" = - ] && longest=$(longest_edge "$mesh")
  printf "%-12s %9s %8s %8s %9s %8.2f | %11s %8s\n" "$domain" "$size" "$n" \
    "$(json "$tmp/out.json" 'd["tetrahedra"]')" "$(json "$tmp/out.json" 'd["feature_polylines"]')" \
    "$(json "$tmp/out.json" 'd["seconds_mesh"] + d["seconds_optimize"]')" "$outc" "$longest"
done
