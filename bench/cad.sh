#!/usr/bin/env bash
# A user's own CAD part (issue 23): hot against CGAL Mesh_3 on CAD-like parts made with Gmsh's OpenCASCADE
# kernel (bench/cad/*.geo: an L-bracket, a flange, a thin plate, a chamfered box, a bent pipe, the CSG part, a
# filleted block, a two-volume fragment, a gear, a ribbed bracket, a pillow block), exported as users export them
# (bench/cad/make-parts.sh: PART.stl ASCII with one solid per CAD face, PART-binary.stl, PART-binary-solids.stl,
# PART.msh, and PART.off / PART.complex for CGAL), plus CGAL's fandisk.off and anchor.off when DATA has them.
# Per part:
#   CGAL   bench/cad/cgal_baseline.sh: detect_features(60) + protecting balls + odt_optimize_mesh_3 to
#          convergence, the size bisected to N vertices +-3% (a two-volume part: Polyhedral_complex_mesh_domain_3)
#   hot    hot optimize --domain PART.stl --vertices NV (NV = CGAL's vertex count; the defaults: ODT then HOT to
#          convergence, features kept), run twice in the same folder (the second run must succeed too: 'rerun'
#          says ok, 'ok*' if its mesh differs from the first's, or FAIL), and a short run (--iterations 1
#          --init-iterations 1 --no-refine) on each other form of the part to see whether hot accepts it
# where hot's mesh has more than 3% more or fewer vertices than CGAL's (the automatic sizing's vertices), CGAL
# again at hot's count (OUT_DIR/cgal-at-hot), against which the outcentred ratio is then taken (marked ^);
# and prints a markdown table: vertices, CPU seconds (user + system, /usr/bin/time: the whole process, reading
# and writing included; hot is multithreaded, Mesh_3 is not) and outcentred tetrahedra of both with hot/CGAL
# ratios, tetrahedra, hot's hidden vertices, missing feature chain edges, longest edge / target size, the
# minimum dihedral angles (hot stats --json), boundary patches and subdomains (hot: if its report or stats have
# such keys; '-' where a key is absent), which forms hot accepts, the rerun ('-' when it failed as the first run
# did), and hot's error where it failed (every error verbatim below the table); then the mean and the max of
# the ratios. A CGAL vertex count marked * is not within 3% of N: the part's features need more protecting balls.
# Numbers marked + are bench/cad/mesh_stats.py's, for a mesh hot stats refused (its error is listed).
#
#   bench/cad.sh [BUILD_DIR] [N]        BUILD_DIR default build, N default 3000
#   env: HOT    the hot binary (default BUILD_DIR/hot)         MESH3  hot_mesh3 (default BUILD_DIR/hot_mesh3)
#        SEEDS  "1 2 3": hot once per seed, one row each, against the same CGAL mesh (default 1)
#        PARTS  "flange csg": a subset of the parts (default all; fandisk and anchor are parts too)
#        DATA   CGAL's demo meshes (default data/external/data/meshes, after `make data`)
#        OUT_DIR  default BUILD_DIR/cad (parts in OUT_DIR/parts, cached; CGAL meshes in OUT_DIR/cgal, cached for
#                 the same N; hot's in OUT_DIR/hot)
#        HOT_TIMEOUT  seconds one hot run may take (default 1800)
#        FORMS=0 / RERUN=0  skip the short runs on the other forms / the second run (at 20,000 vertices they are
#                 four short runs and a whole run more per part; the 3,000-vertex table checks both)
# hot failing on a part is a row with its error, not a stop; the exit code is 0 unless a tool is missing.
set -euo pipefail
build=${1:-build}
n=${2:-3000}
here=$(cd "$(dirname "$0")" && pwd)
hot=${HOT:-$build/hot}
mesh3=${MESH3:-$build/hot_mesh3}
data=${DATA:-data/external/data/meshes}
out=${OUT_DIR:-$build/cad}
seeds=${SEEDS:-1}
timeout_s=${HOT_TIMEOUT:-1800}
forms=${FORMS:-1}    # 0: no short runs on the other forms (the 'accepts' columns say '-')
rerun=${RERUN:-1}    # 0: no second run in the same folder (the 'rerun' column says '-')
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
[ -x "$hot" ] || { echo "cad.sh: no hot binary at $hot (set HOT=...)" >&2; exit 1; }
mkdir -p "$out/parts" "$out/cgal" "$out/hot"

all_parts=$(cd "$here/cad" && ls *.geo | sed 's/\.geo$//')
parts=${PARTS:-$all_parts fandisk anchor}
geo_parts=() demo_parts=()
for p in $parts; do
  if [ -f "$here/cad/$p.geo" ]; then geo_parts+=("$p")
  elif [ -f "$data/$p.off" ]; then demo_parts+=("$p")
  else echo "cad.sh: no part $p (bench/cad/$p.geo or $data/$p.off): skipped" >&2
  fi
done
[ ${#geo_parts[@]} -gt 0 ] && PARTS="${geo_parts[*]}" bash "$here/cad/make-parts.sh" "$out/parts" >"$out/parts.txt"

# CGAL: one mesh per part at N vertices (cached by cgal_baseline.sh)
cgal_inputs=()
for p in "${geo_parts[@]}"; do
  if [ -f "$out/parts/$p.complex" ]; then cgal_inputs+=("$out/parts/$p.complex"); else cgal_inputs+=("$out/parts/$p.off"); fi
done
for p in "${demo_parts[@]}"; do cgal_inputs+=("$data/$p.off"); done
MESH3="$mesh3" OUT_DIR="$out/cgal" bash "$here/cad/cgal_baseline.sh" "$build" "$n" "${cgal_inputs[@]}" >"$out/cgal.txt" ||
  echo "cad.sh: the CGAL baseline failed on some part (see above); those rows have no CGAL numbers" >&2

# One hot run: CMD... with stderr, exit code and CPU time kept under OUT/hot/TAG.{err,rc,time}.
run_hot() {  # tag args...
  local tag=$1; shift
  local rc=0
  /usr/bin/time -f "%U %S" -o "$out/hot/$tag.time" timeout "$timeout_s" "$hot" "$@" 2>"$out/hot/$tag.err" || rc=$?
  [ "$rc" = 124 ] && echo "timeout after ${timeout_s} s" >>"$out/hot/$tag.err"
  echo "$rc" >"$out/hot/$tag.rc"
}

# hot stats MESH.mesh --json into OUT.json; where hot stats refuses the mesh (a zero-volume tetrahedron in a CGAL
# ODT mesh), its error goes to OUT.err and bench/cad/mesh_stats.py counts the same numbers.
stats_of() {  # mesh-without-.mesh out-without-.json
  rm -f "$2.err"
  if ! "$hot" stats "$1.mesh" --json >"$2.json" 2>"$2.err.tmp"; then
    mv "$2.err.tmp" "$2.err"
    "$py" "$here/cad/mesh_stats.py" "$1.mesh" "$1.sol" >"$2.json" || rm -f "$2.json"
  fi
  rm -f "$2.err.tmp"
}

rows=()
for p in "${geo_parts[@]}" "${demo_parts[@]}"; do
  if [ -f "$here/cad/$p.geo" ]; then dom=$out/parts/$p.stl; else dom=$data/$p.off; fi
  cgal=$out/cgal/$p-cgal.json
  nv=$n
  rm -f "$out/cgal/$p-cgal".stats.*
  # (a CGAL mesh of another N, left from an earlier run, is not this row's)
  if [ -f "$cgal" ] && "$py" -c "import json,sys; sys.exit(json.load(open(sys.argv[1]))['n_target'] != $n)" "$cgal"; then
    nv=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['vertices'])" "$cgal")
    stats_of "$out/cgal/$p-cgal" "$out/cgal/$p-cgal.stats"
  fi
  # the other forms of the part: does hot accept them? (a short run: reading, features, sampling, one step)
  if [ -f "$here/cad/$p.geo" ] && [ "$forms" = 1 ]; then
    for form in binary.stl binary-solids.stl msh off; do
      case $form in binary*) f=$out/parts/$p-$form ;; *) f=$out/parts/$p.$form ;; esac
      run_hot "$p.form-$form" optimize --domain "$f" --vertices "$nv" --iterations 1 --init-iterations 1 --no-refine \
        -o "$out/hot/$p.form.mesh" -q
    done
  fi
  for seed in $seeds; do
    tag=$p-s$seed
    rm -f "$out/hot/$tag"-hot.* "$out/hot/$tag"-run1.* "$out/hot/$tag".stats.* "$out/hot/$tag.rerun.cmp"
    run_hot "$tag" optimize --domain "$dom" --vertices "$nv" --seed "$seed" -o "$out/hot/$tag-hot.mesh" \
      --report "$out/hot/$tag-hot.json" -q
    if [ "$(cat "$out/hot/$tag.rc")" = 0 ]; then
      stats_of "$out/hot/$tag-hot" "$out/hot/$tag.stats"
      for f in mesh sol json; do [ -f "$out/hot/$tag-hot.$f" ] && cp "$out/hot/$tag-hot.$f" "$out/hot/$tag-run1.$f"; done
    fi
    # the same command again, in the same folder, over the first run's outputs
    [ "$rerun" = 1 ] && run_hot "$tag.rerun" optimize --domain "$dom" --vertices "$nv" --seed "$seed" -o "$out/hot/$tag-hot.mesh" \
      --report "$out/hot/$tag-hot.json" -q
    if [ "$rerun" = 1 ] && [ "$(cat "$out/hot/$tag.rerun.rc")" = 0 ] && [ -f "$out/hot/$tag-run1.mesh" ]; then
      if cmp -s "$out/hot/$tag-run1.mesh" "$out/hot/$tag-hot.mesh"; then echo same >"$out/hot/$tag.rerun.cmp"
      else echo differs >"$out/hot/$tag.rerun.cmp"; fi
    fi
    rows+=("$p:$seed")
  done
done

rm -f "$out/cgal-at-hot.txt"
# Where hot's mesh has more than 3% more or fewer vertices than CGAL's (the automatic sizing adds the vertices
# a wall thinner than h needs: the bent pipe, the pillow block), CGAL again at hot's vertex count (cached), so
# that the outcentred tetrahedra are compared at the same vertex count, as the issue asks.
for p in "${geo_parts[@]}" "${demo_parts[@]}"; do
  rep=$out/hot/$p-s${seeds%% *}-run1.json cgal=$out/cgal/$p-cgal.json
  [ -f "$rep" ] && [ -f "$cgal" ] || continue
  hv=$("$py" -c "import json,sys; r=json.load(open(sys.argv[1])); c=json.load(open(sys.argv[2]))
h, v = r['final']['vertices'], c['vertices']; print(h if abs(h - v) > 0.03 * v else '')" "$rep" "$cgal")
  [ -n "$hv" ] || continue
  src=$out/parts/$p.off; [ -f "$out/parts/$p.complex" ] && src=$out/parts/$p.complex; [ -f "$src" ] || src=$data/$p.off
  MESH3="$mesh3" OUT_DIR="$out/cgal-at-hot" bash "$here/cad/cgal_baseline.sh" "$build" "$hv" "$src" >>"$out/cgal-at-hot.txt" ||
    echo "cad.sh: the CGAL baseline at hot's vertex count failed on $p" >&2
  [ -f "$out/cgal-at-hot/$p-cgal.json" ] && stats_of "$out/cgal-at-hot/$p-cgal" "$out/cgal-at-hot/$p-cgal.stats"
done

"$py" - "$out" "$n" "${rows[@]}" <<'PY'
import json, os, sys
out, n, rows = sys.argv[1], int(sys.argv[2]), sys.argv[3:]

def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None

def text(path):
    try:
        return open(path).read().strip()
    except OSError:
        return ''

def error_of(tag):
    """hot's error: its 'hot: error' lines (else the last stderr line), and the exit code when not 0."""
    rc = text('%s/hot/%s.rc' % (out, tag))
    if rc in ('', '0'):
        return None
    lines = [l for l in text('%s/hot/%s.err' % (out, tag)).splitlines() if l.strip()]
    err = [l for l in lines if 'error' in l.lower() or 'timeout' in l] or lines[-1:] or ['(no message)']
    return ' / '.join(err) + ('' if rc == '1' else ' (exit %s)' % rc)

def cpu(tag):
    t = text('%s/hot/%s.time' % (out, tag)).split()
    try:
        return float(t[-2]) + float(t[-1])
    except (IndexError, ValueError):
        return None

def key(d, *names):
    for k in names:
        if d and d.get(k) is not None:
            return d[k]
    return None

def f(x, fmt='%g'):
    return '-' if x is None else fmt % x

def pair(a, b, fmt='%d'):
    return '%s / %s' % (f(a, fmt), f(b, fmt))

def mark(d):
    return '+' if d and d.get('source') == 'mesh_stats.py' else ''

def cell(s):
    return s.replace('|', '\\|')

forms = ['binary.stl', 'binary-solids.stl', 'msh', 'off']
head = ['part', 'vertices hot / CGAL', 'CPU s CGAL', 'CPU s hot', 'ratio', 'outc. CGAL', 'outc. hot', 'ratio',
        'CGAL at hot\'s vertex count: vertices, outc.', 'tets hot / CGAL', 'hidden', 'missing chain edges', 'longest / h', 'min dihedral CGAL / hot',
        'patches hot / CGAL', 'subdomains hot / CGAL', 'accepts stl bin bin* msh off', 'rerun', 'hot error']
print('| ' + ' | '.join(head) + ' |')
print('|' + '---|' * len(head))
errors, cpu_ratios, outc_ratios = [], [], []
for row in rows:
    part, seed = row.rsplit(':', 1)
    tag = '%s-s%s' % (part, seed)
    c = load('%s/cgal/%s-cgal.json' % (out, part))
    if c and c.get('n_target') != n:
        c = None
    cs = load('%s/cgal/%s-cgal.stats.json' % (out, part))
    rep = load('%s/hot/%s-run1.json' % (out, tag))
    hs = load('%s/hot/%s.stats.json' % (out, tag))
    for who, stats_json, name in (('CGAL', cs, '%s/cgal/%s-cgal.stats.err' % (out, part)), ('hot', hs, '%s/hot/%s.stats.err' % (out, tag))):
        if text(name):
            errors.append('%s (hot stats on the %s mesh): %s%s' % (tag, who, ' / '.join(text(name).splitlines()),
                          '; counted by bench/cad/mesh_stats.py instead (marked +)' if stats_json else ''))
    err = error_of(tag)
    if err:
        rep = hs = None
        errors.append('%s (hot optimize --domain %s.stl): %s' % (tag, part, err))
    fin = (rep or {}).get('final') or {}
    feat = (rep or {}).get('features') or {}
    c_cpu, h_cpu = key(c, 'cpu_seconds'), (cpu(tag) if rep else None)
    c_out, h_out = key(cs, 'outcentered', 'outcentred'), key(hs, 'outcentered', 'outcentred')
    if h_out is None:
        h_out = key(fin, 'outcentered')
    # CGAL at hot's vertex count, where hot's differs by more than 3% (the outcentred ratio is taken against it)
    cm = load('%s/cgal-at-hot/%s-cgal.json' % (out, part))
    cms = load('%s/cgal-at-hot/%s-cgal.stats.json' % (out, part))
    h_v = key(hs, 'vertices') or key(fin, 'vertices')
    if not (cm and cms and h_v is not None and cm.get('n_target') == h_v):
        cm = cms = None
    c_out_ref = key(cms, 'outcentered', 'outcentred') if cms else c_out
    r_cpu = h_cpu / c_cpu if h_cpu is not None and c_cpu else None
    r_out = h_out / max(1, c_out_ref) if h_out is not None and c_out_ref is not None else None
    if r_cpu is not None: cpu_ratios.append(r_cpu)
    if r_out is not None: outc_ratios.append(r_out)
    # the forms hot accepts: the main run's .stl, then the short runs on the others
    acc = []
    if os.path.exists('%s/hot/%s.form-off.rc' % (out, part)):
        acc.append('n' if err else 'y')
        for form in forms:
            e = error_of('%s.form-%s' % (part, form))
            acc.append('n' if e else 'y')
            if e:
                errors.append('%s (short run on %s): %s' % (part, form, e))
    elif os.path.exists('%s/parts/%s.stl' % (out, part)):
        acc = ['n' if err else 'y', '-', '-', '-', '-']   # FORMS=0: the main run's .stl only
    else:
        acc = ['-', '-', '-', '-', 'n' if err else 'y']   # a demo surface: the .off only
    rerun_err = error_of(tag + '.rerun')
    if not os.path.exists('%s/hot/%s.rerun.rc' % (out, tag)):
        rerun = '-'   # RERUN=0
    elif rerun_err and err and rerun_err == err:
        rerun = '-'   # failed as the first run did
    elif rerun_err:
        rerun = 'FAIL'
        errors.append('%s (second run in the same folder): %s' % (tag, rerun_err))
    else:
        cmpres = text('%s/hot/%s.rerun.cmp' % (out, tag))
        rerun = {'same': 'ok', 'differs': 'ok*'}.get(cmpres, 'ok' if not err else '-')
    h_t = key(hs, 'simplices') or key(fin, 'simplices')
    print('| ' + ' | '.join([
        part if len([r for r in rows if r.startswith(part + ':')]) == 1 else '%s s%s' % (part, seed),
        pair(h_v, key(c, 'vertices')) + ('' if not c or c.get('within_3pct', True) else '*'), f(c_cpu, '%.1f'), f(h_cpu, '%.1f'), f(r_cpu, '%.2f'),
        f(c_out, '%d') + mark(cs), f(h_out, '%d') + mark(hs), f(r_out, '%.2f') + ('^' if cms else ''),
        '%s, %s' % (f(key(cm, 'vertices'), '%d'), f(key(cms, 'outcentered'), '%d') + mark(cms)) if cms else '-',
        pair(h_t, key(c, 'tetrahedra')), f(key(hs, 'hidden_vertices') if hs else key(fin, 'hidden_vertices'), '%d'),
        f(key(feat, 'missing_chain_edges'), '%d') + ('/%d' % feat['chain_edges'] if feat.get('chain_edges') is not None else ''),
        f(key(feat, 'longest_edge_over_target'), '%.2f'),
        f(key(cs, 'min_dihedral'), '%.1f') + mark(cs) + ' / ' + f(key(hs, 'min_dihedral'), '%.1f') + mark(hs),
        pair(key(hs, 'boundary_patches', 'surface_patches', 'patches') or key(rep, 'boundary_patches', 'patches'),
             key(c, 'surface_patches')),
        pair(key(hs, 'subdomains') or key(rep, 'subdomains'), key(c, 'subdomains')),
        ' '.join(acc), rerun, cell(err or '')]) + ' |')

def stats(x):
    return 'mean %.2f, max %.2f over %d' % (sum(x) / len(x), max(x), len(x)) if x else '-'
print()
print('CPU ratio hot / CGAL: %s; outcentred ratio hot / CGAL: %s (at N = %d; CGAL within 3%%, except *: as few '
      'vertices as CGAL\'s protecting balls allow; ^: against CGAL at hot\'s vertex count, where the automatic '
      'sizing made hot\'s more than 3%% off N; the CPU ratio is always against CGAL at N)'
      % (stats(cpu_ratios), stats(outc_ratios), n))
if errors:
    print('\nhot errors, verbatim:')
    for e in errors:
        print('- ' + e)
PY
echo "(parts: $out/parts.txt; CGAL meshes and sizes: $out/cgal.txt; hot's meshes, reports and stderr: $out/hot)"
