#!/usr/bin/env bash
# fuzz/run.sh BUILD: runs every libFuzzer harness of BUILD/fuzz/ for FUZZ_SECONDS (default 60) each, on the
# corpus of fuzz/make-corpus.sh (kept and grown in BUILD/fuzz-corpus/HARNESS/), and prints the executions
# per harness. A crash, leak, sanitizer report, timeout (-timeout) or OOM (-rss_limit_mb) stops that harness;
# its reproducer is BUILD/fuzz-artifacts/HARNESS/ and the script exits 1 after running the others.
#   reproduce: BUILD/fuzz/fuzz_HARNESS BUILD/fuzz-artifacts/HARNESS/crash-...
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build-fuzz}
EACH=${FUZZ_SECONDS:-60}
HARNESSES=${FUZZ_HARNESSES:-"mesh msh vtu sol off obj ply stl node tetgen stats poly"}
bash fuzz/make-corpus.sh "$BUILD" || exit 1
status=0
summary=""
for h in $HARNESSES; do
  corpus="$BUILD/fuzz-corpus/$h"
  artifacts="$BUILD/fuzz-artifacts/$h"
  log="$BUILD/fuzz-logs/$h.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  dict=()
  [ -f "fuzz/dicts/$h.dict" ] && dict=(-dict="fuzz/dicts/$h.dict")
  echo "== fuzz_$h: ${EACH} s on $(ls "$corpus" | wc -l) corpus inputs"
  "$BUILD/fuzz/fuzz_$h" -max_total_time="$EACH" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  if [ $rc -ne 0 ]; then
    status=1
    verdict="FINDING (exit $rc): $(ls -t "$artifacts" | head -1), log $log"
    grep -m3 -E 'ERROR|SUMMARY|invariant|runtime error|uncaught|deadly' "$log" | sed 's/^/   /'
  else
    verdict="ok"
  fi
  line=$(printf '%-8s %12s executions  %6s edges  %6s corpus  %s' "$h" "${execs:-?}" "${cov:-?}" "$(ls "$corpus" | wc -l)" "$verdict")
  echo "$line"
  summary+="$line"$'\n'
done
echo
echo "fuzz summary (${EACH} s per harness):"
printf '%s' "$summary"
exit $status
