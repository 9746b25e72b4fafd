#!/usr/bin/env python3
"""Times fullcircle.ik_many on 10^5 poses (target < 0.2 s) and one sweep evaluation
(the certified optimum on 36x21, target <= 1 ms of one core, timed here through Python on
all cores). No assertion: it prints the figures. Run: python python/bench/ik_many.py"""

import os
import platform
import time

import numpy as np

import fullcircle as fc


def best_of(f, n):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t), sorted(t)[len(t) // 2]


def main():
    d = fc.Design.default()
    rng = np.random.default_rng(0)
    n = 100_000
    th = rng.uniform(0, 2 * np.pi, n)
    rho = rng.uniform(300, 650, n)
    poses = np.column_stack([rho * np.cos(th), rho * np.sin(th), rng.uniform(0, 200, n)])
    fc.ik_many(d, poses[:1000])
    lo, med = best_of(lambda: fc.ik_many(d, poses), 7)
    cpu = platform.processor() or platform.machine()
    print(f"ik_many, {n} poses: best {lo * 1e3:.1f} ms, median {med * 1e3:.1f} ms "
          f"({os.cpu_count()} cores, {cpu})")
    lo, med = best_of(lambda: fc.allocate(d, method="optimum", grid=(36, 21)), 50)
    print(f"allocate optimum 36x21 through Python: best {lo * 1e3:.3f} ms, median {med * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
