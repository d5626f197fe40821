#!/usr/bin/env python3
"""numpy reference of the overlapping Allan deviation, for the comparison in
benchmarks/README.md (not part of CI; needs numpy).

Same estimator and grid as benchmarks/allan_benchmark.cc: 18 M samples per
axis (5 h at 1 kHz), 3 axes, octave taus m = 1 ... 2^23 plus the two
averaging factors that bracket 1 s, cumulative sum of the rates, then per tau
one vectorised pass:
    d = S[2m:] - 2 S[m:-m] + S[:-2m];  avar = d.d / (2 m^2 len(d))
written with in-place operations and np.dot to give numpy its best chance.
"""
import sys
import time

import numpy as np

N = 5 * 3600 * 1000
RATE_HZ = 1000.0


def taus(n):
    m = []
    k = 1
    while k <= n // 2:
        m.append(k)
        k *= 2
    m += [int(np.floor(RATE_HZ)), int(np.ceil(RATE_HZ))]
    return sorted(set(m))


def oadev(S, ms):
    out = []
    for m in ms:
        d = S[2 * m:] - S[m:-m]
        d -= S[m:-m]
        d += S[:-2 * m]
        out.append(np.dot(d, d) / (2.0 * m * m * d.size))
    return np.sqrt(np.array(out))


def main():
    rng = np.random.default_rng(1)
    rates = [1e-4 + 8.4e-5 * rng.standard_normal(N) for _ in range(3)]
    ms = taus(N)
    t0 = time.perf_counter()
    sums = []
    for w in rates:
        S = np.empty(N + 1)
        S[0] = 0.0
        np.cumsum(w - w[0], out=S[1:])
        sums.append(S)
    t1 = time.perf_counter()
    c1 = time.process_time()
    for S in sums:
        oadev(S, ms)
    t2 = time.perf_counter()
    c2 = time.process_time()
    print(f"numpy {np.__version__}: {len(ms)} taus, 3 axes x {N} samples: "
          f"cumsum {t1 - t0:.2f} s, Allan {t2 - t1:.2f} s wall, "
          f"{c2 - c1:.2f} s CPU, {(c2 - c1) / N * 1e9:.1f} ns CPU per sample "
          f"(3 axes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
