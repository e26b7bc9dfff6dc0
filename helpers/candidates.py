"""The candidate functions ("atoms") for identifying a function from samples, and how sums of them print.

For samples spanning [a, b]: the powers 1, x, ..., x**D and cos, sin of k*pi*(x - a)/(b - a), k = 1..K (on [0, 1]
the course's hint basis).  A :class:`Piece` is a sum of atoms on an interval; it prints as text or LaTeX, with
coefficients that are simple fractions written as such (-37.5 prints as -75/2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from types import MappingProxyType

import numpy as np
import sympy

from helpers import checks

KINDS = ("power", "cos", "sin")


@dataclass(frozen=True)
class Atom:
    """One candidate function of x: ``x**k`` (kind "power") or ``cos``/``sin`` of ``k*pi*(x - a)/(b - a)``.

    ``a`` and ``b`` (same units as x) fix the period of the sinusoids: 2(b - a)/k; powers ignore them.
    """

    kind: str
    k: int
    a: float = 0.0
    b: float = 1.0

    def __post_init__(self) -> None:
        checks.one_of(self.kind, KINDS, "kind")
        checks.integer(self.k, "k", minimum=0 if self.kind == "power" else 1)
        checks.interval(self.a, self.b)
        if self.kind == "power":  # powers do not depend on the interval: one x**k whatever a, b
            object.__setattr__(self, "a", 0.0)
            object.__setattr__(self, "b", 1.0)

    @property
    def omega(self) -> float:
        """Angular frequency k*pi/(b - a) of a sinusoid, in radians per unit of x (0 for a power)."""
        return 0.0 if self.kind == "power" else self.k * math.pi / (self.b - self.a)

    def __call__(self, x: np.ndarray | float) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.kind == "power":
            return x**self.k
        return (np.cos if self.kind == "cos" else np.sin)(self.omega * (x - self.a))

    def _argument(self, latex: bool) -> str:
        """The sinusoid's argument omega*(x - a) with omega/pi = p/q in lowest terms when simple:
        ``2*pi*(x - 0.5)``, ``2*pi*(x - 5)/5``, ``\\frac{2\\pi (x - 5)}{5}``."""
        pi = r"\pi" if latex else "pi"
        ratio = as_fraction(self.k / (self.b - self.a), max_denominator=1000)
        p, q = ((ratio.numerator, ratio.denominator) if ratio is not None
                else (self.k, _number(self.b - self.a)))
        num = f"{p}{'' if latex else '*'}{pi}" if p != 1 else pi
        shift = "x" if self.a == 0 else f"(x {'-' if self.a > 0 else '+'} {_number(abs(self.a))})"
        num = f"{num} {shift}" if latex else f"{num}*{shift}"
        if q == 1:
            return num
        return rf"\frac{{{num}}}{{{q}}}" if latex else f"{num}/{q}"

    @property
    def label(self) -> str:
        """Readable name: ``1``, ``x``, ``x^3``, ``sin(pi*x)``, ``cos(2*pi*(x - 5)/5)``."""
        if self.kind == "power":
            return "1" if self.k == 0 else "x" if self.k == 1 else f"x^{self.k}"
        return f"{self.kind}({self._argument(False)})"

    def latex(self) -> str:
        """LaTeX of the atom: ``x^{3}``, ``\\sin\\left(\\frac{\\pi x}{5}\\right)``."""
        if self.kind == "power":
            return "1" if self.k == 0 else "x" if self.k == 1 else f"x^{{{self.k}}}"
        return rf"\{self.kind}\left({self._argument(True)}\right)"

    def sympy(self, x: sympy.Symbol) -> sympy.Expr:
        """The atom as a sympy expression in ``x`` (a and b as exact rationals when they are simple)."""
        if self.kind == "power":
            return x**self.k
        a, b = (sympy.nsimplify(v, rational=True, tolerance=1e-12) for v in (self.a, self.b))
        fn = sympy.cos if self.kind == "cos" else sympy.sin
        return fn(self.k * sympy.pi * (x - a) / (b - a))


def candidates(a: float, b: float, max_degree: int = 8, max_frequency: int = 10) -> tuple[Atom, ...]:
    """The atoms for samples spanning [a, b]: x**0..x**max_degree, then cos and sin for k = 1..max_frequency."""
    checks.integer(max_degree, "max_degree", minimum=0)
    checks.integer(max_frequency, "max_frequency", minimum=0)
    a, b = checks.interval(a, b)
    powers = [Atom("power", j, a, b) for j in range(max_degree + 1)]
    waves = [Atom(kind, k, a, b) for k in range(1, max_frequency + 1) for kind in ("cos", "sin")]
    return tuple(powers + waves)


def design_matrix(atoms: Sequence[Atom], x: np.ndarray) -> np.ndarray:
    """The n-by-N matrix A with A[i, j] = atoms[j](x[i])."""
    x = checks.real_array(x, "x", ndim=1, finite=False)
    if not atoms:
        return np.empty((x.size, 0))
    return np.column_stack([atom(x) for atom in atoms])


FALSE_MATCH = 1e-3  # accepted chance that a number with no simple form lies within tol of some p/q
MAX_DENOMINATOR = 10**6
SHOWN_DENOMINATOR = 10  # fractions with larger q print as their decimal when it terminates: 1.86, not 93/50


def as_fraction(c: float, *, tol: float | None = None, max_denominator: int | None = None) -> Fraction | None:
    """The fraction p/q of least q <= max_denominator with |c - p/q| <= tol, if any; else None.

    ``tol`` is the uncertainty of c (default 1e-12*max(1, |c|)).  Fractions with q <= Q lie about
    1/(0.6 Q^2) apart, so a number with no simple form is within tol of one with chance ~0.6 Q^2 tol; the
    default max_denominator Q = sqrt(FALSE_MATCH/(0.6 tol)) keeps that chance <= FALSE_MATCH (capped at 1e6).
    The error of ``Fraction.limit_denominator(q)`` (the best p/q' with q' <= q) falls with q: bisect on q.
    """
    tol = 1e-12 * max(1.0, abs(c)) if tol is None else checks.real(tol, "tol", positive=True)
    if max_denominator is None:
        max_denominator = int(min(MAX_DENOMINATOR, max(1.0, math.sqrt(FALSE_MATCH / (0.6 * tol)))))
    checks.integer(max_denominator, "max_denominator", minimum=1)
    exact = Fraction(abs(c))
    close = lambda q: abs(abs(c) - float(exact.limit_denominator(q))) <= tol
    if not close(max_denominator):
        return None
    lo, hi = 1, max_denominator
    while lo < hi:
        mid = (lo + hi) // 2
        if close(mid):
            hi = mid
        else:
            lo = mid + 1
    return exact.limit_denominator(lo) * (1 if c >= 0 else -1)


def significant(c: float, tol: float) -> str:
    """|c| written with the digits its uncertainty tol supports (at most 15 significant): 5.9049, 0.1369."""
    if c == 0:
        return "0"
    digits = int(np.clip(math.floor(math.log10(abs(c))) - math.floor(math.log10(tol)) + 1, 1, 15))
    return format(abs(c), f".{digits}g")


def _number(v: float) -> str:
    """A plain number for labels: 5.0 -> '5', 0.25 -> '0.25' (12 significant digits hide float dust)."""
    return format(float(v), ".12g")


def _magnitude(c: float, tol: float | None, latex: bool) -> tuple[str, bool]:
    """(text of |c|, whether it is exactly 1): a simple fraction p/q when c is one to within tol, else decimals."""
    tol = 1e-12 * max(1.0, abs(c)) if tol is None else tol
    f = as_fraction(abs(c), tol=tol) if abs(c) < 1e15 else None  # 1e300 is no integer worth printing in full
    if f is not None:
        if f.denominator == 1:
            return str(f.numerator), f == 1
        if f.denominator <= SHOWN_DENOMINATOR or 10**20 % f.denominator:  # q <= 1e6: a decimal if q divides 10^20
            return (rf"\frac{{{f.numerator}}}{{{f.denominator}}}" if latex
                    else f"{f.numerator}/{f.denominator}"), False
        return format(float(f), ".15g"), False  # a terminating decimal such as 0.1369
    text = significant(c, tol)
    if latex and "e" in text:
        mant, exp = text.split("e")
        text = rf"{mant} \cdot 10^{{{int(exp)}}}"
    return text, False


def tolerance(uncertainty: float, c: float) -> float:
    """The tolerance a coefficient ``c`` is read to: its uncertainty, but at least 1e-15 |c| (float round-off)."""
    return max(float(uncertainty), 1e-15 * abs(c))


def format_sum(atoms: Sequence[Atom], coefficients: Sequence[float], *, latex: bool = False,
               uncertainties: Sequence[float] | None = None) -> str:
    """sum_j c_j atom_j as text (``10*x - x^2``) or LaTeX (``10 x - x^{2}``), in dictionary order; the
    ``uncertainties`` (one per coefficient) decide which fractions are recognised and how many digits show."""
    checks.length(coefficients, "coefficients", len(atoms), "coefficients (one per atom)")
    if uncertainties is not None:
        checks.length(uncertainties, "uncertainties", len(atoms), "uncertainties (one per coefficient)")
    tols = [None] * len(atoms) if uncertainties is None else [tolerance(u, c)
                                                               for u, c in zip(uncertainties, coefficients)]
    text = ""
    for atom, c, tol in zip(atoms, coefficients, tols):
        if c == 0:
            continue
        mag, is_one = _magnitude(float(c), tol, latex)
        name = atom.latex() if latex else atom.label
        if atom.kind == "power" and atom.k == 0:
            body = mag
        else:
            body = name if is_one else (f"{mag} {name}" if latex else f"{mag}*{name}")
        text += f" {'-' if c < 0 else '+'} {body}"
    return "0" if not text else text[3:] if text.startswith(" + ") else "-" + text[3:]


@dataclass(frozen=True)
class Piece:
    """sum_j coefficients[j] * atoms[j](x) on [lo, hi], fitted to samples first..last (indices, inclusive)."""

    lo: float
    hi: float
    atoms: tuple[Atom, ...]
    coefficients: tuple[float, ...]
    rms_residual: float
    first: int
    last: int
    uncertainties: tuple[float, ...] = ()  # of the coefficients (units of each), from the data's error level

    def __post_init__(self):  # a coefficient short would drop its atom's term from every evaluation
        checks.length(self.coefficients, "coefficients", len(self.atoms), "coefficients (one per atom)")
        if self.uncertainties:
            checks.length(self.uncertainties, "uncertainties", len(self.atoms), "uncertainties (one per atom)")

    @property
    def terms(self) -> Mapping[str, float]:
        """Term label -> coefficient, e.g. {'x': 10.0, 'x^2': -1.0}."""
        return MappingProxyType({a.label: c for a, c in zip(self.atoms, self.coefficients)})

    def __call__(self, x: np.ndarray | float) -> np.ndarray:
        """The piece's formula at x (also outside [lo, hi])."""
        x = np.asarray(x, dtype=float)
        return sum((c * a(x) for a, c in zip(self.atoms, self.coefficients)), np.zeros_like(x))

    def exact_coefficient(self, j: int) -> Fraction | None:
        """Coefficient j as the simple fraction it is within its uncertainty, or None."""
        c = self.coefficients[j]
        return as_fraction(c, tol=tolerance(self.uncertainties[j], c) if self.uncertainties else None)

    def __str__(self) -> str:
        return format_sum(self.atoms, self.coefficients, uncertainties=self.uncertainties or None)

    def latex(self) -> str:
        return format_sum(self.atoms, self.coefficients, latex=True, uncertainties=self.uncertainties or None)
