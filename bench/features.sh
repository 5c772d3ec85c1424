#!/usr/bin/env bash
# Sharp features, hot against CGAL Mesh_3 with feature protection at the same vertex count (issue 13): for the
# box and CGAL's demo surfaces cube.off, fandisk.off, anchor.off,
#   hot optimize --domain D --vertices N          (the defaults: ODT then HOT to convergence, features kept)
# beside bench/features_baseline.sh's CGAL mesh (detect_features(60), protecting balls, odt_optimize_mesh_3 to
# convergence) of the same vertex count (+-3%). Prints, per domain: vertices, outcentred tetrahedra of both and
# their ratio, hidden vertices, missing chain edges / chain edges along the features, the features' Hausdorff
# distance relative to the bounding-box diagonal, the longest edge over the target size, hot's CPU seconds, and
# the feature fit --feature-fit auto chose (chords / exact).
#
#   bench/features.sh [BUILD_DIR] [N]      BUILD_DIR default build, N default 2000; env DATA as features_baseline.sh
set -euo pipefail
build=${1:-build}
n=${2:-2000}
data=${DATA:-data/external/data/meshes}
out=${OUT_DIR:-$build/features}
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mkdir -p "$out"
OUT_DIR="$out" DATA="$data" bash "$(dirname "$0")/features_baseline.sh" "$build" "$n" > "$out/baseline.txt"
printf "%-12s %8s %10s %10s %6s %7s %9s %10s %9s %7s %6s\n" domain vertices hot_outc cgal_outc ratio hidden missing hausdorff longest/h cpu_s fit
for d in box cube fandisk anchor; do
  spec=$d; [ "$d" = box ] || spec="$data/$d.off"
  /usr/bin/time -f "%U %S" -o "$out/$d.time" "$build/hot" optimize --domain "$spec" --vertices "$n" -o "$out/$d-hot.mesh" \
    --report "$out/$d-hot.json" -q
  name=$d; [ "$d" = box ] && name=box
  "$build/hot" stats "$out/$name-mesh3-odt.mesh" --json > "$out/$d-cgal.stats.json"
  "$py" - "$out/$d-hot.json" "$out/$d-cgal.stats.json" "$out/$d.time" "$d" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); c = json.load(open(sys.argv[2]))
u, s = map(float, open(sys.argv[3]).read().split()[:2])
f = r["features"]; fin = r["final"]
print("%-12s %8d %10d %10d %6.2f %7d %4d/%-4d %10.2g %9.2f %7.1f %6s" % (
    sys.argv[4], fin["vertices"], fin["outcentered"], c["outcentered"], fin["outcentered"] / max(1, c["outcentered"]),
    fin["hidden_vertices"], f["missing_chain_edges"], f["chain_edges"], f["hausdorff_relative"],
    f["longest_edge_over_target"], u + s, r.get("feature_fit", "")))
PY
done
echo "(CGAL meshes and sizes: $out/baseline.txt)"
