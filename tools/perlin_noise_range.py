#!/usr/bin/env python3
"""The largest |value| of raw 3D improved-Perlin noise with the 12 cube-edge gradients.

Why: cuda/physics/perlin_noise.cuh scales the raw noise by kPerlinNormalisation so that its values
lie in [-1, 1] (paper eq. 22 assumes noise in [-1, 1]); this script finds the factor.

At a point p of the unit cell the noise is sum_c w_c(p) g_c . (p - c) over the 8 corners c, with
fade weights w_c >= 0 that sum to 1. Each corner's gradient g_c can be any of the 12 vectors
(+-1, +-1, 0) and permutations (the hash decides), so the largest value at p is
sum_c w_c(p) (sum of the two largest |p - c| components). This script maximises that over the
cell by a coarse grid and then coordinate search. Prints the maximum and 1 / maximum.
"""
import itertools


def fade(t):
    return t * t * t * (t * (t * 6 - 15) + 10)


def largest_value_at(p):
    total = 0.0
    for c in itertools.product((0, 1), repeat=3):
        a = sorted(abs(p[q] - c[q]) for q in range(3))
        w = 1.0
        for q in range(3):
            f = fade(p[q])
            w *= f if c[q] else 1.0 - f
        total += w * (a[1] + a[2])
    return total


def main():
    n = 21
    grid = [(i / (n - 1), j / (n - 1), k / (n - 1)) for i in range(n) for j in range(n) for k in range(n)]
    starts = sorted(grid, key=largest_value_at, reverse=True)[:40]
    best_value, best_point = 0.0, None
    for start in starts:
        p, v, step = list(start), largest_value_at(start), 0.05
        while step > 1e-13:
            improved = False
            for q in range(3):
                for s in (step, -step):
                    r = list(p)
                    r[q] = min(1.0, max(0.0, r[q] + s))
                    vr = largest_value_at(r)
                    if vr > v:
                        p, v, improved = r, vr, True
            if not improved:
                step /= 2
        if v > best_value:
            best_value, best_point = v, p
    print(f"largest |raw noise| = {best_value:.9f} at {best_point}")
    print(f"normalisation 1 / largest = {1.0 / best_value:.9f}")


if __name__ == "__main__":
    main()
