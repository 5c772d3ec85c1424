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
#   env SEEDS="1 2 3 4": hot once per seed (one row each, against the same CGAL mesh), then per domain the
#   mean, the worst ratio and the worst of the other columns over the seeds (default SEEDS=1)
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
seeds=${SEEDS:-1}
nseeds=$(echo $seeds | wc -w)
for d in box cube fandisk anchor; do
  spec=$d; [ "$d" = box ] || spec="$data/$d.off"
  name=$d; [ "$d" = box ] && name=box
  "$build/hot" stats "$out/$name-mesh3-odt.mesh" --json > "$out/$d-cgal.stats.json"
  reports=()
  for seed in $seeds; do
    tag=$d; [ "$nseeds" -gt 1 ] && tag=$d-s$seed
    /usr/bin/time -f "%U %S" -o "$out/$tag.time" "$build/hot" optimize --domain "$spec" --vertices "$n" --seed "$seed" \
      -o "$out/$tag-hot.mesh" --report "$out/$tag-hot.json" -q
    reports+=("$out/$tag-hot.json" "$out/$tag.time")
  done
  "$py" - "$out/$d-cgal.stats.json" "$d" "${reports[@]}" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); d = sys.argv[2]
rows = []
for rep, tim in zip(sys.argv[3::2], sys.argv[4::2]):
    r = json.load(open(rep)); u, s = map(float, open(tim).read().split()[:2])
    f = r["features"]; fin = r["final"]
    rows.append((fin["vertices"], fin["outcentered"], fin["outcentered"] / max(1, c["outcentered"]), fin["hidden_vertices"],
                 f["missing_chain_edges"], f["chain_edges"], f["hausdorff_relative"], f["longest_edge_over_target"], u + s,
                 r.get("feature_fit", ""), r.get("seed", "")))
fmt = "%-12s %8d %10d %10d %6.2f %7d %4d/%-4d %10.2g %9.2f %7.1f %6s"
for v, o, ratio, hid, mis, ch, hd, lg, cpu, fit, seed in rows:
    print(fmt % (d if len(rows) == 1 else "%s s%s" % (d, seed), v, o, c["outcentered"], ratio, hid, mis, ch, hd, lg, cpu, fit))
if len(rows) > 1:
    n = len(rows)
    print(("%-12s %8s %10.0f %10d %6.2f %7d %4d/%-4s %10.2g %9.2f %7.1f   (mean outcentred, worst of the rest; ratio of the mean, worst %.2f)")
          % (d + " all", "", sum(r[1] for r in rows) / n, c["outcentered"], sum(r[1] for r in rows) / n / max(1, c["outcentered"]),
             max(r[3] for r in rows), max(r[4] for r in rows), "", max(r[6] for r in rows), max(r[7] for r in rows),
             sum(r[8] for r in rows) / n, max(r[2] for r in rows)))
PY
done
echo "(CGAL meshes and sizes: $out/baseline.txt)"
