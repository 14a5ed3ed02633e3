"""The base parameters' coefficients exactly, as monomials of the known constants l1, n1, n2, g.

The rank test of ``dynamics.model.base_params`` finds, in numbers, how the dependent columns of W are
combinations of the independent ones, W_dep = W_ind β. What each β stands for (n1², l1², l1²/n1²) is
structure, not a value: with l1 = 1 m, l1² and l1 are the same number, and with n1 = n2 so are n1² and
n2². So it is read off the structure of W that the code generator emits (``_kernels.W_STRUCTURE``: each
entry of W as a sum of monomials of l1, n1, n2, g times functions of the state), by exact rational
arithmetic:

- W = Φ(state) C(l1, n1, n2, g), so wherever the motion excites W's functions of the state, W_dep = W_ind β
  holds with C_dep = C_ind β: β is solved exactly, in fractions, at chosen values of the constants;
- at primes (l1, n1, n2, g) = (11, 13, 17, 19), then with each one doubled: the ratios are powers of two,
  whose exponents are those of the monomial; a third point (23, 29, 31, 37) confirms it.

No sympy: the labels cost microseconds, and ``import dynamics`` stays light.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache

from . import _kernels as k

Monomial = tuple[Fraction, tuple[int, ...]]  # c × l1^a n1^b n2^c g^d: (c, (a, b, c, d))
CONSTANTS = ("l1", "n1", "n2", "g")
_POINT = (11, 13, 17, 19)  # primes: no product of powers of them coincides with another
_CHECK = (23, 29, 31, 37)
_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def _value(coeff: tuple[int, int], exps: tuple[int, ...], point: tuple[int, ...]) -> Fraction:
    out = Fraction(*coeff)
    for x, e in zip(point, exps, strict=True):
        out *= Fraction(x) ** e
    return out


def _matrix(model: str, point: tuple[int, ...]) -> Matrix:
    """C at ``point``: one row per (joint, function of the state), one column per parameter of K."""
    n = k.LAYOUTS[f"regressor_{model}"][0][1]  # W of one sample is 2 x n
    rows: dict[tuple, list[Fraction]] = {}
    for row, monomial, col, coeff, exps in k.W_STRUCTURE[model]:
        rows.setdefault((row, monomial), [Fraction(0)] * n)[col] += _value(coeff, exps, point)
    return list(rows.values())


Matrix = list[list[Fraction]]


def _solve(C: Matrix, kept: tuple[int, ...], others: tuple[int, ...]) -> Matrix | None:
    """β with C[:, others] = C[:, kept] β exactly, or None when C[:, kept] is not of full column rank or
    C[:, others] is not in its span."""
    A = [[row[j] for j in kept] + [row[j] for j in others] for row in C]
    r = len(kept)
    for col in range(r):  # Gauss-Jordan: row ``col`` becomes the pivot row of column ``col``
        pivot = next((i for i in range(col, len(A)) if A[i][col] != 0), None)
        if pivot is None:
            return None
        A[col], A[pivot] = A[pivot], A[col]
        head = A[col][col]
        A[col] = [x / head for x in A[col]]
        for i in range(len(A)):
            if i != col and A[i][col] != 0:
                f = A[i][col]
                A[i] = [x - f * y for x, y in zip(A[i], A[col], strict=True)]
    if any(x != 0 for row in A[r:] for x in row[r:]):
        return None
    return [row[r:] for row in A[:r]]


def _power_of_two(x: Fraction) -> int | None:
    num, den = x.numerator, x.denominator
    if num <= 0 or num & (num - 1) or den & (den - 1):
        return None
    return num.bit_length() - den.bit_length()


@cache
def combination(model: str, independent: tuple[int, ...]) -> tuple[tuple[Monomial | None, ...], ...] | None:
    """The exact combination of base parameter i (kept column ``independent[i]``) over every column of
    ``model``'s K: 1 at its own column, 0 at the other kept ones, β at the dependent ones (a monomial, or
    None where β is not one). None when these columns are not a base set of the model's structure."""
    n = k.LAYOUTS[f"regressor_{model}"][0][1]  # W of one sample is 2 x n
    dependent = tuple(j for j in range(n) if j not in independent)
    doubled = [tuple(2 * x if m == c else x for m, x in enumerate(_POINT)) for c in range(len(_POINT))]
    found = [_solve(_matrix(model, point), independent, dependent) for point in (_POINT, *doubled, _CHECK)]
    solved = [b for b in found if b is not None]
    if len(solved) != len(found):
        return None
    base, *by_constant, check = solved
    out = []
    for i, col in enumerate(independent):
        row: list[Monomial | None] = [(Fraction(int(j == col)), (0,) * len(CONSTANTS)) for j in range(n)]
        for d, j in enumerate(dependent):
            v0 = base[i][d]
            if v0 == 0:
                zero = all(b[i][d] == 0 for b in (*by_constant, check))
                row[j] = (Fraction(0), (0,) * len(CONSTANTS)) if zero else None
                continue
            powers = [_power_of_two(b[i][d] / v0) for b in by_constant]
            exps = tuple(e for e in powers if e is not None)
            if len(exps) != len(powers):
                row[j] = None
                continue
            c = v0 / _value((1, 1), exps, _POINT)
            row[j] = (c, exps) if c * _value((1, 1), exps, _CHECK) == check[i][d] else None
        out.append(tuple(row))
    return tuple(out)


def regrouped() -> dict[str, dict[str, Monomial]]:
    """Ja and MXa, eqs. (28) and (34), as monomials over the standard parameters."""
    return {
        name: {p: (Fraction(*coeff), exps) for p, (coeff, exps) in terms.items()}
        for name, terms in k.REGROUPED_STRUCTURE.items()
    }


def evaluate(m: Monomial, constants: dict[str, float]) -> float:
    """The number a monomial is for these values of l1, n1, n2, g."""
    out = float(m[0])
    for name, e in zip(CONSTANTS, m[1], strict=True):
        out *= constants[name] ** e
    return out


def times(a: Monomial, b: Monomial) -> Monomial:
    return (a[0] * b[0], tuple(x + y for x, y in zip(a[1], b[1], strict=True)))


def inverse(a: Monomial) -> Monomial:
    return (1 / a[0], tuple(-x for x in a[1]))


def label(m: Monomial) -> str:
    """'n1²', 'l1²/n1²', '2 l1', '1/n1²', '1'.

    >>> label((Fraction(1), (2, -2, 0, 0)))
    'l1²/n1²'
    """
    c, exps = m
    power = {name: e for name, e in zip(CONSTANTS, exps, strict=True) if e}
    up = [name + (str(e).translate(_SUPERSCRIPT) if e > 1 else "") for name, e in power.items() if e > 0]
    down = [name + (str(-e).translate(_SUPERSCRIPT) if e < -1 else "") for name, e in power.items() if e < 0]
    sign = "-" if c < 0 else ""
    c = abs(c)
    top = " ".join(([str(c.numerator)] if c.numerator != 1 or not up else []) + up)
    bottom = " ".join(([str(c.denominator)] if c.denominator != 1 else []) + down)
    return sign + top + (f"/{bottom}" if bottom else "")
