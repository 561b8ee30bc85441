#!/usr/bin/env python3
"""Expected values of the wind's Perlin noise, computed independently of the C++ code.

This is docs/physics.md's "Perlin noise" written again in Python (double precision, its own hash
with explicit 32-bit wrap-around), not a translation of either C++ implementation. It prints the
table that tests/test_wind_noise.cpp pastes in (`PerlinNoise.FixedValuesForFixedInputs`): the
engine (float) must match it to 2e-6, the reference (double) to 1e-12. The three seeds 98, 99, 100
at one point also give the hand-computed wind of tests/test_wind_field.cpp.

    tools/perlin_reference_values.py
"""

MASK = 0xFFFFFFFF
NORMALISATION = 0.96492  # 1 / largest |raw noise| (tools/perlin_noise_range.py), rounded down

# Perlin 2002 "improved noise" edge gradients, in the order the hash indexes them.
GRADIENTS = [
    (1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0),
    (1, 0, 1), (-1, 0, 1), (1, 0, -1), (-1, 0, -1),
    (0, 1, 1), (0, -1, 1), (0, 1, -1), (0, -1, -1),
]


def mix(h):
    """MurmurHash3's fmix32."""
    h &= MASK
    h ^= h >> 16
    h = (h * 0x85EBCA6B) & MASK
    h ^= h >> 13
    h = (h * 0xC2B2AE35) & MASK
    h ^= h >> 16
    return h


def gradient(ix, iy, iz, seed):
    h = mix(seed ^ 0x9E3779B9)
    h = mix(h ^ (((ix & MASK) * 0x8DA6B343) & MASK))
    h = mix(h ^ (((iy & MASK) * 0xD8163841) & MASK))
    h = mix(h ^ (((iz & MASK) * 0xCB1AB31F) & MASK))
    return GRADIENTS[h % 12]


def fade(t):
    return 6 * t**5 - 15 * t**4 + 10 * t**3


def noise(p, seed):
    cell = [int(c // 1) for c in p]          # floor
    frac = [p[k] - cell[k] for k in range(3)]
    weights = [fade(f) for f in frac]
    total = 0.0
    for a in (0, 1):
        for b in (0, 1):
            for c in (0, 1):
                g = gradient(cell[0] + a, cell[1] + b, cell[2] + c, seed & MASK)
                d = (frac[0] - a, frac[1] - b, frac[2] - c)
                w = ((weights[0] if a else 1 - weights[0]) * (weights[1] if b else 1 - weights[1]) *
                     (weights[2] if c else 1 - weights[2]))
                total += w * (g[0] * d[0] + g[1] * d[1] + g[2] * d[2])
    return max(-1.0, min(1.0, total * NORMALISATION))


# Points (all exactly representable in float32, so both implementations see the same input) and
# seeds, among them 0xffffffff, the s - 1 of seed 0.
CASES = [
    ((0.5, 0.5, 0.5), 0), ((0.5, 0.5, 0.5), 1), ((0.25, 0.75, 0.125), 42),
    ((1.375, -2.625, 0.8125), 42), ((-0.3125, -0.6875, -0.9375), 7), ((3.5, 1.25, 2.0625), 123456789),
    ((10.0625, 0.4375, 5.75), 2147483647), ((-17.25, 3.875, 0.0625), 0xFFFFFFFF),
    ((0.1, 0.2, 0.3), 5), ((2.71875, 1.4140625, 0.5703125), 98), ((2.71875, 1.4140625, 0.5703125), 99),
    ((2.71875, 1.4140625, 0.5703125), 100), ((-4.0, 0.5, 0.5), 3),
    ((0.9921875, 0.0078125, 0.5), 11), ((123.456787109375, -45.6875, 7.8125), 2024),
    ((0.35546875, 0.51953125, 0.5), 8),
]


def as_float32(x):
    import struct
    return struct.unpack("f", struct.pack("f", x))[0]


def main():
    print("// tools/perlin_reference_values.py: {x, y, z}, seed, noise")
    for p, seed in CASES:
        q = tuple(as_float32(c) for c in p)
        print(f"    {{{{{q[0]!r}f, {q[1]!r}f, {q[2]!r}f}}, {seed}u, {noise(q, seed)!r}}},")


if __name__ == "__main__":
    main()
