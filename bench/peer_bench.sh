#!/usr/bin/env bash
# hot optimize with its defaults against the peer, CGAL Mesh_3 (refinement + odt_optimize_mesh_3, CGAL's
# defaults: convergence 0.02, freeze 0.01), on the unit ball at the same vertex count, in the same run.
# Prints CPU time (user + sys of the whole process, /usr/bin/time), wall time and peak memory (maximum resident set)
# of each, their ratios, and the
# quality of both meshes (outcentred tetrahedra, min dual edge, dihedral range, hidden vertices) as
# `hot stats --json` measures it (CGAL's mesh unweighted, as CGAL's ODT leaves it).
#
#   bench/peer_bench.sh [BUILD_DIR] [SIZE ...]      sizes are CGAL Mesh_3 edge sizes; default 0.104 0.0575 0.0338
#                                                   (~3.4K, ~20K, ~100K vertices; 0.0146: ~1M, the scale
#                                                   run of docs/scale.md)
set -euo pipefail
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(0.104 0.0575 0.0338)
cmake --build "$build" --target hot hot_mesh3 >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# cpu seconds, wall seconds, peak resident MB of a command (its stdout to $tmp/out)
timed() {
  /usr/bin/time -f "%U %S %e %M" -o "$tmp/time" "$@" >"$tmp/out" 2>"$tmp/err" || { cat "$tmp/err" >&2; return 1; }
  awk '{printf "%.3f %.3f %.0f\n", $1 + $2, $3, $4 / 1024}' "$tmp/time"
}
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

printf "%-8s %7s | %9s %9s %8s | %9s %9s %8s | %7s %7s | %10s %10s | %10s %10s | %15s %15s | %6s | %s\n" \
  size vertices cgal_cpu cgal_wall cgal_MB hot_cpu hot_wall hot_MB cpu_x wall_x outc_cgal outc_hot min_dual_cgal \
  min_dual_hot dihedral_cgal dihedral_hot hidden stop
for h in "${sizes[@]}"; do
  read -r ccpu cwall cmem < <(timed "$build/hot_mesh3" --domain ball --size "$h" --optimize odt -o "$tmp/cgal.mesh")
  nv=$(json "$tmp/out" 'd["vertices"]')
  "$build/hot" stats --json "$tmp/cgal.mesh" >"$tmp/cgal.json"
  read -r hcpu hwall hmem < <(timed "$build/hot" optimize --domain ball --vertices "$nv" --seed 1 -q -o "$tmp/hot.mesh" \
                               --report "$tmp/hot.json")
  "$build/hot" stats --json "$tmp/hot.mesh" >"$tmp/hotstats.json"
  dih() { json "$1" '"%.1f-%.1f" % (d.get("min_dihedral", float("nan")), d.get("max_dihedral", float("nan")))'; }
  printf "%-8s %7s | %9s %9s %8s | %9s %9s %8s | %7.2f %7.2f | %10s %10s | %10.3g %10.3g | %15s %15s | %6s | %s\n" \
    "$h" "$nv" "$ccpu" "$cwall" "$cmem" "$hcpu" "$hwall" "$hmem" \
    "$(python3 -c "print($hcpu / $ccpu)")" "$(python3 -c "print($hwall / $cwall)")" \
    "$(json "$tmp/cgal.json" 'd["outcentered"]')" "$(json "$tmp/hotstats.json" 'd["outcentered"]')" \
    "$(json "$tmp/cgal.json" 'd["min_dual_edge"]')" "$(json "$tmp/hotstats.json" 'd["min_dual_edge"]')" \
    "$(dih "$tmp/cgal.json")" "$(dih "$tmp/hotstats.json")" \
    "$(json "$tmp/hotstats.json" 'd["hidden_vertices"]')" "$(json "$tmp/hot.json" 'd["stop_reason"]')"
done
