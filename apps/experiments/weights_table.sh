#!/usr/bin/env bash
# Weight-only dual improvement (hot weights) on real meshes: CGAL's hand.off (surface), Tetrahedral_remeshing
# sphere.mesh (tets) and a CGAL Mesh_3 ODT ball; prints outcentred simplices, negative dual edges, minimum dual
# edge and far circumcentres (0.5% of the bbox diagonal) before and after, for each method.
#   apps/experiments/weights_table.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${1:-build}
bash scripts/fetch-test-data.sh
cmake --build "$B" --target hot hot_mesh3 >/dev/null
OUT=out/weights_table; mkdir -p "$OUT"
[ -f "$OUT/odt_ball.mesh" ] || "$B/hot_mesh3" --domain ball --size 0.12 --optimize odt -o "$OUT/odt_ball.mesh" >/dev/null
meshes="data/external/data/meshes/hand.off data/external/examples/Tetrahedral_remeshing/data/sphere.mesh $OUT/odt_ball.mesh"
printf "%-14s %-22s %12s %12s %12s %14s %10s\n" mesh method outcentred neg_dual min_dual far_0.5% seconds
for m in $meshes; do
  name=$(basename "$m"); name=${name%.*}
  d=$(  "$B/hot" stats --json "$m" | python3 -c 'import json,sys; print(json.load(sys.stdin)["dim"])')
  for method in "--method exact" "--star 1" "--star 2" "--method exact --keep-regular"; do
    "$B/hot" weights "$m" -o "$OUT/$name.weighted.mesh" --report "$OUT/$name.json" $method >/dev/null 2>&1
    python3 - "$OUT/$name.json" "$name" "$method" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); b, a = r["before"], r["after"]
f = lambda k: "%d -> %d" % (b[k], a[k])
print("%-14s %-22s %12s %12s %12s %14s %10.3f" % (sys.argv[2], sys.argv[3].replace("--method ", "").replace("--", ""),
      f("outcentered"), f("negative_dual_edges"), "%.2g->%.2g" % (b["min_dual_edge"], a["min_dual_edge"]),
      f("far_circumcenters"), r["seconds"]))
PY
  done
done
