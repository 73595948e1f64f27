#!/usr/bin/python3
"""The scikit-learn reference for tests/bench/gmm_bench.cpp: the same 6-D data (SplitMix64 +
Box-Muller, as in bench_data.h), GaussianMixture for K = 1..5 with its defaults (full
covariance, n_init 1, tol 1e-3, reg_covar 1e-6, k-means init), timed, median of 3 runs.
Writes reference/sklearn_gmm_6d.txt, which the benchmark reads to print its speed-up.

Run on the machine you benchmark on:
  /usr/bin/python3 tests/bench/reference/sklearn_gmm.py           # numpy/BLAS threads as they come
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /usr/bin/python3 tests/bench/reference/sklearn_gmm.py --single-thread
"""
import math
import os
import statistics
import sys
import time

import numpy as np
import sklearn
from sklearn.mixture import GaussianMixture

MASK = (1 << 64) - 1


class SplitMix64:
    def __init__(self, seed):
        self.state = seed

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self):
        return (self.next() >> 11) * 2.0 ** -53


def benchmark_data(n, seed=2019):
    random = SplitMix64(seed)
    data = np.empty((n, 6))
    for i in range(n):
        k = int(random.uniform() * 4)
        z = [0.0] * 6
        for j in range(0, 6, 2):
            radius = math.sqrt(-2.0 * math.log(1.0 - random.uniform()))
            angle = 2.0 * math.pi * random.uniform()
            z[j] = radius * math.cos(angle)
            z[j + 1] = radius * math.sin(angle)
        previous = 0.0
        for j in range(6):
            mean = 0.01 * ((k * 7 + j * 3) % 5 - 2)
            scale = 0.002 * (1 + (k + j) % 3)
            value = scale * z[j] + 0.5 * previous
            previous = scale * z[j]
            data[i, j] = mean + value
    return data


def main():
    single = "--single-thread" in sys.argv
    n = 100000
    x = benchmark_data(n)
    print(f"data: {x.shape}, first row {x[0]}")
    lines = []
    total_times = []
    per_k = {k: [] for k in range(1, 6)}
    scores = {}
    for repeat in range(3):
        start_all = time.perf_counter()
        for k in range(1, 6):
            start = time.perf_counter()
            gm = GaussianMixture(n_components=k, covariance_type="full", random_state=0).fit(x)
            per_k[k].append(time.perf_counter() - start)
            scores[k] = (gm.score(x), gm.bic(x), gm.n_iter_)
        total_times.append(time.perf_counter() - start_all)
    for k in range(1, 6):
        lines.append(f"K {k} seconds {statistics.median(per_k[k]):.6f} mean_log_likelihood {scores[k][0]:.6f} "
                     f"bic {scores[k][1]:.3f} iterations {scores[k][2]}")
    lines.append(f"total seconds {statistics.median(total_times):.6f}")
    best = min(scores, key=lambda k: scores[k][1])
    lines.append(f"bic_choice K {best} mean_log_likelihood {scores[best][0]:.6f}")
    name = "sklearn_gmm_6d_single_thread.txt" if single else "sklearn_gmm_6d.txt"
    header = (f"# scikit-learn {sklearn.__version__}, numpy {np.__version__}, "
              f"{'1 thread' if single else 'default threads'}, {os.cpu_count()} cores, n = {n}\n")
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), name), "w") as out:
        out.write(header + "\n".join(lines) + "\n")
    print(header + "\n".join(lines))


if __name__ == "__main__":
    main()
