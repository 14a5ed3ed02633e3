"""Equivalence by numbers: formulas evaluated at random states, with a walker over sympy's tree.

Two formulas are taken as equal when they agree at every one of the random states, within a relative
tolerance of 1e-9 of the size of their terms; a wrong formula agreeing at a dozen random points of a
30-dimensional space by chance is not a practical concern. The states respect the definitions a
student may use in place of each other (``lessons.refs.relations``: c_j = mx_j / m_j, Ja, MXa...), so
``m2*c2`` passes where ``mx2`` is expected.

- ``MOVING`` states have speeds away from zero (|θ̇| ≥ 0.3 rad/s); the last ``REST`` states have one or
  both speeds exactly zero, where eq. (24)'s sgn(0) = 0: Fs sgn(θ̇) is then told from Fs θ̇/|θ̇| (undefined
  at rest) and from Fs sgn(θ̇)³ + o sgn(θ̇)² (no offset at rest).
- "Within rounding" is judged against the size of the terms (``size``), not of the result: an identity
  equal to zero (sin²θ1 + cos²θ1 − 1) leaves a residue of 1e-16 against terms of size 1, and is zero.

The evaluator walks the expression itself and knows only the node types the parser can produce and the
derivation uses (numbers, π, symbols, +, ×, powers, sin, cos, tan, abs, sgn): nothing is compiled,
``lambdify`` (which runs ``exec``) is never used.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import sympy as sp

from dynamics.model.symbols import Sym

from .names import PARAM_NAMES, STATE_NAMES
from .refs import relations

MOVING = 12
REST = ((0.0, 0.0), (0.0, None), (None, 0.0))  # (θ̇1, θ̇2) at the states of rest; None: a random speed
POINTS = MOVING + len(REST)
RTOL = 1e-9
SEED = 20221116  # the note's date

_UNARY = {
    sp.sin: np.sin,
    sp.cos: np.cos,
    sp.tan: np.tan,
    sp.Abs: np.abs,
    sp.sign: np.sign,
}


class Unsupported(ValueError):
    """The expression holds something the evaluator does not know (cannot come from the parser)."""


@cache
def base_env() -> dict[str, np.ndarray]:
    """The random states: every canonical name with its ``POINTS`` values (read-only arrays)."""
    rng = np.random.default_rng(SEED)
    u = lambda lo, hi: rng.uniform(lo, hi, POINTS)  # noqa: E731
    env: dict[str, np.ndarray] = {}
    for name in STATE_NAMES:
        if name.startswith("qdd"):
            env[name] = u(-3.0, 3.0)
        elif name.startswith("qd"):
            env[name] = u(0.3, 2.0) * rng.choice([-1.0, 1.0], POINTS)
        else:
            env[name] = u(-np.pi, np.pi)
    for k, speeds in enumerate(REST):
        for name, speed in zip(("qd1", "qd2"), speeds, strict=True):
            if speed is not None:
                env[name][MOVING + k] = speed
    for name in PARAM_NAMES:
        if name in ("n1", "n2"):
            env[name] = u(2.0, 5.0)
        elif name == "g":
            env[name] = u(5.0, 15.0)
        elif name in ("o1", "o2"):
            env[name] = u(-1.0, 1.0)
        else:
            env[name] = u(0.5, 2.0)
    derived(env)
    for value in env.values():
        value.setflags(write=False)
    return env


def derived(env: dict[str, np.ndarray]) -> None:
    """Set the names defined by others (c_j, Ja, MXa, the appendix's primed ones) from their
    definitions (``lessons.refs.relations``), evaluated at the values of the names they are defined by."""
    for symbol, definition in relations().items():
        env[symbol.name] = np.broadcast_to(
            np.asarray(_walk(definition, env), dtype=np.float64), (POINTS,)
        ).copy()


def evaluate(expr: Sym, env: dict[str, np.ndarray] | None = None) -> np.ndarray:
    """The values of ``expr`` at the states of ``env`` (default: ``base_env()``); NaN where undefined."""
    env = base_env() if env is None else env
    with np.errstate(all="ignore"):
        out = _walk(expr, env)
    return np.broadcast_to(np.asarray(out, dtype=np.float64), (POINTS,))


def size(expr: Sym, env: dict[str, np.ndarray] | None = None) -> float:
    """The size of the terms of ``expr`` at the states (the scale of its rounding errors): the largest,
    over the states, of the sum of its terms' magnitudes, recursively (|a + b| -> |a| + |b|)."""
    env = base_env() if env is None else env
    with np.errstate(all="ignore"):
        out = np.broadcast_to(np.asarray(_size(expr, env), dtype=np.float64), (POINTS,))
    return float(np.max(out)) if np.all(np.isfinite(out)) else float("inf")


def _walk(e: Sym, env: dict[str, np.ndarray]):
    if e.is_Symbol:
        try:
            return env[e.name]
        except KeyError:
            raise Unsupported(f"no value for {e.name}") from None
    if e.is_Rational or e.is_Float:
        return float(e)
    if e is sp.pi:
        return np.pi
    if e in (sp.zoo, sp.nan, sp.oo, -sp.oo, sp.I):  # undefined, infinite or complex: not a torque
        return np.nan
    if e.is_Add:
        total = 0.0
        for a in e.args:
            total = total + _walk(a, env)
        return total
    if e.is_Mul:
        prod = 1.0
        for a in e.args:
            prod = prod * _walk(a, env)
        return prod
    if e.is_Pow:
        base, exp = e.args
        if not exp.is_Rational:
            raise Unsupported("only numeric exponents")
        b = np.asarray(_walk(base, env), dtype=np.float64)
        if exp.q == 1:
            return b ** int(exp.p)
        return np.where(b >= 0, np.abs(b) ** float(exp), np.nan)
    fn = _UNARY.get(e.func)
    if fn is not None:
        return fn(_walk(e.args[0], env))
    raise Unsupported(f"cannot evaluate {type(e).__name__}")


def _size(e: Sym, env: dict[str, np.ndarray]):
    """|e| with every sum replaced by the sum of the magnitudes of its terms."""
    if e.is_Add:
        return sum((_size(a, env) for a in e.args), 0.0)
    if e.is_Mul:
        prod = 1.0
        for a in e.args:
            prod = prod * _size(a, env)
        return prod
    if e.is_Pow and e.args[1].is_positive:
        return np.abs(np.asarray(_size(e.args[0], env), dtype=np.float64)) ** float(e.args[1])
    return np.abs(_walk(e, env))  # a symbol, a number, a function, a division: its own value


def close(a: np.ndarray, b: np.ndarray, rtol: float = RTOL, scale: float = 0.0) -> bool:
    """True when ``a`` and ``b`` agree at every point, relative to ``scale`` (the size of the terms
    they were computed from, ``size``) or to their own values, whichever is larger."""
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return False
    scale = max(scale, float(np.max(np.abs(b))), float(np.max(np.abs(a))))
    if scale == 0.0:
        return True
    return bool(np.max(np.abs(a - b)) <= rtol * scale)


def constant_ratio(a: np.ndarray, b: np.ndarray, a_size: float = 0.0, b_size: float = 0.0) -> float | None:
    """k when a = k·b at every state within rounding (as :func:`close`, against the sizes of the terms
    of ``a`` and ``b``), else None. k is read where b is nonzero: at the moving states."""
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))) or np.min(np.abs(b[:MOVING])) < 1e-9:
        return None
    k = float(np.median(a[:MOVING] / b[:MOVING]))
    if abs(k) < 1e-9:
        return None
    return k if close(a, k * b, scale=max(a_size, abs(k) * b_size)) else None


def constant_offset(a: np.ndarray, b: np.ndarray, scale: float = 0.0) -> float | None:
    """c when a = b + c at every state within rounding (as :func:`close`), c a number beyond rounding
    (not a parameter: the parameters change from state to state), else None. None too when b's own
    changes are lost in the rounding of ``scale``: then a is a number, not b moved by one."""
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))) or close(a, b, scale=scale):
        return None
    if close(b, np.full_like(b, np.median(b)), scale=scale):
        return None
    c = float(np.median(a - b))
    return c if close(a, b + c, scale=scale) else None


def depends_on(expr: Sym, name: str, values: np.ndarray | None = None) -> bool:
    """Whether ``expr`` changes when the state variable ``name`` alone changes (numerically)."""
    base = evaluate(expr) if values is None else values
    env = dict(base_env())
    # New magnitude and the opposite sign (speeds at rest stay at rest): sgn(θ̇) dependence is seen too.
    env[name] = -(env[name] * 0.7 + 0.37 * np.sign(env[name]))
    moved = evaluate(expr, env)
    if not (np.all(np.isfinite(base)) and np.all(np.isfinite(moved))):
        return True
    return not close(moved, base, 1e-9, size(expr))
