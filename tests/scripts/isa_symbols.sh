#!/bin/sh
# The per-instruction-set kernel objects (src/core/energy/isa/) must not define any code symbol that another
# translation unit may also define (an inline function of a shared header): the linker could then hand the
# AVX copy to a baseline caller, which would die with SIGILL on a CPU without AVX. Every weak code symbol
# of an AVX object must carry its own vector type (_VecBuiltin<32>, _VecBltnBtmsk<64>).
# usage: isa_symbols.sh OBJECT...
status=0
for obj in "$@"; do
  case "$obj" in *hot_isa_baseline*) continue ;; esac
  bad=$(nm -C --defined-only "$obj" | awk '$2 ~ /^[WVi]$/' | grep -v 'DW.ref.__gxx_personality_v0' |
        grep -v '_VecBuiltin<32>' | grep -v '_VecBltnBtmsk<64>' | grep -v '_VecBuiltin<64>')
  if [ -n "$bad" ]; then
    echo "$obj defines shared weak symbols:"; echo "$bad"; status=1
  fi
  nm -C --defined-only "$obj" | grep -q 'hot22_tetrahedra_' || { echo "$obj: no kernel symbol"; status=1; }
done
[ $status -eq 0 ] && echo "ISA objects export only their own symbols: $*"
exit $status
