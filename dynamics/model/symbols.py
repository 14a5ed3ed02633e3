"""The sympy symbols of the derivation, one per glossary entry, named as the code names them.

``sym.zz1`` and ``p.zz1`` share a name, so the symbolic and numeric models read side by side.
"""

from __future__ import annotations

from typing import Any, TypeAlias

import sympy as sp

from .params import CHI_NAMES, FRICTION_NAMES

# A sympy expression or matrix, in annotations. sympy's own hints do not describe its algebra (the sum of
# two expressions is typed Basic, a Matrix is no Basic), so the type checker takes this as Any.
Sym: TypeAlias = Any

# Joint state: the note's θi, θ̇i, θ̈i.
q1, q2 = sp.symbols("q1 q2", real=True)
qd1, qd2 = sp.symbols("qd1 qd2", real=True)
qdd1, qdd2 = sp.symbols("qdd1 qdd2", real=True)
q = (q1, q2)
qd = (qd1, qd2)
qdd = (qdd1, qdd2)

# Constants of the arm (known, not identified); l2 only places the tip in drawings.
l1, l2, g, n1, n2 = sp.symbols("l1 l2 g n1 n2", positive=True)

# Standard inertial parameters, eq. (3).
zz1, mx1, m1, Ia1, zz2, mx2, m2, Ia2 = sp.symbols(CHI_NAMES, real=True)
# Friction parameters, eq. (24).
Fs1, o1, Fv1, Fs2, o2, Fv2 = sp.symbols(FRICTION_NAMES, real=True)
# Distances O_jG_j (mx_j = m_j c_j), used by the note before it substitutes them away.
c1, c2 = sp.symbols("c1 c2", real=True)
# Regrouped parameters, eqs. (28) and (34).
Ja, MXa = sp.symbols("Ja MXa", real=True)

# The appendix (§4): rotor 2 as a solid of its own, on link 1 at r1 from O1, of mass mr2; and the
# reinterpreted ("primed") parameters that bring its model back to the form of eq. (24), in the order
# of the parameters they stand for in χ: zz1', mx1', zz2', Ia2'.
mr2, r1 = sp.symbols("mr2 r1", positive=True)
zz1p, mx1p, zz2p, Ia2p = sp.symbols("zz1p mx1p zz2p Ia2p", real=True)
appendix = (mr2, r1)
primed = (zz1p, mx1p, zz2p, Ia2p)
# Which standard parameter each primed one reinterprets.
unprimed = dict(zip(primed, (zz1, mx1, zz2, Ia2), strict=True))

# The Newton–Euler route: z components of the moments transmitted at the joints, n_j · z_j.
n1z, n2z = sp.symbols("n1z n2z", real=True)
newton_euler = (n1z, n2z)
# The control lab (``dynamics.control.derivation``): the tracking error e = q_r - q and its derivatives,
# the reference's acceleration, the acceleration v that computed torque asks for, the gains, and the
# natural frequency and damping ratio they are set from.
e1, e2, ed1, ed2, edd1, edd2 = sp.symbols("e1 e2 ed1 ed2 edd1 edd2", real=True)
qddr1, qddr2, v1, v2 = sp.symbols("qddr1 qddr2 v1 v2", real=True)
Kp1, Kp2, Kv1, Kv2, omega, zeta = sp.symbols("Kp1 Kp2 Kv1 Kv2 omega zeta", positive=True)
control = (e1, e2, ed1, ed2, edd1, edd2, qddr1, qddr2, v1, v2, Kp1, Kp2, Kv1, Kv2, omega, zeta)

chi = (zz1, mx1, m1, Ia1, zz2, mx2, m2, Ia2)
friction = (Fs1, o1, Fv1, Fs2, o2, Fv2)
standard = chi + friction

by_name: dict[str, sp.Symbol] = {
    s.name: s
    for s in (
        *(*q, *qd, *qdd, l1, l2, g, n1, n2, *standard, c1, c2, Ja, MXa),
        *(*appendix, *primed, *newton_euler, *control),
    )
}
