"""HOT mesh generation of the unit disk (examples/optimize_disk.cpp in Python), with a per-iteration
callback (returning False would stop the run; the best mesh so far is returned)."""
import sys

import hot

n = int(sys.argv[1]) if len(sys.argv) > 1 else 300


def progress(it):
    if it["iteration"] % 10 == 0:
        print(f"  {it['phase']} {it['iteration']:3d}  E/|M| = {it['energy']:.6g}", file=sys.stderr)
    return True


result = hot.optimize("disk", vertices=n, seed=1, callback=progress)
s = hot.stats(result.mesh)
print(f"disk, {n} vertices: E/|M| {result.initial_energy:.6g} -> {result.final_energy:.6g} after "
      f"{len(result.history)} iterations ({result.stop_reason}); {s['outcentered']} outcentred triangles")
if len(sys.argv) > 2:
    hot.write(result.mesh, sys.argv[2])
