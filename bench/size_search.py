#!/usr/bin/env python3
"""The size search of the CGAL Mesh_3 baselines (bench/features_baseline.sh, bench/cad/cgal_baseline.sh).

    size_search.py diagonal FILE.off|FILE.complex   the bounding-box diagonal of an OFF file, or of every patch
                                                    a .complex list names (paths relative to the list)
    size_search.py next SIZE N LO N_LO HI N_HI TARGET
        the next size: bisection in log(size) between the sizes known to give too many (LO) and too few (HI)
        vertices, at the log-log secant point when it falls in the middle 80% of the bracket; outside a
        bracket (LO or HI 0), the power law vertices ~ size^-3 from SIZE, which gave N.
"""
import math
import os
import sys


def off_points(path):
    tok = []
    for line in open(path):
        tok += line.split('#')[0].split()
        if len(tok) > 4 and len(tok) >= 4 + 3 * int(tok[1]):
            break
    assert tok[0].endswith('OFF'), path + ': not an OFF file'
    return [[float(tok[4 + 3 * i + k]) for k in range(3)] for i in range(int(tok[1]))]


def diagonal(path):
    files = [path]
    if path.endswith('.complex'):
        files = [os.path.join(os.path.dirname(path), l.split('#')[0].split()[0])
                 for l in open(path) if l.split('#')[0].split()]
    p = [q for f in files for q in off_points(f)]
    return sum((max(q[k] for q in p) - min(q[k] for q in p)) ** 2 for k in range(3)) ** 0.5


def next_size(s, n, lo, nlo, hi, nhi, t):
    if lo > 0 and hi > 0:
        a, b = math.log(lo), math.log(hi)
        x = a + (math.log(t) - math.log(nlo)) * (b - a) / (math.log(nhi) - math.log(nlo)) if nhi != nlo else (a + b) / 2
        x = min(max(x, a + 0.1 * (b - a)), a + 0.9 * (b - a))
        return math.exp(x)
    return s * min(max((n / t) ** (1 / 3), 0.5), 2.0)


if __name__ == '__main__':
    if len(sys.argv) == 3 and sys.argv[1] == 'diagonal':
        print(diagonal(sys.argv[2]))
    elif len(sys.argv) == 9 and sys.argv[1] == 'next':
        print('%.6g' % next_size(*map(float, sys.argv[2:])))
    else:
        sys.exit(__doc__)
