#!/usr/bin/env bash
# The CGAL Mesh_3 baseline of bench/cad.sh for any closed OFF surface (or polyhedral complex), at a given vertex
# count: the mesh of
#   hot_mesh3 --domain FILE.off --features --optimize odt --iterations 0 --size H        (FILE.off)
#   hot_mesh3 --domain FILE.complex --complex --optimize odt --iterations 0 --size H     (FILE.complex: patches
#                                       with their two subdomains, as make-parts.sh writes them; see hot_mesh3)
# i.e. detect_features(60), protecting balls (edge_size = EDGE_RATIO H), facet_size = cell_size = H,
# facet_distance H/10, then odt_optimize_mesh_3 with CGAL's defaults (no iteration limit, convergence 0.02,
# freeze 0.01), whose vertex count is within 3% of N; H is found as bench/features_baseline.sh finds it
# (bisection, safeguarded log-log secant), starting at the bounding-box diagonal / 15, on the refinement alone
# until its count is within 3%, then on refinement + ODT (ODT adds no vertex, but the complex may lose some: a
# thin wall's vertices whose cells ODT moved out of the domain; counted are the vertices of the complex's cells).
# Where no size gets down to N (a part whose features need more protecting balls than N: a thin plate, whose
# balls are bounded by its thickness; the same count for every size above some bound), the smallest count is
# taken instead, once the size exceeds the diagonal (meshed at a quarter of the diagonal), and the JSON says
# "within_3pct": false. Where odt_optimize_mesh_3 crashes (CGAL 5.5.1 segfaults on the thin plate at sizes of 30
# and more), the size is shrunk by 10% and the search goes on (at most 15 times): "odt_failed_sizes" lists them.
# The last run, refinement + ODT, is timed with /usr/bin/time: cpu_seconds is its user + system time (the whole
# process: reading the surface, detecting features, refining, ODT, writing).
# Writes OUT_DIR/NAME-cgal.mesh (+ .sol: the protecting balls' weights) and OUT_DIR/NAME-cgal.json (hot_mesh3's
# JSON plus name, size, n_target, cpu_seconds), and prints one line per surface.
#
#   bench/cad/cgal_baseline.sh BUILD_DIR N FILE.off|FILE.complex...
#   env: MESH3      the hot_mesh3 binary (default BUILD_DIR/hot_mesh3; built there, -j1, if missing)
#        OUT_DIR    where the meshes go (default BUILD_DIR/cad_baseline)
#        EDGE_RATIO edge_size / H (default 1, as bench/features_baseline.sh; CGAL's example uses 0.5)
#        SEED       CGAL's random seed (default 1)
#        FORCE=1    redo a surface whose NAME-cgal.json is there (for this N, ratio, seed, newer than the
#                   surface, hot_mesh3 and this script)
set -euo pipefail
build=${1:?usage: bench/cad/cgal_baseline.sh BUILD_DIR N FILE.off|FILE.complex...}
n_target=${2:?usage: bench/cad/cgal_baseline.sh BUILD_DIR N FILE.off|FILE.complex...}
shift 2
mesh3=${MESH3:-$build/hot_mesh3}
out_dir=${OUT_DIR:-$build/cad_baseline}
ratio=${EDGE_RATIO:-1}
seed=${SEED:-1}
py=python3
here_bench=$(cd "$(dirname "$0")/.." && pwd)  # bench/: size_search.py
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
[ -x "$mesh3" ] || cmake --build "$build" --target hot_mesh3 -j1 >/dev/null
mkdir -p "$out_dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

json() { "$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# The bounding-box diagonal of an OFF file, or of all the patches of a .complex list.
diagonal() { "$py" "$here_bench/size_search.py" diagonal "$1"; }

# The next size (as bench/features_baseline.sh): bisection in log(size) between the sizes known to give too
# many (lo) and too few (hi) vertices, at the log-log secant point when it falls in the middle 80% of the
# bracket; outside a bracket, the power law vertices ~ size^-3.
next_size() { "$py" "$here_bench/size_search.py" next "$@"; }  # size n lo n_lo hi n_hi target

printf "%-16s %9s %8s %8s %9s %8s %8s\n" surface size vertices tets polylines cpu_s odt_s   # vertices*: not within 3%
status=0
for file in "$@"; do
  name=$(basename "$file"); name=${name%.off}; name=${name%.complex}
  result=$out_dir/$name-cgal.json
  mode=(--features)
  case $file in *.complex) mode=(--complex) ;; esac
  if [ "${FORCE:-0}" != 1 ] && [ -f "$result" ] && [ "$result" -nt "$file" ] && [ "$result" -nt "$mesh3" ] &&
     [ "$result" -nt "$0" ] &&
     "$py" -c "import json, sys; d = json.load(open(sys.argv[1])); sys.exit((d['n_target'], d['edge_ratio'], d['seed']) !=
               (int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])))" "$result" "$n_target" "$ratio" "$seed"; then
    :  # cached
  else
    diag=$(diagonal "$file")
    size=$("$py" -c "print('%.6g' % ($diag / 15))")
    lo=0 nlo=0 hi=0 nhi=0 found=0 within=True opt=none failed=""
    for step in $(seq 1 60); do
      rc=0
      if [ "$opt" = odt ]; then
        /usr/bin/time -f "%U %S" -o "$tmp/time" "$mesh3" --domain "$file" "${mode[@]}" --edge-size-ratio "$ratio" \
          --seed "$seed" --optimize odt --iterations 0 --size "$size" -o "$tmp/m.mesh" >"$tmp/out.json" 2>"$tmp/err" || rc=$?
      else
        "$mesh3" --domain "$file" "${mode[@]}" --edge-size-ratio "$ratio" --seed "$seed" --optimize none --size "$size" \
          -o "$tmp/m.mesh" >"$tmp/out.json" 2>"$tmp/err" || rc=$?
      fi
      if [ "$rc" != 0 ]; then
        echo "cgal_baseline.sh: $file: hot_mesh3 --optimize $opt --size $size failed (exit $rc) $(head -c 300 "$tmp/err")" >&2
        [ "$opt" = odt ] && [ "$(echo $failed | wc -w)" -lt 15 ] || break
        failed="$failed $size"
        size=$("$py" -c "print('%.6g' % ($size * 0.9))")
        continue
      fi
      n=$(json "$tmp/out.json" 'd["vertices"]')
      if [ "$within" = False ]; then found=1; break; fi   # the floor, meshed
      if "$py" -c "import sys; sys.exit(0 if abs($n - $n_target) <= 0.03 * $n_target else 1)"; then
        if [ "$opt" = odt ]; then found=1; break; fi
        # the size of the refinement; now with ODT, searching on from a new bracket (ODT may leave vertices
        # out of the complex: a thin wall's, whose cells it moved out of the domain)
        opt=odt lo=0 nlo=0 hi=0 nhi=0
        continue
      fi
      if [ "$n" -gt "$n_target" ]; then lo=$size nlo=$n; else hi=$size nhi=$n; fi
      if [ "$hi" = 0 ] && "$py" -c "import sys; sys.exit(0 if $size > $diag else 1)"; then
        # the floor: as few vertices as the features allow; meshed (with ODT) at a quarter of the diagonal
        within=False opt=odt
        size=$("$py" -c "print('%.6g' % ($diag / 4))")
        continue
      fi
      size=$(next_size "$size" "$n" "$lo" "$nlo" "$hi" "$nhi" "$n_target")
    done
    if [ "$found" != 1 ]; then
      echo "cgal_baseline.sh: $file: no size within 3% of $n_target vertices (last: size $size, ${n:-no} vertices)" >&2
      status=1
      continue
    fi
    mv "$tmp/m.mesh" "$out_dir/$name-cgal.mesh"
    mv "$tmp/m.sol" "$out_dir/$name-cgal.sol"
    "$py" - "$tmp/out.json" "$tmp/time" "$name" "$file" "$size" "$n_target" "$ratio" "$seed" "$within" "$failed" >"$result" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
u, s = map(float, open(sys.argv[2]).read().split()[-2:])
d.update(name=sys.argv[3], file=sys.argv[4], size=float(sys.argv[5]), n_target=int(sys.argv[6]),
         edge_ratio=float(sys.argv[7]), seed=int(sys.argv[8]), cpu_seconds=round(u + s, 2),
         within_3pct=sys.argv[9] == 'True', odt_failed_sizes=[float(x) for x in sys.argv[10].split()])
print(json.dumps(d))
EOF
  fi
  printf "%-16s %9s %8s %8s %9s %8s %8s\n" "$name" "$(json "$result" 'd["size"]')" \
    "$(json "$result" 'str(d["vertices"]) + ("" if d.get("within_3pct", True) else "*")')" \
    "$(json "$result" 'd["tetrahedra"]')" "$(json "$result" 'd.get("feature_polylines", "-")')" \
    "$(json "$result" 'd["cpu_seconds"]')" "$(json "$result" 'd["seconds_optimize"]')"
done
exit $status
