"""Regenerate ``data/problem2.txt`` byte for byte: ``python data/make_problem2.py``.

The course's 2015 data file is not distributed, so the samples are rebuilt from the answer published
in the official solutions::

    f(x) = 10 x - x**2                            for 0 <= x <= 5
    f(x) = -37.5 + 37.5 x - 7.5 x**2 + 0.5 x**3   for 5 < x <= 10

sampled at x_i = i/10, i = 0..100, written in the course's format: the 101 values on one line,
separated by single spaces, each with 15 significant digits (``%.14e`` style).  The values are
computed in exact rational arithmetic and rounded to 15 digits with integer arithmetic (round half
to even), so the file does not depend on the platform's floating point.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

OUT = Path(__file__).resolve().parent / "problem2.txt"
N_SAMPLES = 101
STEP = Fraction(1, 10)
DIGITS = 15


def f_2015(x: Fraction) -> Fraction:
    """The 2015 function, exactly (x and the result are rationals)."""
    if x <= 5:
        return 10 * x - x**2
    return Fraction(-75, 2) + Fraction(75, 2) * x - Fraction(15, 2) * x**2 + Fraction(1, 2) * x**3


def format_sig(v: Fraction, digits: int = DIGITS) -> str:
    """``v`` rounded to ``digits`` significant digits, written like C's ``%.{digits-1}e``."""
    if v == 0:
        return f"{0:.{digits - 1}e}"
    sign = "-" if v < 0 else ""
    a = abs(v)
    e = len(str(a.numerator // a.denominator)) - 1 if a >= 1 else -len(str(a.denominator // a.numerator))
    while a >= Fraction(10) ** (e + 1):  # fix the estimate of floor(log10 a)
        e += 1
    while a < Fraction(10) ** e:
        e -= 1
    m = round(a * Fraction(10) ** (digits - 1 - e))  # Fraction rounds half to even
    if m == 10**digits:  # rounding carried into a new digit
        m, e = m // 10, e + 1
    s = str(m)
    return f"{sign}{s[0]}.{s[1:]}e{'-' if e < 0 else '+'}{abs(e):02d}"


def contents() -> str:
    """The file's text: the samples f(i/10), i = 0..100, on one line."""
    return " ".join(format_sig(f_2015(i * STEP)) for i in range(N_SAMPLES)) + "\n"


def main() -> None:
    OUT.write_text(contents(), encoding="ascii")
    print(f"wrote {OUT.name}: {N_SAMPLES} values")


if __name__ == "__main__":
    main()
