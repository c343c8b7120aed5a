#!/usr/bin/env python3
"""Derive and check the rational tanh of heli/src/tanh.rs.

Lambert's continued fraction tanh x = x / (1 + z/(3 + z/(5 + ...))), z = x^2,
cut after the term 2n+1 is the Padé approximant x N(z)/M(z). This prints, in
exact fractions, S(z) = (N - M)/z and M(z) (normalised to M(0) = 1) for n = 9,
the truncation error on [0, 1] in 50-digit arithmetic, and the error in ulp of
the double-precision evaluation the Rust code does (same operations, same
order; math.exp is libm's exp) against the exact value, beside libm's tanh.

Usage: python3 scripts/tanh_pade.py
"""

import math
import random
from decimal import Decimal, getcontext
from fractions import Fraction

getcontext().prec = 50
TERMS = 9


def poly_mul(a, b):
    out = [Fraction(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def poly_add(a, b):
    n = max(len(a), len(b))
    a = a + [Fraction(0)] * (n - len(a))
    b = b + [Fraction(0)] * (n - len(b))
    return [x + y for x, y in zip(a, b)]


def pade(n):
    """N, M (ascending powers of z) with tanh x ~ x N(z)/M(z)."""
    num, den = [Fraction(2 * n + 1)], [Fraction(1)]  # K_n = 2n + 1
    for k in range(n - 1, -1, -1):
        # K_k = (2k + 1) + z / K_{k+1}
        num, den = poly_add(poly_mul([Fraction(2 * k + 1)], num), poly_mul([0, 1], den)), num
    return den, num  # tanh = x / K_0


def exact_tanh(x):
    e = (2 * Decimal(x)).exp()
    return (e - 1) / (e + 1)


def horner(coefficients, z):
    r = coefficients[-1]
    for c in reversed(coefficients[:-1]):
        r = r * z + c
    return r


def main():
    n_poly, m_poly = pade(TERMS)
    m0 = m_poly[0]
    n_poly = [c / m0 for c in n_poly]
    m_poly = [c / m0 for c in m_poly]
    s_poly = poly_add(n_poly, [-c for c in m_poly])[1:]
    print("S =", [str(c) for c in s_poly])
    print("M =", [str(c) for c in m_poly])

    def ev(p, z):
        r = Decimal(0)
        for c in reversed(p):
            r = r * z + Decimal(c.numerator) / Decimal(c.denominator)
        return r

    worst = max(
        abs(Decimal(x) * ev(n_poly, Decimal(x) ** 2) / ev(m_poly, Decimal(x) ** 2) / exact_tanh(x) - 1)
        for x in (i / 4000 for i in range(1, 4001))
    )
    print(f"truncation error on [0, 1]: {float(worst):.2e} relative")

    s_f = [float(c) for c in s_poly]
    m_f = [float(c) for c in m_poly]

    def fast_tanh(x):
        a = abs(x)
        if a < 1.0:
            z = a * a
            t = a + a * (z * horner(s_f, z) / horner(m_f, z))
        elif a < 22.0:
            t = 1.0 - 2.0 / (math.exp(2.0 * a) + 1.0)
        else:
            t = 1.0
        return math.copysign(t, x)

    random.seed(1)
    points = (
        [random.uniform(0, 3) for _ in range(100_000)]
        + [random.uniform(0, 25) for _ in range(20_000)]
        + [10 ** random.uniform(-20, 0) for _ in range(20_000)]
    )
    worst_fast = worst_libm = 0.0
    for x in points:
        exact = exact_tanh(x)
        ulp = Decimal(math.ulp(float(exact)))
        worst_fast = max(worst_fast, float(abs(Decimal(fast_tanh(x)) - exact) / ulp))
        worst_libm = max(worst_libm, float(abs(Decimal(math.tanh(x)) - exact) / ulp))
    print(f"{len(points)} points: max error {worst_fast:.3f} ulp (libm tanh {worst_libm:.3f} ulp)")


if __name__ == "__main__":
    main()
