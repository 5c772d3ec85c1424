#!/usr/bin/env bash
# fuzz/make-corpus.sh BUILD: fills BUILD/fuzz-corpus/HARNESS/ with seeds (named by their SHA-1, so reruns add
# nothing twice): the valid files of tests/data/io/, the hand-made ones of fuzz/seeds/HARNESS/, CGAL's demo
# meshes of data/external/ (`make data`; files above 64 KB contribute their first 16 KB, itself a truncated
# file), and .mesh/.sol/.node/.ele/.off written from some of them by BUILD/fuzz/fuzz_seed_convert.
# The stats harness takes a selector byte (0 .mesh, 1 .off, 2 .obj, 3 .ply, 4 .stl, 5 .node/.ele; + 6 with
# HOT_{1,1}, + 12 with the DEC metrics) before the file; the tetgen harness a .node, a NUL byte and an .ele.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build-fuzz}
OUT="$BUILD/fuzz-corpus"
CONVERT="$BUILD/fuzz/fuzz_seed_convert"
MAX=65536
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

put() {  # put HARNESS FILE: one seed (the first 16 KB of a big file)
  local h=$1 f=$2 src=$2
  mkdir -p "$OUT/$h"
  if [ "$(stat -c %s "$f")" -gt $MAX ]; then head -c 16384 "$f" >"$TMP/head"; src="$TMP/head"; fi
  cp "$src" "$OUT/$h/$(sha1sum <"$src" | cut -c1-40)"
}
put_stats() {  # put_stats SELECTOR FILE [ELE]
  local sel=$1 f=$2
  { printf "\\$(printf '%03o' "$sel")"; head -c $MAX "$f"; if [ $# -ge 3 ]; then printf '\0'; head -c $MAX "$3"; fi; } >"$TMP/stats"
  put stats "$TMP/stats"
}
put_pair() {  # put_pair NODE ELE VARIANTS: a tetgen seed and stats seeds
  { cat "$1"; printf '\0'; cat "$2"; } >"$TMP/pair"
  put tetgen "$TMP/pair"
  if [ "$(stat -c %s "$1")" -le 8192 ]; then
    for plus in $3; do put_stats $((5 + plus)) "$1" "$2"; done
  fi
}
selector() {
  case "$1" in
    *.mesh) echo 0 ;; *.off) echo 1 ;; *.obj) echo 2 ;; *.ply) echo 3 ;; *.stl) echo 4 ;; *) echo -1 ;;
  esac
}
add_file() {  # add_file FILE [VARIANTS]: into the reader harness of its extension, and the stats harness
  # (VARIANTS "0 6 12": also with HOT_{1,1} and with the DEC metrics; default "0")
  local f=$1 ext=${1##*.} variants=${2:-0}
  case "$ext" in
    mesh | msh | vtu | off | obj | ply | stl | node | sol) put "$ext" "$f" ;;
    *) return 0 ;;
  esac
  local sel
  sel=$(selector "$f")
  if [ "$sel" -ge 0 ] && [ "$(stat -c %s "$f")" -le 8192 ]; then
    for plus in $variants; do put_stats $((sel + plus)) "$f"; done
  fi
  if [ "$ext" = node ] && [ -f "${f%.node}.ele" ]; then put_pair "$f" "${f%.node}.ele" "$variants"; fi
}

for f in tests/data/io/*; do add_file "$f" "0 6 12"; done
for h in fuzz/seeds/*/; do
  h=$(basename "$h")
  for f in fuzz/seeds/$h/*; do
    [ -f "$f" ] || continue
    put "$h" "$f"
  done
done
if [ -d data/external/data/meshes ]; then
  for f in data/external/data/meshes/*.{off,ply,stl} data/external/examples/Tetrahedral_remeshing/data/*.mesh; do
    [ -f "$f" ] && add_file "$f"
  done
  # Formats the demo data lacks: written from the small surfaces and from the tet mesh.
  if [ -x "$CONVERT" ]; then
    for f in $(find data/external/data/meshes -name '*.off' -size -12k | sort) \
             data/external/examples/Tetrahedral_remeshing/data/sphere.mesh; do
      stem="$TMP/conv/$(basename "${f%.*}")"
      mkdir -p "$TMP/conv"
      if "$CONVERT" "$f" "$stem" 2>/dev/null; then
        for g in "$stem".mesh "$stem".sol "$stem".node; do [ -f "$g" ] && add_file "$g"; done
      fi
    done
  fi
fi
for h in "$OUT"/*/; do printf '%s: %s seeds\n' "$(basename "$h")" "$(ls "$h" | wc -l)"; done | tr '\n' ' '
echo
