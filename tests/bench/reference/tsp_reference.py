#!/usr/bin/python3
"""Python references for the itinerary benchmark (tests/bench/plan_bench.cpp), on the same points
(SplitMix64 as in bench_data.h): 500 points uniform in the unit square and 500 standard-normal
points, the start at the centre / origin.

1. The paper's solver, reconstructed from the documented defaults of the MATLAB File Exchange
   "fixed start open travelling salesman problem - genetic algorithm" (tspofs_ga): population 100,
   10^4 iterations, pure mutation (flip, swap, slide) of the best of each group of 4, no local
   search; here in numpy.
2. networkx 2.8's traveling_salesman_problem (Christofides on the metric closure), made an open
   path with a fixed start by the dummy-node construction.

Writes reference/tsp_reference.txt, which the benchmark reads. Run on the machine you benchmark on:
  /usr/bin/python3 tests/bench/reference/tsp_reference.py
"""
import math
import os
import time

import networkx as nx
import numpy as np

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


def uniform_points(n, d, seed):
    r = SplitMix64(seed)
    return np.array([[r.uniform() for _ in range(d)] for _ in range(n)])


def gaussian_points(n, d, seed):
    r = SplitMix64(seed)
    out = np.empty((n, d))
    for i in range(n):
        for j in range(d):
            radius = math.sqrt(-2.0 * math.log(1.0 - r.uniform()))
            out[i, j] = radius * math.cos(2.0 * math.pi * r.uniform())
    return out


def path_length(nodes, order):
    path = nodes[np.concatenate(([0], order))]
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def genetic_algorithm(nodes, seed, population=100, iterations=10000):
    """tspofs_ga: node 0 is the fixed start; routes are permutations of 1..n-1."""
    rng = np.random.default_rng(seed)
    n = len(nodes)
    dist = np.linalg.norm(nodes[:, None, :] - nodes[None, :, :], axis=2)
    pop = np.array([rng.permutation(np.arange(1, n)) for _ in range(population)])
    best_route, best_length = None, math.inf
    for _ in range(iterations):
        lengths = dist[0, pop[:, 0]] + dist[pop[:, :-1], pop[:, 1:]].sum(axis=1)
        k = int(np.argmin(lengths))
        if lengths[k] < best_length:
            best_length, best_route = float(lengths[k]), pop[k].copy()
        order = rng.permutation(population)
        new = np.empty_like(pop)
        for g in range(0, population, 4):
            group = order[g:g + 4]
            best = pop[group[np.argmin(lengths[group])]]
            i, j = sorted(rng.choice(n - 1, 2, replace=False))
            flip = best.copy()
            flip[i:j + 1] = flip[i:j + 1][::-1]
            swap = best.copy()
            swap[[i, j]] = swap[[j, i]]
            slide = best.copy()
            slide[i:j + 1] = np.roll(slide[i:j + 1], -1)
            new[g:g + 4] = [best, flip, swap, slide]
        pop = new
    return best_route, best_length


def christofides_open(nodes):
    """Open path from node 0 via a dummy node D: d(D, 0) = 0, d(D, other) = a large constant."""
    n = len(nodes)
    big = 1e3 * float(np.ptp(nodes, axis=0).max() + 1)
    g = nx.Graph()
    dist = np.linalg.norm(nodes[:, None, :] - nodes[None, :, :], axis=2)
    for a in range(n):
        for b in range(a + 1, n):
            g.add_edge(a, b, weight=float(dist[a, b]))
    for a in range(n):
        g.add_edge("D", a, weight=0.0 if a == 0 else big)
    tour = nx.approximation.traveling_salesman_problem(g, weight="weight", cycle=True,
                                                       method=nx.approximation.christofides)
    tour = tour[:-1]
    k = tour.index("D")
    tour = tour[k + 1:] + tour[:k]
    if tour[0] != 0:
        tour = tour[::-1]
    assert tour[0] == 0
    return np.array(tour[1:]), path_length(nodes, np.array(tour[1:]))


def main():
    lines = [f"# networkx {nx.__version__}, numpy {np.__version__}, {os.cpu_count()} cores"]
    cases = {
        "uniform500": np.vstack(([[0.5, 0.5]], uniform_points(500, 2, 500))),
        "gaussian500": np.vstack(([[0.0, 0.0]], gaussian_points(500, 2, 501))),
        "uniform100": np.vstack(([[0.5, 0.5]], uniform_points(100, 2, 100))),
    }
    for name, nodes in cases.items():
        start = time.perf_counter()
        _, ga_length = genetic_algorithm(nodes, seed=1)
        ga_seconds = time.perf_counter() - start
        start = time.perf_counter()
        _, christofides_length = christofides_open(nodes)
        christofides_seconds = time.perf_counter() - start
        lines.append(f"{name} ga_length {ga_length:.6f} ga_seconds {ga_seconds:.3f} "
                     f"christofides_length {christofides_length:.6f} christofides_seconds {christofides_seconds:.3f}")
        print(lines[-1], flush=True)
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "tsp_reference.txt"), "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
