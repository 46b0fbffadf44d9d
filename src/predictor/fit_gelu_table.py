#!/usr/bin/env python3
"""Fits the GELU table of row_math.cc and prints it as C++ rows (developer tool; not part of the build).

h(x) = erf(x / sqrt 2) / 2 on [0, 4 sqrt 2) is cut into 16 intervals of equal width; on interval i, h is a degree-4
polynomial in t = x - i * width, fitted by least squares on Chebyshev nodes in 40-digit arithmetic (mpmath; Debian
python3-mpmath). The first interval has no constant term (h(0) = 0). GELU(x) = x / 2 + |x| h(|x|).
Prints the max of |x| |error of h| over 200 points per interval, with the coefficients rounded to float.

Usage: python3 src/predictor/fit_gelu_table.py
"""
import struct

import mpmath as mp

mp.mp.dps = 40
INTERVALS, DEGREE = 16, 4
LIMIT = 4 * mp.sqrt(2)


def h(x):
    return mp.erf(x / mp.sqrt(2)) / 2


def to_float(v):
    return struct.unpack("f", struct.pack("f", float(v)))[0]


def fit():
    width = LIMIT / INTERVALS
    tables = [[0.0] * INTERVALS for _ in range(DEGREE + 1)]
    worst = 0.0
    for i in range(INTERVALS):
        a = i * width
        count = 4 * DEGREE + 8
        nodes = [a + width / 2 + width / 2 * mp.cos(mp.pi * (k + 0.5) / count) for k in range(count)]
        first = 1 if i == 0 else 0
        design = mp.matrix(count, DEGREE + 1 - first)
        values = mp.matrix(count, 1)
        for r, x in enumerate(nodes):
            for c in range(first, DEGREE + 1):
                design[r, c - first] = (x - a) ** c
            values[r] = h(x)
        solution = mp.lu_solve(design.T * design, design.T * values)
        coefficients = [0] * first + [solution[k] for k in range(DEGREE + 1 - first)]
        rounded = [to_float(v) for v in coefficients]
        for c in range(DEGREE + 1):
            tables[c][i] = rounded[c]
        for k in range(200):
            x = a + width * k / 199
            t, p = float(x - a), rounded[DEGREE]
            for c in range(DEGREE - 1, -1, -1):
                p = p * t + rounded[c]
            worst = max(worst, abs(p - float(h(x))) * float(x))
    return tables, worst, to_float(width)


if __name__ == "__main__":
    tables, worst, width = fit()
    print(f"// width {width!r}; max |x| |h error| {worst:.3g}")
    for row in tables:
        print("    {" + ", ".join(f"{v:.9e}f" for v in row) + "},")
