#!/usr/bin/env bash
# Graded meshes (issue 13): a disk and a ball whose sizing field is 3x finer near one point,
#   disk: h = 0.02 + 0.04 min(1, |x - (0.5, 0)|)        ball: h = 0.05 + 0.1 min(1, |x - (0.5, 0, 0)|)
# meshed by hot (the defaults) and by the ODT baseline of the same field and vertex count. Prints, per mesh:
# vertices, the median of edge length / h overall and in 5 bands of h (radial bands about the point), the worst
# band's deviation from the overall median, outcentred simplices, and the L2 Hodge-star errors of every star
# (linear test functions, hot stats --metrics).
#
#   bench/graded.sh [BUILD_DIR]    (ball: 6000 vertices)
set -euo pipefail
build=${1:-build}
out=${OUT_DIR:-$build/graded}
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mkdir -p "$out"
disk="0.02 + 0.04*min(1, sqrt((x-0.5)^2+y^2))"
ball="0.05 + 0.1*min(1, sqrt((x-0.5)^2+y^2+z^2))"
printf "%-10s %8s %7s %-38s %7s %6s  %s\n" mesh vertices median "band medians (fine -> coarse)" worst outc "star errors (L2, linear)"
for case in disk:hot disk:odt ball:hot ball:odt; do
  dom=${case%%:*}; method=${case##*:}
  if [ "$dom" = disk ]; then field=$disk; count=(); else field=$ball; count=(--vertices 6000); fi
  "$build/hot" optimize --domain "$dom" --size "$field" "${count[@]}" --method "$method" -o "$out/$dom-$method.mesh" \
    --report "$out/$dom-$method.json" -q
  "$build/hot" stats "$out/$dom-$method.mesh" --metrics --json > "$out/$dom-$method.stats.json"
  "$py" - "$out/$dom-$method.json" "$out/$dom-$method.stats.json" "$dom-$method" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
z = r["sizing"]
bands = " ".join("%.3f" % b["median_ratio"] for b in z["bands"])
errs = s["dec"]["star_errors"]
stars = " ".join("*%s %.4g" % (k[-1], errs[k]["linear"]["l2"]) for k in sorted(errs))
print("%-10s %8d %7.3f %-38s %6.1f%% %6d  %s" % (sys.argv[3], s["vertices"], z["median_length_over_size"], bands,
      100 * z["worst_band_deviation"], s["outcentered"], stars))
PY
done
